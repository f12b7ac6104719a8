"""The MuJoCo 3C (phone) assembly cell: NL2BT's assembly tasks, simulated.

A four-axis gantry (x, y, z slides + yaw) under position control carries a
suction cup and a pushing board over a table with a material box, a platform
and a phone with a front-camera pocket, an FFC connector and a SIM slot.
Everything moves by physics: the gantry follows smooth joint trajectories
through position actuators; the cup holds a part only while the pump is on
and the cup touches the part (a weld constraint switched on at run time, at
the relative pose the two have at that moment); a released part falls and
settles under gravity; the pushing board pushes the SIM card home by contact.

The geometry lives in ``assets/assembly_cell.xml``; this module reads the
seats of the locations and the sizes of the parts from the compiled model.
See ``docs/assembly_world.md`` for the leaves' semantics and tolerances.

World frame: table top at z = 0, +x is ``forward`` (away from the operator),
+y ``left``, +z ``up``.
"""

from __future__ import annotations

import math
import os
import struct
import sys
import zlib
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..status import Status
from .base import GoalReport, Leaf, LeafSpec, WorldError

_MUJOCO_ERROR: Exception | None = None
try:  # the simulation extra is optional; the world says so when it is missing
    import mujoco
except Exception as _exc:  # pragma: no cover - exercised only without the extra
    # not only ImportError: MUJOCO_GL=osmesa without libOSMesa fails inside PyOpenGL
    mujoco = None
    _MUJOCO_ERROR = _exc

__all__ = ["DIRECTIONS", "LOCATIONS", "OBJECTS", "AssemblyWorld"]

ASSET = Path(__file__).with_name("assets") / "assembly_cell.xml"

OBJECTS: tuple[str, ...] = ("front_camera", "ffc", "sim_card")
"""The parts the suction cup can pick (``object`` symbols of assembly.skill)."""
LOCATIONS: tuple[str, ...] = (
    "material_box",
    "platform",
    "phone",
    "camera_slot",
    "ffc_connector",
    "sim_slot",
)
"""The places of the cell (``location`` symbols of assembly.skill)."""

DIRECTIONS: dict[str, tuple[float, float, float]] = {
    "up": (0.0, 0.0, 1.0),
    "down": (0.0, 0.0, -1.0),
    "left": (0.0, 1.0, 0.0),
    "right": (0.0, -1.0, 0.0),
    "forward": (1.0, 0.0, 0.0),
    "backward": (-1.0, 0.0, 0.0),
}
"""Unit vectors of ``enum Direction`` in the world frame (declaration order)."""

# --- timing -----------------------------------------------------------------
TICK_PERIOD = 0.02
"""Simulated seconds per root tick (10 MuJoCo steps of 2 ms)."""

# --- geometry of motions (metres, radians) ------------------------------------
GRASP_GAP = 0.0002
"""Gap between the cup face and a part's top when the cup moves to the part."""
DROP_GAP = 0.0003
"""Height of a held part's base above its seat when the cup arrives to place it."""
EMPTY_CLEARANCE = 0.012
"""Height of an empty cup above a location's seat (clear of the board)."""
SAFE_Z = 0.06
"""Travel height of the cup face between hover poses."""
SUCTION_REACH = 6e-4
"""Largest gap between cup face and part top at which the suction catches."""
SUCTION_TILT = math.cos(math.radians(15.0))
"""The part's face must be this level (cosine of tilt) for the cup to seal."""

AT_POS_TOL = 5e-4
"""``at(target)``: horizontal tolerance of the cup against the target pose."""
AT_Z_TOL = 2e-4
"""``at(target)``: vertical tolerance (tighter: it sets the suction gap)."""
AT_YAW_TOL = math.radians(1.0)
"""``at(target)``: yaw tolerance."""
ARRIVE_POS_TOL = 1e-4
"""``move_to`` arrives when within this of the target (and settled)."""
ARRIVE_YAW_TOL = math.radians(0.5)
"""``move_to`` yaw arrival tolerance."""
MOVE_TOL = 1e-3
"""``move`` (relative, may push against a part) arrival tolerance."""
SETTLE_SPEED = 3e-3
"""m/s: the gantry and a held part count as settled below this speed."""
SETTLE_OMEGA = 0.03
"""rad/s: settled yaw rate."""
MOTION_SLACK = 1.5
"""Seconds a motion may take beyond its planned duration before it fails."""
VMAX = np.array([0.30, 0.30, 0.15, 3.0])
"""Speed limits of x, y, z (m/s) and yaw (rad/s)."""
AMAX = np.array([2.0, 2.0, 1.5, 20.0])
"""Acceleration limits of x, y, z (m/s^2) and yaw (rad/s^2)."""
JOINT_MARGIN = 1e-3
"""Targets must lie this far inside the joint ranges to be reachable."""

# --- pump -----------------------------------------------------------------------
PUMP_RISE = 0.06
"""Seconds for the vacuum to build up (open_pump takes 3 ticks)."""
PUMP_FALL = 0.04
"""Seconds for the vacuum to vent."""
VAC_HOLD = 0.8
"""Vacuum level (0..1) at which the cup holds what it touches."""
VAC_RELEASE = 0.3
"""Vacuum level below which a held part is let go."""
RELEASE_SETTLE_TICKS = 15
"""close_pump waits at most this many ticks for a released part to settle."""
RELEASE_MIN_TICKS = 2
"""close_pump waits at least this many ticks after the release (the part falls)."""

# --- initial layout ----------------------------------------------------------------
TRAY_REGIONS: dict[str, tuple[float, float, float, float]] = {
    # part: (centre dx, centre dy, half range x, half range y) relative to the tray centre
    "front_camera": (0.0, -0.040, 0.010, 0.006),
    "sim_card": (0.0, 0.000, 0.010, 0.006),
    "ffc": (0.0, 0.030, 0.010, 0.004),
}
"""Where each part may start inside the material box (one region per part)."""
YAW_RANGE = 0.35
"""Initial yaw of each part is uniform in [-YAW_RANGE, YAW_RANGE]."""


# --- success checks ----------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class _GoalSpec:
    part: str
    site: str  # model site where the part's base is seated
    label: str  # how the report names that place
    xy_tol: float
    yaw_tol: float
    z_tol: float


GOALS: dict[str, _GoalSpec] = {
    "front_camera": _GoalSpec(
        "front_camera", "loc_camera_slot", "camera_slot", 6e-4, math.radians(3.0), 3e-4
    ),
    "ffc": _GoalSpec("ffc", "loc_ffc_connector", "ffc_connector", 5e-4, math.radians(3.0), 3e-4),
    "sim_card": _GoalSpec(
        "sim_card", "sim_home", "sim_slot (pushed home)", 6e-4, math.radians(3.0), 3e-4
    ),
}
"""NL2BT task 1-3 checks: the part seated in its final slot within tolerance."""

# --- flipping fixture (extra) ----------------------------------------------------------
FLIP_LIFT = 0.015
"""The flipper lifts a part this high above its rest pose before turning it."""
FLIP_TIME = (0.15, 0.35, 0.15)
"""Seconds to lift, turn over, and lower."""
FLIP_FAILURE_RATE = 0.3
"""Default probability that a flip attempt slips (seeded)."""

_LEAF_PORTS: dict[str, tuple[str, tuple[str, ...]]] = {
    "exists": ("Condition", ("target",)),
    "at": ("Condition", ("target",)),
    "pump_ready": ("Condition", ()),
    "pump_open": ("Condition", ()),
    "face_up": ("Condition", ("part",)),
    "move_to": ("Action", ("target",)),
    "move": ("Action", ("direction",)),  # distance is optional (default 0.02)
    "open_pump": ("Action", ()),
    "close_pump": ("Action", ()),
    "flip": ("Action", ("part",)),
}


def _wrap(angle: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _min_jerk(tau: float) -> tuple[float, float]:
    """Position and velocity factor (per unit duration) of a min-jerk profile at tau in [0, 1]."""
    t2 = tau * tau
    s = t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2)
    ds = 30.0 * t2 * (1.0 - tau) * (1.0 - tau)
    return s, ds


class _Trajectory:
    """A joint-space path through waypoints, min-jerk on each segment.

    Every segment starts and ends at rest, so the path is a polyline in joint
    space (a polyline in Cartesian space: the robot is a gantry).
    """

    __slots__ = ("_k", "duration", "end", "segments")

    def __init__(self, start: np.ndarray, waypoints: Iterable[np.ndarray]) -> None:
        self.segments: list[tuple[np.ndarray, np.ndarray, float, float]] = []
        q = np.array(start, dtype=float)
        t0 = 0.0
        for w in waypoints:
            dq = np.asarray(w, dtype=float) - q
            adq = np.abs(dq)
            if float(adq.max()) < 1e-9:
                continue
            duration = max(
                float(np.max(1.875 * adq / VMAX)),
                float(np.max(np.sqrt(5.7735 * adq / AMAX))),
                0.04,
            )
            self.segments.append((q, dq, t0, duration))
            q = q + dq
            t0 += duration
        self.end = q
        self.duration = t0
        self._k = 0

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Set-point position and velocity at time ``t`` (s) since the start."""
        segs = self.segments
        while self._k < len(segs) and t >= segs[self._k][2] + segs[self._k][3]:
            self._k += 1
        if self._k >= len(segs):
            return self.end, np.zeros(4)
        q0, dq, t0, duration = segs[self._k]
        s, ds = _min_jerk(max(0.0, t - t0) / duration)
        return q0 + s * dq, (ds / duration) * dq


@dataclass(slots=True)
class _Part:
    """Static facts about one part, read from the model."""

    name: str
    body: int
    geom: int  # the base geom: the suction face is its top
    half: np.ndarray  # half sizes of the base geom
    qadr: int  # qpos address of its free joint
    vadr: int  # qvel address
    grip_eq: int
    flip_eq: int


class AssemblyWorld:
    """NL2BT's 3C assembly cell in MuJoCo, implementing the ``World`` protocol.

    Options (keyword arguments):

    * ``sim_card_face_down``: ``False`` (default) the SIM card starts face up;
      ``True`` face down; ``None`` drawn from the seed (50 %).
    * ``flip_failure_rate``: probability that one ``flip`` attempt slips
      (default 0.3, drawn from a seeded stream of its own).
    * ``flip_slips``: the first N ``flip`` attempts slip for sure (default 0),
      then the rate applies: a teacher uses it to demonstrate the recovery.
    * ``pump_ready``: ``False`` simulates a pump fault (``pump_ready`` fails).
    * ``missing``: names of parts absent from the cell (``exists`` fails).
    * ``record_path``: folder for PNG frames (needs an offscreen GL backend,
      ``MUJOCO_GL=egl`` or ``osmesa``; skipped with a message otherwise);
      ``record_every`` ticks between frames (default 5), ``record_camera``
      (default ``"overview"``), ``record_size`` (``(width, height)``).
    """

    name = "assembly"
    tick_period = TICK_PERIOD

    def __init__(self, seed: int = 0, **options: Any) -> None:
        if mujoco is None:
            raise WorldError(
                "the assembly world needs MuJoCo: pip install 'skillc[sim]' (mujoco==3.3.0)"
                f" ({_MUJOCO_ERROR})"
            )
        known = {
            "sim_card_face_down",
            "flip_failure_rate",
            "flip_slips",
            "pump_ready",
            "missing",
            "record_path",
            "record_every",
            "record_camera",
            "record_size",
        }
        unknown = sorted(set(options) - known)
        if unknown:
            raise WorldError(
                f"assembly world: unknown option(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}"
            )
        self.seed = int(seed)
        self._options = dict(options)
        try:
            self.model = mujoco.MjModel.from_xml_path(str(ASSET))
        except Exception as exc:  # pragma: no cover - a broken install
            raise WorldError(f"assembly world: cannot load {ASSET}: {exc}") from exc
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._substeps = max(1, round(TICK_PERIOD / m.opt.timestep))
        self._dt = float(m.opt.timestep)
        # kv / kp per actuator: the set point leads by this times the desired velocity
        self._lead = np.array(m.actuator_biasprm[:, 2] / -m.actuator_gainprm[:, 0])

        joints = [self._id(mujoco.mjtObj.mjOBJ_JOINT, j) for j in ("x", "y", "z", "yaw")]
        self._jnt_q = np.array(m.jnt_qposadr[joints])
        self._jnt_v = np.array(m.jnt_dofadr[joints])
        self._jnt_range = np.array(m.jnt_range[joints])
        self._tool = self._id(mujoco.mjtObj.mjOBJ_BODY, "tool")
        self._flipper_mocap = int(m.body_mocapid[self._id(mujoco.mjtObj.mjOBJ_BODY, "flipper")])
        self._flipper_park = np.array(m.body_pos[self._id(mujoco.mjtObj.mjOBJ_BODY, "flipper")])
        self.parts: dict[str, _Part] = {}
        for name in OBJECTS:
            jnt = self._id(mujoco.mjtObj.mjOBJ_JOINT, name)
            geom = self._id(mujoco.mjtObj.mjOBJ_GEOM, name)
            self.parts[name] = _Part(
                name=name,
                body=self._id(mujoco.mjtObj.mjOBJ_BODY, name),
                geom=geom,
                half=np.array(m.geom_size[geom]),
                qadr=int(m.jnt_qposadr[jnt]),
                vadr=int(m.jnt_dofadr[jnt]),
                grip_eq=self._id(mujoco.mjtObj.mjOBJ_EQUALITY, f"grip_{name}"),
                flip_eq=self._id(mujoco.mjtObj.mjOBJ_EQUALITY, f"flip_{name}"),
            )
        self._sites = {loc: self._id(mujoco.mjtObj.mjOBJ_SITE, f"loc_{loc}") for loc in LOCATIONS}
        """Site of each location: its seat."""

        # state
        self._traj = _Trajectory(np.zeros(4), [])
        self._traj_t = 0.0
        self._owner: object | None = None
        self._pump_on = False
        self._vacuum = 0.0
        self._pump_ready = bool(options.get("pump_ready", True))
        self.held: str | None = None
        """The part the cup holds now, or None."""
        self._flip: _FlipJob | None = None
        self._flip_rng = np.random.default_rng([self.seed, 0xF11B])
        self._flip_failure_rate = float(options.get("flip_failure_rate", FLIP_FAILURE_RATE))
        self._forced_slips = int(options.get("flip_slips", 0))
        self._ticks = 0
        self.events: list[tuple[float, str]] = []
        """(sim time, message) for notable events: grabs, releases, failures."""

        missing = tuple(options.get("missing", ()))
        for name in missing:
            if name not in self.parts:
                raise WorldError(
                    f"assembly world: missing={name!r} is not a part ({', '.join(OBJECTS)})"
                )
        self._missing = frozenset(missing)
        self._renderer: Any = None
        self._record_dir: Path | None = None
        self._reset_layout(options.get("sim_card_face_down", False))

        if options.get("record_path"):
            self._setup_recording(Path(options["record_path"]))

    # ------------------------------------------------------------------ World API
    def leaf_ids(self) -> frozenset[str]:
        """Every leaf this world implements."""
        return frozenset(_LEAF_PORTS)

    def make_leaf(self, spec: LeafSpec) -> Leaf:
        """A fresh implementation of leaf ``spec.id`` bound to this world."""
        if spec.id not in _LEAF_PORTS:
            raise WorldError(
                f"assembly world has no leaf {spec.id!r} (at {spec.path}); it implements "
                + ", ".join(sorted(_LEAF_PORTS))
            )
        _kind, required = _LEAF_PORTS[spec.id]
        lacking = [p for p in required if p not in spec.ports]
        if lacking:
            raise WorldError(
                f"leaf {spec.id!r} at {spec.path} lacks port(s) {', '.join(lacking)} "
                f"that the assembly world reads"
            )
        factory: Callable[[AssemblyWorld, LeafSpec], Leaf] = _LEAF_CLASSES[spec.id]
        return factory(self, spec)

    def advance(self) -> None:
        """One tick: ``tick_period`` of physics in MuJoCo steps, then the pump."""
        m, d = self.model, self.data
        traj = self._traj
        if self._flip is None and self._traj_t >= traj.duration:
            # holding still: a constant set point, so MuJoCo can run the steps by itself
            self._traj_t += self._substeps * self._dt
            d.ctrl[:] = traj.end
            mujoco.mj_step(m, d, self._substeps)
        else:
            for _ in range(self._substeps):
                self._traj_t += self._dt
                q, v = traj.sample(self._traj_t)
                # velocity feed-forward through the set point: ctrl = q + (kv/kp) v
                d.ctrl[:] = q + self._lead * v
                if self._flip is not None:
                    self._flip.step(self._dt)
                mujoco.mj_step(m, d)
        self._ticks += 1
        self._update_pump()
        if self._flip is not None and self._flip.tick_done():
            self._flip = None
        if (
            self._renderer is not None
            and self._ticks % int(self._options.get("record_every", 5)) == 0
        ):
            self._save_frame()

    def sim_time(self) -> float:
        """Simulated seconds since the world was created."""
        return float(self.data.time)

    def check_goal(self, goal: str) -> GoalReport:
        """NL2BT success checks: ``front_camera``, ``ffc``, ``sim_card``."""
        spec = GOALS.get(goal)
        if spec is None:
            raise WorldError(
                f"assembly world has no goal {goal!r}; known goals: {', '.join(GOALS)}"
            )
        pos, yaw, up = self._part_pose(spec.part)
        seat = self.data.site_xpos[self._site_id(spec.site)]
        seat_yaw = self._site_yaw(spec.site)
        dxy = float(np.hypot(*(pos[:2] - seat[:2])))
        dyaw = abs(_wrap(yaw - seat_yaw))
        bottom = pos[2] - self._vertical_half(spec.part)
        dz = bottom - float(seat[2])
        problems = []
        if spec.part in self._missing:
            problems.append("the part is absent")
        if dxy > spec.xy_tol:
            problems.append(f"off by {dxy * 1e3:.2f} mm (tolerance {spec.xy_tol * 1e3:.2f})")
        if dyaw > spec.yaw_tol:
            problems.append(f"yaw off by {math.degrees(dyaw):.1f} deg")
        if abs(dz) > spec.z_tol:
            problems.append(f"base {dz * 1e3:+.2f} mm from the seat (not seated)")
        if up < SUCTION_TILT:
            problems.append("face down" if up < 0 else "tilted")
        if self.held == spec.part:
            problems.append("still held by the suction cup")
        if self._pump_on or self._vacuum > 0.0:
            problems.append("pump not closed")
        where = spec.label
        if problems:
            return GoalReport(
                goal, False, f"{spec.part} not seated in {where}: " + "; ".join(problems)
            )
        return GoalReport(
            goal,
            True,
            f"{spec.part} seated in {where} ({dxy * 1e3:.2f} mm, {math.degrees(dyaw):.2f} deg, "
            f"base {dz * 1e3:+.2f} mm), pump closed",
        )

    def close(self) -> None:
        """Release the renderer (the MuJoCo model and data are freed with the world)."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # ------------------------------------------------------------------ helpers for tests and scenarios
    def part_pose(self, name: str) -> tuple[np.ndarray, float]:
        """World position of a part's origin and its yaw (radians)."""
        pos, yaw, _ = self._part_pose(name)
        return pos.copy(), yaw

    def cup_pose(self) -> np.ndarray:
        """The cup face's pose as (x, y, z, yaw)."""
        return np.array(self.data.qpos[self._jnt_q])

    def place_part(
        self, name: str, xyz: Iterable[float], yaw: float = 0.0, *, face_down: bool = False
    ) -> None:
        """Put a part at a pose (its origin at ``xyz``), at rest; releases it if held."""
        part = self.parts[name]
        if self.held == name:
            self._release()
        q = self.data.qpos
        q[part.qadr : part.qadr + 3] = np.asarray(list(xyz), dtype=float)
        q[part.qadr + 3 : part.qadr + 7] = _part_quat(yaw, face_down)
        self.data.qvel[part.vadr : part.vadr + 6] = 0.0
        mujoco.mj_forward(self.model, self.data)

    # ------------------------------------------------------------------ internals: setup
    def _id(self, kind: Any, name: str) -> int:
        i = int(mujoco.mj_name2id(self.model, kind, name))
        if i < 0:  # pragma: no cover - the asset and this module disagree
            raise WorldError(f"assembly asset lacks {name!r}")
        return i

    def _site_id(self, site: str) -> int:
        return self._id(mujoco.mjtObj.mjOBJ_SITE, site)

    def _reset_layout(self, face_down_option: bool | None) -> None:
        """Place the gantry at home and the parts in the material box, by seed."""
        m, d = self.model, self.data
        rng = np.random.default_rng(self.seed)
        mujoco.mj_forward(m, d)
        tray = np.array(d.site_xpos[self._sites["material_box"]])
        home = np.array([0.0, 0.0, 0.08, 0.0])
        d.qpos[self._jnt_q] = home
        d.ctrl[:] = home
        self._traj = _Trajectory(home, [])
        poses: dict[str, tuple[float, float, float]] = {}
        for name in OBJECTS:  # fixed order: the same seed gives the same layout
            cx, cy, rx, ry = TRAY_REGIONS[name]
            dx, dy = rng.uniform(-1.0, 1.0, size=2)
            yaw = float(rng.uniform(-YAW_RANGE, YAW_RANGE))
            poses[name] = (float(tray[0] + cx + rx * dx), float(tray[1] + cy + ry * dy), yaw)
        face_down = (
            bool(rng.uniform() < 0.5) if face_down_option is None else bool(face_down_option)
        )
        self.sim_card_face_down = face_down
        """Whether the SIM card started face down."""
        for name, (x, y, yaw) in poses.items():
            part = self.parts[name]
            z = float(tray[2]) + float(part.half[2]) + 1e-5
            d.qpos[part.qadr : part.qadr + 3] = (x, y, z)
            d.qpos[part.qadr + 3 : part.qadr + 7] = _part_quat(
                yaw, face_down and name == "sim_card"
            )
            if name in self._missing:  # park it below the table, out of the cell, inert
                d.qpos[part.qadr : part.qadr + 3] = (x, y, -0.5)
                m.body_gravcomp[part.body] = 1.0
                for g in range(m.ngeom):
                    if m.geom_bodyid[g] == part.body:
                        m.geom_contype[g] = 0
                        m.geom_conaffinity[g] = 0
        mujoco.mj_forward(m, d)
        for _ in range(5):  # let the parts settle on the tray floor
            self.advance()
        d.time = 0.0
        self._ticks = 0

    def _setup_recording(self, path: Path) -> None:
        """Open an offscreen renderer for PNG frames, or say why not and go on without."""
        backend = os.environ.get("MUJOCO_GL", "")
        why = ""
        if backend not in ("egl", "osmesa") and not os.environ.get("DISPLAY"):
            why = "no display and MUJOCO_GL is not egl or osmesa"
        else:
            try:
                width, height = self._options.get("record_size", (640, 480))
                self._renderer = mujoco.Renderer(self.model, height=int(height), width=int(width))
            except Exception as exc:
                self._renderer = None
                why = str(exc)
        if self._renderer is None:
            msg = (
                f"assembly world: recording skipped, no offscreen GL context "
                f"(MUJOCO_GL={backend or 'unset'}; set MUJOCO_GL=egl or osmesa before "
                f"importing mujoco): {why}"
            )
            self.events.append((0.0, msg))
            print(msg, file=sys.stderr)
            return
        path.mkdir(parents=True, exist_ok=True)
        self._record_dir = path
        self._save_frame()

    def _save_frame(self) -> None:
        assert self._renderer is not None and self._record_dir is not None
        self._renderer.update_scene(
            self.data, camera=str(self._options.get("record_camera", "overview"))
        )
        pixels = self._renderer.render()
        _write_png(self._record_dir / f"frame_{self._ticks:05d}.png", pixels)

    # ------------------------------------------------------------------ internals: state queries
    def _part_pose(self, name: str) -> tuple[np.ndarray, float, float]:
        """(origin position, yaw of the part's x axis, cosine of the tilt of its z axis)."""
        part = self.parts[name]
        d = self.data
        r = d.xmat[part.body]
        # r is row-major 3x3: columns are the body axes in world coordinates
        yaw = math.atan2(float(r[3]), float(r[0]))
        return d.xpos[part.body], yaw, float(r[8])

    def _vertical_half(self, name: str) -> float:
        """Half the vertical extent of a part's base geom (a box) in its current pose."""
        part = self.parts[name]
        r = self.data.xmat[part.body]
        h = part.half
        return float(abs(r[6]) * h[0] + abs(r[7]) * h[1] + abs(r[8]) * h[2])

    def _site_yaw(self, site: str) -> float:
        r = self.data.site_xmat[self._site_id(site)]
        return math.atan2(float(r[3]), float(r[0]))

    def _q(self) -> np.ndarray:
        return np.array(self.data.qpos[self._jnt_q])

    def _settled(self) -> bool:
        v = self.data.qvel[self._jnt_v]
        if float(np.max(np.abs(v[:3]))) > SETTLE_SPEED or abs(float(v[3])) > SETTLE_OMEGA:
            return False
        return not (self.held is not None and not self._part_still(self.held))

    def _part_still(self, name: str) -> bool:
        part = self.parts[name]
        v = self.data.qvel[part.vadr : part.vadr + 6]
        return float(np.max(np.abs(v[:3]))) <= SETTLE_SPEED and float(np.max(np.abs(v[3:]))) <= 0.5

    def present(self, target: str) -> bool:
        """``exists``: a location of the cell, or a part that is on the table."""
        if target in self._sites:
            return True
        if target not in self.parts or target in self._missing:
            return False
        pos = self.data.xpos[self.parts[target].body]
        return bool(abs(pos[0]) < 0.40 and abs(pos[1]) < 0.30 and pos[2] > -0.005)

    def target_pose(self, target: str) -> np.ndarray | None:
        """Where ``move_to(target)`` puts the cup as (x, y, z, yaw), or None if unknown/absent.

        * A part the cup holds: the cup's own pose (it is at it).
        * A part: the cup face just above the part's top, aligned with its yaw;
          with a part in the cup, a pose that puts the held part on top of it.
        * A location: with a part in the cup, the pose that lands the part's
          base ``DROP_GAP`` above the seat, aligned with the seat's yaw;
          empty, ``EMPTY_CLEARANCE`` above the seat.
        """
        if not self.present(target):
            return None
        if target == self.held:
            return self._q()
        if target in self.parts:
            pos, yaw, _ = self._part_pose(target)
            seat = np.array([pos[0], pos[1], pos[2] + self._vertical_half(target)])
            if self.held is None:
                return np.array([seat[0], seat[1], seat[2] + GRASP_GAP, yaw])
            return self._placement(seat, yaw)
        site = self._sites[target]
        seat = np.array(self.data.site_xpos[site])
        yaw = self._site_yaw(f"loc_{target}")
        if self.held is None:
            return np.array([seat[0], seat[1], seat[2] + EMPTY_CLEARANCE, yaw])
        return self._placement(seat, yaw)

    def _placement(self, seat: np.ndarray, seat_yaw: float) -> np.ndarray:
        """Cup pose that puts the held part's base DROP_GAP above ``seat``, aligned with ``seat_yaw``."""
        assert self.held is not None
        q = self._q()
        pos, yaw, _ = self._part_pose(self.held)
        c, s = math.cos(q[3]), math.sin(q[3])
        dx, dy = pos[0] - q[0], pos[1] - q[1]
        rel = (c * dx + s * dy, -s * dx + c * dy)  # held part's origin in the cup frame
        rel_yaw = _wrap(yaw - q[3])
        cup_yaw = _wrap(seat_yaw - rel_yaw)
        c, s = math.cos(cup_yaw), math.sin(cup_yaw)
        x = seat[0] - (c * rel[0] - s * rel[1])
        y = seat[1] - (s * rel[0] + c * rel[1])
        z = seat[2] + DROP_GAP + self._vertical_half(self.held) + (q[2] - pos[2])
        return np.array([x, y, z, cup_yaw])

    def reachable(self, q: np.ndarray) -> bool:
        """Whether a cup pose lies inside the gantry's joint ranges."""
        lo = self._jnt_range[:, 0] + JOINT_MARGIN
        hi = self._jnt_range[:, 1] - JOINT_MARGIN
        return bool(np.all(q >= lo) and np.all(q <= hi))

    def at(self, target: str) -> bool:
        """``at(target)``: the cup is at ``target``'s pose (a held part: always)."""
        if target == self.held:
            return True
        goal = self.target_pose(target)
        if goal is None:
            return False
        q = self._q()
        return bool(
            float(np.max(np.abs(q[:2] - goal[:2]))) <= AT_POS_TOL
            and abs(q[2] - goal[2]) <= AT_Z_TOL
            and abs(_wrap(q[3] - goal[3])) <= AT_YAW_TOL
        )

    # ------------------------------------------------------------------ internals: motion
    def start_motion(self, owner: object, waypoints: list[np.ndarray]) -> float:
        """Drive the gantry through ``waypoints`` from where it is; returns the planned duration."""
        self._traj = _Trajectory(self._q(), waypoints)
        self._traj_t = 0.0
        self._owner = owner
        return self._traj.duration

    def owns_motion(self, owner: object) -> bool:
        """Whether ``owner`` still commands the gantry (a later motion takes over)."""
        return self._owner is owner

    def stop_motion(self, owner: object | None = None) -> None:
        """Hold the gantry where it is now (halt)."""
        if owner is not None and self._owner is not owner:
            return
        q = np.clip(self._q(), self._jnt_range[:, 0], self._jnt_range[:, 1])
        self._traj = _Trajectory(q, [])
        self._traj_t = 0.0
        self._owner = None

    def motion_done(self) -> bool:
        """The current trajectory's set point has reached its end."""
        return self._traj_t >= self._traj.duration

    def plan_move_to(self, goal: np.ndarray) -> list[np.ndarray]:
        """Waypoints to ``goal``: lift to the travel height, go over the target, descend."""
        q = self._q()
        same_spot = float(np.max(np.abs(q[:2] - goal[:2]))) <= 1e-3 and abs(
            _wrap(q[3] - goal[3])
        ) <= math.radians(2.0)
        goal = goal.copy()
        goal[3] = q[3] + _wrap(goal[3] - q[3])  # turn the short way (within the joint range)
        if (
            goal[3] > self._jnt_range[3, 1] - JOINT_MARGIN
            or goal[3] < self._jnt_range[3, 0] + JOINT_MARGIN
        ):
            goal[3] = _wrap(goal[3])
        if same_spot:
            return [goal]
        travel_z = max(SAFE_Z, goal[2], q[2])
        waypoints = []
        if q[2] < travel_z - 1e-4:
            waypoints.append(np.array([q[0], q[1], travel_z, q[3]]))
        waypoints.append(np.array([goal[0], goal[1], travel_z, goal[3]]))
        waypoints.append(goal)
        return waypoints

    # ------------------------------------------------------------------ internals: pump and suction
    def set_pump(self, on: bool) -> None:
        """Command the vacuum pump's valve."""
        self._pump_on = on

    def pump_ready(self) -> bool:
        """The pump is powered and has no fault."""
        return self._pump_ready

    def pump_open(self) -> bool:
        """The pump is on and the vacuum is established."""
        return self._pump_on and self._vacuum >= VAC_HOLD

    def _update_pump(self) -> None:
        if self._pump_on and self._pump_ready:
            self._vacuum = min(1.0, self._vacuum + TICK_PERIOD / PUMP_RISE + 1e-9)
        else:
            self._vacuum = max(0.0, self._vacuum - TICK_PERIOD / PUMP_FALL - 1e-9)
        if self.held is None and self._vacuum >= VAC_HOLD:
            part = self._part_under_cup()
            if part is not None:
                self._grab(part)
        elif self.held is not None and self._vacuum < VAC_RELEASE:
            self._release()

    def _part_under_cup(self) -> str | None:
        """The part whose top face the cup touches (within SUCTION_REACH), if any."""
        q = self._q()
        best: tuple[float, str] | None = None
        for name, part in self.parts.items():
            if name in self._missing or (self._flip is not None and self._flip.part == name):
                continue
            pos, _, up = self._part_pose(name)
            if abs(up) < SUCTION_TILT:
                continue
            r = self.data.xmat[part.body].reshape(3, 3)
            local = r.T @ (q[:3] - pos)  # the cup face centre in the part's frame
            if abs(local[0]) > part.half[0] or abs(local[1]) > part.half[1]:
                continue
            gap = q[2] - (pos[2] + self._vertical_half(name))
            if -SUCTION_REACH <= gap <= SUCTION_REACH and (best is None or abs(gap) < best[0]):
                best = (abs(gap), name)
        return None if best is None else best[1]

    def _grab(self, name: str) -> None:
        """Switch the suction weld on at the present relative pose of cup and part."""
        m, d = self.model, self.data
        part = self.parts[name]
        _set_weld_to_current(m, d, part.grip_eq, self._tool, part.body)
        d.eq_active[part.grip_eq] = 1
        self.held = name
        self.events.append((self.sim_time(), f"suction holds {name}"))

    def _release(self) -> None:
        if self.held is None:
            return
        self.data.eq_active[self.parts[self.held].grip_eq] = 0
        self.events.append((self.sim_time(), f"suction releases {self.held}"))
        self.held = None

    # ------------------------------------------------------------------ internals: flipping fixture
    def face_up(self, name: str) -> bool:
        """The part's top (its +z face) looks up."""
        if not self.present(name) or name not in self.parts:
            return False
        return self._part_pose(name)[2] >= SUCTION_TILT

    def on_platform(self, name: str) -> bool:
        """The part lies (at rest, not held) on the platform's top."""
        if name not in self.parts or name == self.held or not self.present(name):
            return False
        pos, _, _ = self._part_pose(name)
        plat = self.data.site_xpos[self._sites["platform"]]
        size = self.model.geom_size[self._id(mujoco.mjtObj.mjOBJ_GEOM, "platform_top")]
        inside = abs(pos[0] - plat[0]) < size[0] - 0.005 and abs(pos[1] - plat[1]) < size[1] - 0.005
        resting = abs(pos[2] - self._vertical_half(name) - plat[2]) < 1e-3
        return bool(inside and resting)

    def start_flip(self, name: str) -> _FlipJob:
        """Start the platform's flipper on a part (the cup must be clear)."""
        slip = bool(self._flip_rng.uniform() < self._flip_failure_rate)
        if self._forced_slips > 0:
            self._forced_slips -= 1
            slip = True
        job = _FlipJob(self, name, slip)
        self._flip = job
        return job

    def flipping(self) -> _FlipJob | None:
        """The flip in progress, if any."""
        return self._flip


def _part_quat(yaw: float, face_down: bool) -> np.ndarray:
    """Quaternion (w, x, y, z) of a part with ``yaw``, optionally turned over about its x axis."""
    qz = np.array([math.cos(yaw / 2.0), 0.0, 0.0, math.sin(yaw / 2.0)])
    if not face_down:
        return qz
    qx = np.array([0.0, 1.0, 0.0, 0.0])
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, qz, qx)
    return out


def _set_weld_to_current(m: Any, d: Any, eq: int, body1: int, body2: int) -> None:
    """Make weld ``eq`` hold body2 at its present pose relative to body1."""
    r1 = d.xmat[body1].reshape(3, 3)
    relpos = r1.T @ (d.xpos[body2] - d.xpos[body1])
    q1inv = np.zeros(4)
    mujoco.mju_negQuat(q1inv, d.xquat[body1])
    relquat = np.zeros(4)
    mujoco.mju_mulQuat(relquat, q1inv, d.xquat[body2])
    m.eq_data[eq, 0:3] = 0.0  # anchor: body2's origin
    m.eq_data[eq, 3:6] = relpos
    m.eq_data[eq, 6:10] = relquat
    m.eq_data[eq, 10] = 1.0  # torquescale


class _FlipJob:
    """The platform's flipper turning one part over about its long (x) axis.

    The fixture (a mocap body) takes the part with a weld, lifts it, turns it
    over and lowers it back; the part then settles by physics.  A slip (drawn
    from the world's seeded flip stream) lets go half-way up, before turning,
    so the part falls back the way it lay.
    """

    def __init__(self, world: AssemblyWorld, part: str, slip: bool) -> None:
        self.world = world
        self.part = part
        self.slip = slip
        self.done = False
        self.t = 0.0
        self.settle = 0
        self.still = 0
        m, d = world.model, world.data
        p = world.parts[part]
        self.start = np.array(d.xpos[p.body])
        self.quat0 = np.array(d.xquat[p.body])
        mid = world._flipper_mocap
        d.mocap_pos[mid] = self.start
        d.mocap_quat[mid] = self.quat0
        mujoco.mj_kinematics(m, d)
        _set_weld_to_current(
            m, d, p.flip_eq, world._id(mujoco.mjtObj.mjOBJ_BODY, "flipper"), p.body
        )
        d.eq_active[p.flip_eq] = 1
        self.released = False
        lift, turn, lower = FLIP_TIME
        self.t_release = lift * 0.5 if slip else lift + turn + lower
        # the part turns about its own x axis (world frame: its x axis after yaw)
        r = d.xmat[p.body].reshape(3, 3)
        self.axis = np.array(r[:, 0])

    def step(self, dt: float) -> None:
        """Advance the fixture by one physics step."""
        if self.released:
            return
        self.t += dt
        lift, turn, lower = FLIP_TIME
        t = self.t
        h = FLIP_LIFT
        if t < lift:
            z = h * _min_jerk(t / lift)[0]
            angle = 0.0
        elif t < lift + turn:
            z = h
            angle = math.pi * _min_jerk((t - lift) / turn)[0]
        else:
            s = _min_jerk(min(1.0, (t - lift - turn) / lower))[0]
            z = h * (1.0 - s) + DROP_GAP * s  # down to just above where it lay
            angle = math.pi
        d = self.world.data
        mid = self.world._flipper_mocap
        d.mocap_pos[mid] = self.start + np.array([0.0, 0.0, z])
        qrot = np.zeros(4)
        mujoco.mju_axisAngle2Quat(qrot, self.axis, angle)
        out = np.zeros(4)
        mujoco.mju_mulQuat(out, qrot, self.quat0)
        d.mocap_quat[mid] = out
        if t >= self.t_release:
            self._let_go()

    def _let_go(self) -> None:
        world = self.world
        world.data.eq_active[world.parts[self.part].flip_eq] = 0
        world.data.mocap_pos[world._flipper_mocap] = world._flipper_park
        self.released = True
        world.events.append(
            (
                world.sim_time(),
                f"flipper lets go of {self.part}" + (" (slipped)" if self.slip else ""),
            )
        )

    def tick_done(self) -> bool:
        """Called once per tick: whether the part, let go, has come to rest (or waiting gave up)."""
        if self.released:
            self.settle += 1
            self.still = self.still + 1 if self.world._part_still(self.part) else 0
            if (self.settle >= RELEASE_MIN_TICKS and self.still >= 2) or self.settle > 50:
                self.done = True
        return self.done


# ====================================================================== leaves
class _LeafBase:
    """Common state of a leaf instance: its world and spec."""

    def __init__(self, world: AssemblyWorld, spec: LeafSpec) -> None:
        self.world = world
        self.spec = spec

    def _fail(self, why: str) -> Status:
        self.world.events.append(
            (self.world.sim_time(), f"{self.spec.id} at {self.spec.path}: {why}")
        )
        return Status.FAILURE

    def on_halted(self) -> None:
        """Nothing to stop."""


class _Condition(_LeafBase):
    """A condition leaf: evaluated on every tick, never RUNNING."""

    def test(self, inputs: Mapping[str, Any]) -> bool:
        raise NotImplementedError

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        """Evaluate the condition."""
        return Status.SUCCESS if self.test(inputs) else Status.FAILURE

    def on_running(self, inputs: Mapping[str, Any]) -> Status:
        """Conditions never run; evaluate again."""
        return self.on_start(inputs)


class _Exists(_Condition):
    """``exists(target)``: the location, or the part on the table, is in the cell."""

    def test(self, inputs: Mapping[str, Any]) -> bool:
        return self.world.present(str(inputs.get("target", "")))


class _At(_Condition):
    """``at(target)``: the cup is at the target (a held part always counts)."""

    def test(self, inputs: Mapping[str, Any]) -> bool:
        return self.world.at(str(inputs.get("target", "")))


class _PumpReady(_Condition):
    """``pump_ready()``: the pump is powered and without fault."""

    def test(self, inputs: Mapping[str, Any]) -> bool:
        return self.world.pump_ready()


class _PumpOpen(_Condition):
    """``pump_open()``: the pump is on and has vacuum."""

    def test(self, inputs: Mapping[str, Any]) -> bool:
        return self.world.pump_open()


class _FaceUp(_Condition):
    """``face_up(part)``: the part's top face looks up."""

    def test(self, inputs: Mapping[str, Any]) -> bool:
        return self.world.face_up(str(inputs.get("part", "")))


class _Motion(_LeafBase):
    """An action that drives the gantry; halting it holds the gantry where it is."""

    goal: np.ndarray
    deadline: float
    pos_tol: float
    yaw_tol: float

    def on_halted(self) -> None:
        """Stop the gantry (hold position)."""
        self.world.stop_motion(self)

    def _start(self, goal: np.ndarray, waypoints: list[np.ndarray]) -> Status:
        self.goal = goal
        duration = self.world.start_motion(self, waypoints)
        self.deadline = self.world.sim_time() + duration + MOTION_SLACK
        return Status.RUNNING

    def _arrived(self) -> bool:
        w = self.world
        if not w.motion_done():
            return False
        q = w._q()
        if float(np.max(np.abs(q[:3] - self.goal[:3]))) > self.pos_tol:
            return False
        if abs(_wrap(q[3] - self.goal[3])) > self.yaw_tol:
            return False
        return w._settled()

    def on_running(self, inputs: Mapping[str, Any]) -> Status:
        """Wait for arrival; fail when another motion took over or on time-out."""
        w = self.world
        if not w.owns_motion(self):
            return self._fail("another motion took over the gantry")
        if self._early_success():
            w.stop_motion(self)
            return Status.SUCCESS
        if self._arrived():
            w._owner = None
            return Status.SUCCESS
        if w.sim_time() > self.deadline:
            w.stop_motion(self)
            return self._fail("timed out before arriving (blocked?)")
        return Status.RUNNING

    def _early_success(self) -> bool:
        return False


class _MoveTo(_Motion):
    """``move_to(target)``: hover over the target, align yaw, descend to it."""

    pos_tol = ARRIVE_POS_TOL
    yaw_tol = ARRIVE_YAW_TOL

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        """Plan the path; fail at once for an unknown, absent or unreachable target."""
        w = self.world
        self.target = str(inputs.get("target", ""))
        if self.target == w.held:
            return Status.SUCCESS
        if w.flipping() is not None:
            return self._fail("the flipper is working")
        goal = w.target_pose(self.target)
        if goal is None:
            return self._fail(f"no target {self.target!r} in the cell")
        waypoints = w.plan_move_to(goal)
        if not all(w.reachable(p) for p in waypoints):
            return self._fail(f"{self.target!r} is outside the gantry's workspace")
        self.goal = waypoints[-1]
        if w.motion_done() and self._arrived():
            return Status.SUCCESS
        return self._start(waypoints[-1], waypoints)

    def _early_success(self) -> bool:
        # with the pump on, the cup may catch the part before the set point arrives
        return self.target == self.world.held


class _Move(_Motion):
    """``move(direction, distance)``: a straight relative move of the end effector."""

    pos_tol = MOVE_TOL
    yaw_tol = math.radians(1.0)

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        """Plan the straight move; fail for an unknown direction or one out of the workspace."""
        w = self.world
        direction = inputs.get("direction")
        if (
            isinstance(direction, int)
            and not isinstance(direction, bool)
            and 0 <= direction < len(DIRECTIONS)
        ):
            direction = list(DIRECTIONS)[direction]
        unit = DIRECTIONS.get(str(direction))
        if unit is None:
            return self._fail(f"unknown direction {direction!r} ({', '.join(DIRECTIONS)})")
        try:
            distance = float(inputs.get("distance", 0.02))
        except (TypeError, ValueError):
            return self._fail(f"distance {inputs.get('distance')!r} is not a number")
        if not math.isfinite(distance):
            return self._fail("distance is not finite")
        if w.flipping() is not None:
            return self._fail("the flipper is working")
        q = w._q()
        goal = q.copy()
        goal[:3] += distance * np.asarray(unit)
        if not w.reachable(goal):
            return self._fail(f"moving {distance} m {direction} leaves the workspace")
        return self._start(goal, [goal])


class _PumpAction(_LeafBase):
    """Switch the pump; RUNNING while the vacuum builds up or vents."""

    turn_on: bool

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        """Command the valve."""
        if not self.world.pump_ready():
            return self._fail("the pump is not ready")
        self.world.set_pump(self.turn_on)
        self.waited = 0
        return self.on_running(inputs)

    def on_running(self, inputs: Mapping[str, Any]) -> Status:
        """Wait for the vacuum (subclasses)."""
        raise NotImplementedError

    def on_halted(self) -> None:
        """The valve stays as commanded; the vacuum keeps following it."""


class _OpenPump(_PumpAction):
    """``open_pump()``: vacuum on; the cup then holds the part it touches."""

    turn_on = True

    def on_running(self, inputs: Mapping[str, Any]) -> Status:
        """SUCCESS once the vacuum is established."""
        return Status.SUCCESS if self.world.pump_open() else Status.RUNNING


class _ClosePump(_PumpAction):
    """``close_pump()``: vent the vacuum; the held part drops and settles."""

    turn_on = False

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        """Command the valve closed and remember what the cup held."""
        self.dropped = self.world.held
        self.still = 0
        return super().on_start(inputs)

    def on_running(self, inputs: Mapping[str, Any]) -> Status:
        """SUCCESS once vented and the released part has come to rest."""
        w = self.world
        if w._vacuum > 0.0 or w.held is not None:
            return Status.RUNNING
        if self.dropped is None:
            return Status.SUCCESS
        # the part falls for a few milliseconds, then must be at rest on two ticks running
        self.waited += 1
        self.still = self.still + 1 if w._part_still(self.dropped) else 0
        if self.waited >= RELEASE_MIN_TICKS and self.still >= 2:
            return Status.SUCCESS
        return Status.RUNNING if self.waited <= RELEASE_SETTLE_TICKS else Status.SUCCESS


class _Flip(_LeafBase):
    """``flip(part)``: the platform's flipper turns the part over.

    Requires the part at rest on the platform.  The cup first retracts to the
    travel height if it is in the way.  FAILURE when the attempt slipped and
    the part is not face up afterwards (seeded), so callers loop on it.
    """

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        """Check the part is on the platform, clear the cup, start the flipper."""
        w = self.world
        self.part = str(inputs.get("part", ""))
        self.job: _FlipJob | None = None
        if self.part not in w.parts:
            return self._fail(f"{self.part!r} is not a part")
        if w.flipping() is not None:
            return self._fail("the flipper is busy")
        if not w.on_platform(self.part):
            return self._fail(f"{self.part} is not lying on the platform")
        q = w._q()
        self.clearing = q[2] < SAFE_Z - 1e-3
        if self.clearing:
            goal = q.copy()
            goal[2] = SAFE_Z
            w.start_motion(self, [goal])
            self.deadline = w.sim_time() + 2.0
            return Status.RUNNING
        self.job = w.start_flip(self.part)
        return Status.RUNNING

    def on_running(self, inputs: Mapping[str, Any]) -> Status:
        """Wait for the cup to clear, then for the flipper; report whether the part is face up."""
        w = self.world
        if self.job is None:
            if not w.owns_motion(self):
                return self._fail("another motion took over the gantry")
            if w.motion_done() and w._settled():
                w._owner = None
                self.job = w.start_flip(self.part)
            elif w.sim_time() > self.deadline:
                return self._fail("could not clear the cup")
            return Status.RUNNING
        if not self.job.done:
            return Status.RUNNING
        return (
            Status.SUCCESS
            if w.face_up(self.part)
            else self._fail("the part slipped in the flipper")
        )

    def on_halted(self) -> None:
        """Stop the cup if it was clearing; a flip in progress completes by itself."""
        self.world.stop_motion(self)


_LEAF_CLASSES: dict[str, Callable[[AssemblyWorld, LeafSpec], Leaf]] = {
    "exists": _Exists,
    "at": _At,
    "pump_ready": _PumpReady,
    "pump_open": _PumpOpen,
    "face_up": _FaceUp,
    "move_to": _MoveTo,
    "move": _Move,
    "open_pump": _OpenPump,
    "close_pump": _ClosePump,
    "flip": _Flip,
}


def _write_png(path: Path, pixels: np.ndarray) -> None:
    """Write an RGB uint8 image as PNG (zlib only, no imaging dependency)."""
    height, width, _ = pixels.shape
    raw = b"".join(b"\x00" + pixels[row].tobytes() for row in range(height))

    def chunk(tag: bytes, body: bytes) -> bytes:
        return (
            struct.pack(">I", len(body))
            + tag
            + body
            + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)
        )

    data = (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
        + chunk(b"IDAT", zlib.compress(raw, 6))
        + chunk(b"IEND", b"")
    )
    path.write_bytes(data)
