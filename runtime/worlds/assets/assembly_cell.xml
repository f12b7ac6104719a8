<!--
  skillc's 3C (phone) assembly cell, after NL2BT's virtual environment.

  Units: metres, kilograms, radians.  The table top is z = 0.  World axes:
  +x "forward" (away from the operator), +y "left", +z "up".

  Robot: a four-axis gantry (x, y, z prismatic + yaw) under position control.
  The joint values are the suction cup's face pose: qpos(x, y, z) is the
  centre of the cup face in world coordinates and qpos(yaw) the tool yaw.
  The tool carries a suction cup (geom "cup") and a pushing board (geom
  "board", a plate hanging 1.4 mm below the cup face, 8.5 mm behind the cup
  axis along the tool's -x) used by move(forward) to push the SIM card home.

  Suction: one inactive weld per part ("grip_<part>", tool -> part); the world
  activates it at run time when the pump is on and the cup touches the part,
  with the relative pose the two have at that moment.  A mocap "flipper" on
  the platform (welds "flip_<part>") turns a part over for the flip() leaf.

  Locations are sites named "loc_<location>": their position is the seat a
  part's base lands on (for sim_slot the slot mouth); "sim_home" is where the
  SIM card is seated after being pushed.  Parts' base geoms are named after
  the part; the suction face is the top of that geom.
-->
<mujoco model="skillc_assembly_cell">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.81"/>
  <size memory="2M"/>

  <visual>
    <global offwidth="640" offheight="480" azimuth="140" elevation="-35"/>
    <quality shadowsize="2048"/>
  </visual>

  <default>
    <geom solref="0.004 1" friction="0.6 0.005 0.0001" condim="3"/>
    <site group="4"/>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" density="0"/>
    </default>
    <default class="fixture">
      <geom rgba="0.75 0.75 0.78 1"/>
    </default>
    <default class="phone">
      <geom rgba="0.15 0.16 0.20 1"/>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" width="256" height="256"
             rgb1="0.62 0.63 0.65" rgb2="0.58 0.59 0.61"/>
    <material name="table" texture="grid" texrepeat="8 6"/>
  </asset>

  <worldbody>
    <light pos="0 -0.3 0.8" dir="0 0.3 -1" diffuse="0.8 0.8 0.8"/>
    <camera name="overview" pos="0.03 -0.36 0.30" xyaxes="1 0 0 0 0.64 0.77"/>
    <camera name="phone" pos="0.12 -0.19 0.10" xyaxes="1 0 0 0 0.7 0.7"/>

    <!-- table (top at z = 0) -->
    <geom name="table" type="box" pos="0 0 -0.015" size="0.40 0.30 0.015" material="table"/>

    <!-- gantry frame (visual only) -->
    <geom class="visual" type="box" pos="0 0.25 0.30" size="0.32 0.012 0.012" rgba="0.3 0.3 0.32 1"/>
    <geom class="visual" type="box" pos="0 -0.25 0.30" size="0.32 0.012 0.012" rgba="0.3 0.3 0.32 1"/>

    <!-- material box: a tray, interior 0.09 x 0.13, floor top at z = 0.002 -->
    <body name="material_box" pos="-0.14 0.08 0">
      <geom class="fixture" name="tray_floor" type="box" pos="0 0 0.001" size="0.048 0.068 0.001" rgba="0.25 0.45 0.70 1"/>
      <geom class="fixture" type="box" pos="-0.0465 0 0.005" size="0.0015 0.068 0.003" rgba="0.25 0.45 0.70 1"/>
      <geom class="fixture" type="box" pos="0.0465 0 0.005" size="0.0015 0.068 0.003" rgba="0.25 0.45 0.70 1"/>
      <geom class="fixture" type="box" pos="0 -0.0665 0.005" size="0.045 0.0015 0.003" rgba="0.25 0.45 0.70 1"/>
      <geom class="fixture" type="box" pos="0 0.0665 0.005" size="0.045 0.0015 0.003" rgba="0.25 0.45 0.70 1"/>
      <site name="loc_material_box" pos="0 0 0.002" size="0.002" rgba="0 0 1 0.3"/>
    </body>

    <!-- platform: intermediate staging block, top at z = 0.02 -->
    <body name="platform" pos="0 0.10 0">
      <geom class="fixture" name="platform_top" type="box" pos="0 0 0.01" size="0.03 0.03 0.01"/>
      <site name="loc_platform" pos="0 0 0.02" size="0.002" rgba="0 0 1 0.3"/>
    </body>

    <!-- phone: 150 x 75 x 8 mm, lying flat, long axis along x.
         Upper layer (z 0.004..0.008) is tiled around two openings:
         the camera pocket (x 0.050..0.060, y 0.015..0.025, floor z 0.004) and
         the SIM groove (x -0.075..-0.038, y 0.014..0.026, floor z 0.0063),
         which is open at the phone's -x edge and ends at a stop at x = -0.038. -->
    <body name="phone" pos="0.12 -0.08 0">
      <geom class="phone" name="phone_slab" type="box" pos="0 0 0.002" size="0.075 0.0375 0.002"/>
      <geom class="phone" type="box" pos="-0.0565 -0.01175 0.006" size="0.0185 0.02575 0.002"/>
      <geom class="phone" type="box" pos="-0.0565 0.03175 0.006" size="0.0185 0.00575 0.002"/>
      <geom class="phone" name="phone_mid" type="box" pos="0.006 0 0.006" size="0.044 0.0375 0.002"/>
      <geom class="phone" type="box" pos="0.055 -0.01125 0.006" size="0.005 0.02625 0.002"/>
      <geom class="phone" type="box" pos="0.055 0.03125 0.006" size="0.005 0.00625 0.002"/>
      <geom class="phone" type="box" pos="0.0675 0 0.006" size="0.0075 0.0375 0.002"/>
      <geom class="phone" name="sim_groove_floor" type="box" pos="-0.0565 0.02 0.00515" size="0.0185 0.006 0.00115" rgba="0.55 0.55 0.58 1"/>
      <!-- FFC connector: a guide frame (0.6 mm walls) around an 8.8 x 8.8 mm seat -->
      <geom class="visual" type="box" pos="0 -0.015 0.00801" size="0.0044 0.0044 0.00001" rgba="0.85 0.65 0.2 1"/>
      <geom class="phone" type="box" pos="-0.0049 -0.015 0.0083" size="0.0005 0.0054 0.0003" rgba="0.9 0.9 0.9 1"/>
      <geom class="phone" type="box" pos="0.0049 -0.015 0.0083" size="0.0005 0.0054 0.0003" rgba="0.9 0.9 0.9 1"/>
      <geom class="phone" type="box" pos="0 -0.0199 0.0083" size="0.0044 0.0005 0.0003" rgba="0.9 0.9 0.9 1"/>
      <geom class="phone" type="box" pos="0 -0.0101 0.0083" size="0.0044 0.0005 0.0003" rgba="0.9 0.9 0.9 1"/>
      <site name="loc_phone" pos="0 0 0.008" size="0.002" rgba="0 0 1 0.3"/>
      <site name="loc_camera_slot" pos="0.055 0.02 0.004" size="0.002" rgba="0 0 1 0.3"/>
      <site name="loc_ffc_connector" pos="0 -0.015 0.008" size="0.002" rgba="0 0 1 0.3"/>
      <site name="loc_sim_slot" pos="-0.0646 0.02 0.0063" size="0.002" rgba="0 0 1 0.3"/>
      <site name="sim_home" pos="-0.0455 0.02 0.0063" size="0.002" rgba="0 1 0 0.3"/>
    </body>

    <!-- gantry: x carriage (bridge) -> y carriage -> z slide (counterbalanced) -> yaw tool -->
    <body name="gantry_x">
      <joint name="x" type="slide" axis="1 0 0" range="-0.26 0.26" armature="0.1"/>
      <inertial pos="0 0 0.30" mass="3" diaginertia="0.05 0.05 0.05"/>
      <geom class="visual" type="box" pos="0 0 0.30" size="0.015 0.26 0.012" rgba="0.85 0.55 0.15 1"/>
      <body name="gantry_y">
        <joint name="y" type="slide" axis="0 1 0" range="-0.22 0.22" armature="0.05"/>
        <inertial pos="0 0 0.28" mass="1.5" diaginertia="0.005 0.005 0.005"/>
        <geom class="visual" type="box" pos="0 0 0.28" size="0.025 0.025 0.02" rgba="0.3 0.3 0.35 1"/>
        <body name="gantry_z" gravcomp="1">
          <joint name="z" type="slide" axis="0 0 1" range="0 0.15" armature="0.02"/>
          <inertial pos="0 0 0.15" mass="0.5" diaginertia="0.002 0.002 0.0002"/>
          <geom class="visual" type="box" pos="0 0 0.16" size="0.008 0.008 0.10" rgba="0.6 0.6 0.65 1"/>
          <body name="tool" gravcomp="1">
            <joint name="yaw" type="hinge" axis="0 0 1" range="-3.2 3.2" armature="0.0005"/>
            <inertial pos="0 0 0.02" mass="0.1" diaginertia="5e-5 5e-5 5e-5"/>
            <geom name="cup" type="cylinder" pos="0 0 0.004" size="0.003 0.004" rgba="0.2 0.7 0.3 1"/>
            <geom class="visual" type="cylinder" pos="0 0 0.035" size="0.005 0.027" rgba="0.7 0.7 0.72 1"/>
            <geom name="board" type="box" pos="-0.00925 0 0.0143" size="0.00075 0.004 0.0157" rgba="0.9 0.4 0.2 1"/>
            <geom class="visual" type="box" pos="-0.0065 0 0.027" size="0.003 0.003 0.002" rgba="0.7 0.7 0.72 1"/>
            <site name="cup_face" pos="0 0 0" size="0.001" rgba="1 0 0 1"/>
          </body>
        </body>
      </body>
    </body>

    <!-- parts (initial poses are set per seed by the world) -->
    <body name="front_camera" pos="-0.14 0.04 0.005">
      <freejoint name="front_camera"/>
      <geom name="front_camera" type="box" size="0.0045 0.0045 0.003" mass="0.0015" rgba="0.1 0.1 0.1 1"/>
      <geom class="visual" type="cylinder" pos="0 0 0.00301" size="0.0025 0.00001" rgba="0.2 0.3 0.8 1"/>
    </body>
    <body name="ffc" pos="-0.14 0.11 0.003">
      <freejoint name="ffc"/>
      <!-- head (stiffener with the plug) at the origin; the cable tail leaves towards +y,
           flush with the head's top -->
      <geom name="ffc" type="box" size="0.004 0.004 0.001" mass="0.0005" rgba="0.85 0.6 0.15 1"/>
      <geom name="ffc_tail" type="box" pos="0 0.014 0.00085" size="0.0035 0.010 0.00015" mass="0.00005" rgba="0.9 0.7 0.2 1"/>
    </body>
    <body name="sim_card" pos="-0.14 0.08 0.003">
      <freejoint name="sim_card"/>
      <geom name="sim_card" type="box" size="0.0075 0.0055 0.00075" mass="0.0004" rgba="0.95 0.95 0.95 1"/>
      <!-- printed face (+z): the card is face up when this is on top -->
      <geom class="visual" type="box" pos="0.002 0 0.00076" size="0.004 0.0035 0.00001" rgba="0.8 0.1 0.1 1"/>
      <geom class="visual" type="box" pos="-0.004 0 -0.00076" size="0.0025 0.003 0.00001" rgba="0.9 0.75 0.2 1"/>
    </body>

    <!-- flipping fixture of the platform (moved by the world for flip()) -->
    <body name="flipper" mocap="true" pos="0 0.10 -0.05">
      <geom class="visual" type="box" size="0.006 0.002 0.001" rgba="0.5 0.5 0.9 0.6"/>
    </body>
  </worldbody>

  <equality>
    <weld name="grip_front_camera" body1="tool" body2="front_camera" active="false" solref="0.004 1"/>
    <weld name="grip_ffc" body1="tool" body2="ffc" active="false" solref="0.004 1"/>
    <weld name="grip_sim_card" body1="tool" body2="sim_card" active="false" solref="0.004 1"/>
    <weld name="flip_front_camera" body1="flipper" body2="front_camera" active="false" solref="0.004 1"/>
    <weld name="flip_ffc" body1="flipper" body2="ffc" active="false" solref="0.004 1"/>
    <weld name="flip_sim_card" body1="flipper" body2="sim_card" active="false" solref="0.004 1"/>
  </equality>

  <actuator>
    <position name="x" joint="x" kp="20000" kv="650" ctrlrange="-0.26 0.26" forcerange="-80 80"/>
    <position name="y" joint="y" kp="8000" kv="270" ctrlrange="-0.22 0.22" forcerange="-60 60"/>
    <position name="z" joint="z" kp="2500" kv="80" ctrlrange="0 0.15" forcerange="-30 30"/>
    <position name="yaw" joint="yaw" kp="3" kv="0.1" ctrlrange="-3.2 3.2" forcerange="-2 2"/>
  </actuator>
</mujoco>
