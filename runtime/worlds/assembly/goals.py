"""The success checks of NL2BT's tasks 1-3: the part seated in its final slot within tolerance."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..base import GoalReport, WorldError
from .constants import SUCTION_TILT
from .trajectory import wrap

if TYPE_CHECKING:
    from .cell import AssemblyCell


@dataclass(frozen=True, slots=True)
class GoalSpec:
    """Where one goal's part must be seated, and how precisely."""

    part: str
    site: str  # model site where the part's base is seated
    label: str  # how the report names that place
    xy_tol: float
    yaw_tol: float
    z_tol: float


GOALS: dict[str, GoalSpec] = {
    "front_camera": GoalSpec(
        "front_camera", "loc_camera_slot", "camera_slot", 6e-4, math.radians(3.0), 3e-4
    ),
    "ffc": GoalSpec("ffc", "loc_ffc_connector", "ffc_connector", 5e-4, math.radians(3.0), 3e-4),
    "sim_card": GoalSpec(
        "sim_card", "sim_home", "sim_slot (pushed home)", 6e-4, math.radians(3.0), 3e-4
    ),
}
"""NL2BT task 1-3 checks: the part seated in its final slot within tolerance."""


def check_goal(cell: AssemblyCell, goal: str) -> GoalReport:
    """NL2BT success checks: ``front_camera``, ``ffc``, ``sim_card``."""
    spec = GOALS.get(goal)
    if spec is None:
        raise WorldError(f"assembly world has no goal {goal!r}; known goals: {', '.join(GOALS)}")
    pos, yaw, up = cell._part_pose(spec.part)
    seat = cell.data.site_xpos[cell._site_id(spec.site)]
    seat_yaw = cell._site_yaw(spec.site)
    dxy = float(np.hypot(*(pos[:2] - seat[:2])))
    dyaw = abs(wrap(yaw - seat_yaw))
    bottom = pos[2] - cell._vertical_half(spec.part)
    dz = bottom - float(seat[2])
    problems = []
    if spec.part in cell._missing:
        problems.append("the part is absent")
    if dxy > spec.xy_tol:
        problems.append(f"off by {dxy * 1e3:.2f} mm (tolerance {spec.xy_tol * 1e3:.2f})")
    if dyaw > spec.yaw_tol:
        problems.append(f"yaw off by {math.degrees(dyaw):.1f} deg")
    if abs(dz) > spec.z_tol:
        problems.append(f"base {dz * 1e3:+.2f} mm from the seat (not seated)")
    if up < SUCTION_TILT:
        problems.append("face down" if up < 0 else "tilted")
    if cell.held == spec.part:
        problems.append("still held by the suction cup")
    if cell._pump_on or cell._vacuum > 0.0:
        problems.append("pump not closed")
    where = spec.label
    if problems:
        return GoalReport(goal, False, f"{spec.part} not seated in {where}: " + "; ".join(problems))
    return GoalReport(
        goal,
        True,
        f"{spec.part} seated in {where} ({dxy * 1e3:.2f} mm, {math.degrees(dyaw):.2f} deg, "
        f"base {dz * 1e3:+.2f} mm), pump closed",
    )
