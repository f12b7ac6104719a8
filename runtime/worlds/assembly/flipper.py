"""The platform's flipping fixture: turns a part over (``flip``), and may slip (seeded)."""

from __future__ import annotations

import math

import numpy as np

from .constants import DROP_GAP, FLIP_LIFT, FLIP_TIME, RELEASE_MIN_TICKS, SUCTION_TILT
from .scene import Scene, mujoco, set_weld_to_current
from .trajectory import min_jerk


class FlipJob:
    """The platform's flipper turning one part over about its long (x) axis.

    The fixture (a mocap body) takes the part with a weld, lifts it, turns it
    over and lowers it back; the part then settles by physics.  A slip (drawn
    from the world's seeded flip stream) lets go half-way up, before turning,
    so the part falls back the way it lay.
    """

    def __init__(self, world: Scene, part: str, slip: bool) -> None:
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
        set_weld_to_current(m, d, p.flip_eq, world._id(mujoco.mjtObj.mjOBJ_BODY, "flipper"), p.body)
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
            z = h * min_jerk(t / lift)[0]
            angle = 0.0
        elif t < lift + turn:
            z = h
            angle = math.pi * min_jerk((t - lift) / turn)[0]
        else:
            s = min_jerk(min(1.0, (t - lift - turn) / lower))[0]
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


class Flipper(Scene):
    """The flipper's state and queries (a mixin of the cell)."""

    _flip: FlipJob | None
    """The flip in progress, or None."""
    _flip_rng: np.random.Generator
    """The seeded stream that decides whether an attempt slips."""
    _flip_failure_rate: float
    _forced_slips: int
    """The next this many attempts slip for sure."""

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

    def start_flip(self, name: str) -> FlipJob:
        """Start the platform's flipper on a part (the cup must be clear)."""
        slip = bool(self._flip_rng.uniform() < self._flip_failure_rate)
        if self._forced_slips > 0:
            self._forced_slips -= 1
            slip = True
        job = FlipJob(self, name, slip)
        self._flip = job
        return job

    def flipping(self) -> FlipJob | None:
        """The flip in progress, if any."""
        return self._flip
