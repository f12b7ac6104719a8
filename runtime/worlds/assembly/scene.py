"""The cell's MuJoCo scene: the model read from ``assets/assembly_cell.xml`` and queries on it.

:class:`Scene` loads the model, finds the joints, bodies, sites and welds by
name, and answers pose questions (where a part is, how it is tilted, whether it
is at rest).  The devices (:mod:`.gantry`, :mod:`.suction`, :mod:`.flipper`)
build on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..base import WorldError
from .constants import LOCATIONS, OBJECTS, SETTLE_SPEED, TICK_PERIOD

__all__ = ["ASSET", "MUJOCO_ERROR", "Part", "Scene", "mujoco", "part_quat", "set_weld_to_current"]

MUJOCO_ERROR: Exception | None = None
try:  # the simulation extra is optional; the world says so when it is missing
    import mujoco
except Exception as _exc:  # pragma: no cover - exercised only without the extra
    # not only ImportError: MUJOCO_GL=osmesa without libOSMesa fails inside PyOpenGL
    mujoco = None
    MUJOCO_ERROR = _exc

ASSET = Path(__file__).parent.parent / "assets" / "assembly_cell.xml"
"""The MJCF of the cell: all geometry lives there."""


@dataclass(slots=True)
class Part:
    """Static facts about one part, read from the model."""

    name: str
    body: int
    geom: int  # the base geom: the suction face is its top
    half: np.ndarray  # half sizes of the base geom
    qadr: int  # qpos address of its free joint
    vadr: int  # qvel address
    grip_eq: int
    flip_eq: int


class Scene:
    """The MuJoCo model and data of the cell, with name look-ups and pose queries."""

    model: Any
    data: Any
    parts: dict[str, Part]
    held: str | None
    """The part the cup holds now, or None."""
    events: list[tuple[float, str]]
    """(sim time, message) for notable events: grabs, releases, failures."""
    _missing: frozenset[str]

    def _load_scene(self) -> None:
        """Load the model and read the addresses of joints, bodies, sites and welds."""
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
        self.parts = {}
        for name in OBJECTS:
            jnt = self._id(mujoco.mjtObj.mjOBJ_JOINT, name)
            geom = self._id(mujoco.mjtObj.mjOBJ_GEOM, name)
            self.parts[name] = Part(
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

    # ------------------------------------------------------------------ look-ups
    def _id(self, kind: Any, name: str) -> int:
        i = int(mujoco.mj_name2id(self.model, kind, name))
        if i < 0:  # pragma: no cover - the asset and this module disagree
            raise WorldError(f"assembly asset lacks {name!r}")
        return i

    def _site_id(self, site: str) -> int:
        return self._id(mujoco.mjtObj.mjOBJ_SITE, site)

    def sim_time(self) -> float:
        """Simulated seconds since the world was created."""
        return float(self.data.time)

    # ------------------------------------------------------------------ pose queries
    def part_pose(self, name: str) -> tuple[np.ndarray, float]:
        """World position of a part's origin and its yaw (radians)."""
        pos, yaw, _ = self._part_pose(name)
        return pos.copy(), yaw

    def cup_pose(self) -> np.ndarray:
        """The cup face's pose as (x, y, z, yaw)."""
        return np.array(self.data.qpos[self._jnt_q])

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


def part_quat(yaw: float, face_down: bool) -> np.ndarray:
    """Quaternion (w, x, y, z) of a part with ``yaw``, optionally turned over about its x axis."""
    qz = np.array([math.cos(yaw / 2.0), 0.0, 0.0, math.sin(yaw / 2.0)])
    if not face_down:
        return qz
    qx = np.array([0.0, 1.0, 0.0, 0.0])
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, qz, qx)
    return out


def set_weld_to_current(m: Any, d: Any, eq: int, body1: int, body2: int) -> None:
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
