"""The MetaWorld tasks this world offers, their named points, and the gripper thresholds (data)."""

from __future__ import annotations

from ..base import WorldError

try:  # the simulation extra is optional
    import numpy as np
except ImportError:  # pragma: no cover - exercised only without the extra
    np = None  # type: ignore[assignment]

TASKS: dict[str, str] = {
    "assembly": "assembly-v3",
    "bin-picking": "bin-picking-v3",
    "button-press": "button-press-v3",
    "drawer-open": "drawer-open-v3",
    "hammer": "hammer-v3",
}
"""Short task name -> MetaWorld v3 environment name."""

MAX_PATH_LENGTH = 500
"""MetaWorld's episode length (``SawyerXYZEnv.max_path_length``)."""

TARGETS: tuple[str, ...] = (
    "hand",
    "object",
    "goal",
    "wrench",
    "nut",
    "peg",
    "cube",
    "bin",
    "start_bin",
    "button",
    "handle",
    "hammer",
    "hammer_head",
    "nail",
)
"""Members of the ``Target`` enum, in declaration order."""

AXES: dict[str, tuple[bool, bool, bool]] = {
    "xyz": (True, True, True),
    "xy": (True, True, False),
    "xz": (True, False, True),
    "yz": (False, True, True),
    "x": (True, False, False),
    "y": (False, True, False),
    "z": (False, False, True),
}
"""Members of the ``Axes`` enum and the coordinates each one selects."""

TASK_POINTS: dict[str, dict[str, str]] = {
    "assembly": {
        "wrench": "obs[4:7]: site RoundNut-8, the middle of the wrench's handle",
        "nut": "site RoundNut: the centre of the wrench's ring",
        "peg": "obs[-3:]: site pegTop, the top of the peg",
    },
    "bin-picking": {
        "cube": "obs[4:7]: body obj, the cube's centre of mass",
        "bin": "obs[-3:]: body bin_goal, the centre of the target bin's floor",
        "start_bin": "body binA: the centre of the floor of the bin the cube starts in",
    },
    "button-press": {
        "button": "obs[4:7]: the button's face (body button + (0, -0.193, 0))",
    },
    "drawer-open": {
        "handle": "obs[4:7]: the drawer handle (body drawer_link + (0, -0.16, 0))",
    },
    "hammer": {
        "hammer": "obs[4:7]: body hammer, the hammer's centre of mass on its handle",
        "hammer_head": "geom HammerHead: the centre of the hammer's head",
        "nail": "body nail_link: the nail's head (it slides along +y when driven)",
    },
}
"""The task-specific named points and where each is read (besides hand/object/goal)."""

GRASPABLE_ROOT: dict[str, str] = {
    "assembly": "RoundNut",
    "bin-picking": "obj",
    "hammer": "hammerbody",
}
"""The free body (with all bodies below it) that ``holding()`` looks for."""

# Gripper thresholds on MetaWorld's normalised finger gap (obs[3]: 1 = open, 0 = shut).
GAP_OPEN = 0.95
"""``gripper_open()`` holds above this finger gap."""
GAP_SETTLE = 0.002
"""A finger gap that changes less than this per step has settled."""


def metaworld_available() -> bool:
    """Whether numpy, mujoco, gymnasium and metaworld can be imported."""
    try:
        import gymnasium  # noqa: F401
        import metaworld  # noqa: F401
        import mujoco  # noqa: F401
    except ImportError:
        return False
    return np is not None


def task_key(task: str) -> str:
    """The short task name (a key of :data:`TASKS`) for ``task``: ``metaworld:`` prefix,
    ``-v3`` suffix and underscores allowed; raises :class:`WorldError` for an unknown task."""
    key = task.strip()
    key = key.removeprefix("metaworld:")
    key = key.removesuffix("-v3")
    key = key.replace("_", "-")
    if key not in TASKS:
        known = ", ".join(sorted(TASKS))
        raise WorldError(f"unknown MetaWorld task `{task}` (known: {known})")
    return key
