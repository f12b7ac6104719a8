"""The gantry's controller: where ``move_to`` puts the cup, path planning, motion ownership.

The gantry (x, y, z slides + yaw) follows a :class:`~.trajectory.Trajectory`
through position actuators; one leaf at a time owns the motion, and a later
motion takes over from an earlier one.
"""

from __future__ import annotations

import math

import numpy as np

from .constants import (
    AT_POS_TOL,
    AT_YAW_TOL,
    AT_Z_TOL,
    DROP_GAP,
    EMPTY_CLEARANCE,
    GRASP_GAP,
    JOINT_MARGIN,
    SAFE_Z,
    SETTLE_OMEGA,
    SETTLE_SPEED,
)
from .scene import Scene
from .trajectory import Trajectory, wrap


class Gantry(Scene):
    """The gantry's motion and the cup poses it aims at (a mixin of the cell)."""

    _traj: Trajectory
    _traj_t: float
    """Seconds since the current trajectory started."""
    _owner: object | None
    """The leaf that commands the gantry now, or None."""

    # ------------------------------------------------------------------ state
    def _settled(self) -> bool:
        v = self.data.qvel[self._jnt_v]
        if float(np.max(np.abs(v[:3]))) > SETTLE_SPEED or abs(float(v[3])) > SETTLE_OMEGA:
            return False
        return not (self.held is not None and not self._part_still(self.held))

    # ------------------------------------------------------------------ targets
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
        rel_yaw = wrap(yaw - q[3])
        cup_yaw = wrap(seat_yaw - rel_yaw)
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
            and abs(wrap(q[3] - goal[3])) <= AT_YAW_TOL
        )

    # ------------------------------------------------------------------ motion
    def start_motion(self, owner: object, waypoints: list[np.ndarray]) -> float:
        """Drive the gantry through ``waypoints`` from where it is; returns the planned duration."""
        self._traj = Trajectory(self._q(), waypoints)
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
        self._traj = Trajectory(q, [])
        self._traj_t = 0.0
        self._owner = None

    def motion_done(self) -> bool:
        """The current trajectory's set point has reached its end."""
        return self._traj_t >= self._traj.duration

    def plan_move_to(self, goal: np.ndarray) -> list[np.ndarray]:
        """Waypoints to ``goal``: lift to the travel height, go over the target, descend."""
        q = self._q()
        same_spot = float(np.max(np.abs(q[:2] - goal[:2]))) <= 1e-3 and abs(
            wrap(q[3] - goal[3])
        ) <= math.radians(2.0)
        goal = goal.copy()
        goal[3] = q[3] + wrap(goal[3] - q[3])  # turn the short way (within the joint range)
        if (
            goal[3] > self._jnt_range[3, 1] - JOINT_MARGIN
            or goal[3] < self._jnt_range[3, 0] + JOINT_MARGIN
        ):
            goal[3] = wrap(goal[3])
        if same_spot:
            return [goal]
        travel_z = max(SAFE_Z, goal[2], q[2])
        waypoints = []
        if q[2] < travel_z - 1e-4:
            waypoints.append(np.array([q[0], q[1], travel_z, q[3]]))
        waypoints.append(np.array([goal[0], goal[1], travel_z, goal[3]]))
        waypoints.append(goal)
        return waypoints
