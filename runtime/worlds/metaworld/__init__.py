"""The ``metaworld:<task>`` world: MetaWorld's Sawyer arm behind skillc leaves.

One :class:`MetaWorldWorld` wraps one MetaWorld v3 task (``assembly``,
``bin-picking``, ``button-press``, ``drawer-open``, ``hammer``) made with
``gymnasium.make("Meta-World/MT1", env_name=..., seed=seed)`` and reset with the
same seed, so a seed always gives the same scene and, the physics being
deterministic, the same trajectory for the same tree.

Control model
-------------
MetaWorld's action is ``[dx, dy, dz, grip]`` in ``[-1, 1]``: the first three move
the hand's mocap target by ``action * 0.01`` m per step, the fourth is the
fingers' position-servo target (``-1`` open, ``+1`` closed).  The world keeps

* a *pending* hand motion, which the running action leaf sets on every tick it
  is ticked (a P-controller, like ``metaworld.policies``) and which
  :meth:`MetaWorldWorld.advance` consumes: with no leaf running the hand holds
  its position (zero motion);
* a persistent *grip* command, set only by ``grasp`` and ``release``, so that a
  part stays in the hand between leaves.

``advance()`` is exactly one ``env.step``.  The episode ends after
``max_steps`` steps (MetaWorld's ``max_path_length``, 500); afterwards
``advance()`` does nothing and every action leaf fails.

Named points
------------
Leaves take their targets from the ``Target`` enum of
``stdlib_skills/metaworld.skill``; :data:`TASK_POINTS` lists which points each
task has.  ``hand`` is the hand body (MetaWorld's ``obs[0:3]``, 4.5 cm above the
finger tips), ``object`` is the task's main object (``obs[4:7]``, what
``_get_pos_objects()`` reports first) and ``goal`` the task's goal position
(``obs[-3:]``); the task-specific names are aliases of these or read from the
MuJoCo data (sites, bodies, geoms), as documented in :data:`TASK_POINTS` and
``docs/metaworld_world.md``.

The package, by job:

* :mod:`.tasks` — the tasks, the ``Target`` and ``Axes`` enums, the named points (data);
* :mod:`.env` — the MetaWorld environment: reset, one step per tick, state for the leaves;
* :mod:`.leaves` — the leaves of ``stdlib_skills/metaworld.skill``;
* :mod:`.world` — :class:`MetaWorldWorld`, the ``World`` contract.
"""

from __future__ import annotations

from .env import MetaWorldEnv
from .leaves import (
    LEAVES,
    At,
    Carry,
    Drive,
    Exists,
    Grasp,
    GripperOpen,
    Holding,
    Near,
    Ports,
    Pull,
    Push,
    Reach,
    Release,
    Solved,
    Wait,
    leaf_ports,
    resolve_inputs,
)
from .tasks import (
    AXES,
    GAP_OPEN,
    GAP_SETTLE,
    GRASPABLE_ROOT,
    MAX_PATH_LENGTH,
    TARGETS,
    TASK_POINTS,
    TASKS,
    metaworld_available,
    task_key,
)
from .world import MetaWorldWorld

__all__ = [
    "AXES",
    "GAP_OPEN",
    "GAP_SETTLE",
    "GRASPABLE_ROOT",
    "LEAVES",
    "MAX_PATH_LENGTH",
    "TARGETS",
    "TASKS",
    "TASK_POINTS",
    "At",
    "Carry",
    "Drive",
    "Exists",
    "Grasp",
    "GripperOpen",
    "Holding",
    "MetaWorldEnv",
    "MetaWorldWorld",
    "Near",
    "Ports",
    "Pull",
    "Push",
    "Reach",
    "Release",
    "Solved",
    "Wait",
    "leaf_ports",
    "metaworld_available",
    "resolve_inputs",
    "task_key",
]
