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

The module also carries a small sequential *reference driver* (:class:`Call`,
:class:`Prim`, :func:`run_plan`) and Python mirrors of the example tasks in
``examples/metaworld/`` (:data:`REFERENCE_PLANS`), so that the leaves can be
tested and benchmarked without the compiler and executor.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, cast

from skillc.runtime.status import Status
from skillc.runtime.worlds.base import GoalReport, Leaf, LeafSpec, WorldError

try:  # the simulation extra is optional
    import numpy as np
except ImportError:  # pragma: no cover - exercised only without the extra
    np = None  # type: ignore[assignment]

__all__ = [
    "AXES",
    "REFERENCE_PLANS",
    "TARGETS",
    "TASKS",
    "TASK_POINTS",
    "Call",
    "If",
    "MetaWorldWorld",
    "Not",
    "Prim",
    "leaf_ports",
    "metaworld_available",
    "resolve_inputs",
    "run_plan",
    "run_task",
]

# --------------------------------------------------------------------------- tasks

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

_COMMON_POINTS = ("hand", "object", "goal")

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

_GRASPABLE_ROOT: dict[str, str] = {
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


def _task_key(task: str) -> str:
    key = task.strip()
    key = key.removeprefix("metaworld:")
    key = key.removesuffix("-v3")
    key = key.replace("_", "-")
    if key not in TASKS:
        known = ", ".join(sorted(TASKS))
        raise WorldError(f"unknown MetaWorld task `{task}` (known: {known})")
    return key


# --------------------------------------------------------------------------- the world


class MetaWorldWorld:
    """One MetaWorld task as a skillc world (see the module docstring)."""

    def __init__(self, task: str, seed: int = 0, max_steps: int = MAX_PATH_LENGTH) -> None:
        """Make the task's environment and reset it with ``seed``.

        ``task`` is a short name (``drawer-open``), optionally with ``-v3`` or
        with underscores (``drawer_open``).  ``max_steps`` caps the episode; it
        cannot exceed MetaWorld's own 500.
        """
        if not metaworld_available():
            raise WorldError(
                "the metaworld world needs the simulation extra: pip install 'skillc[sim]'"
            )
        import gymnasium as gym
        import metaworld  # noqa: F401  (registers the Meta-World/* environments)

        self.task = _task_key(task)
        self.env_name = TASKS[self.task]
        self.seed = int(seed)
        self.name = f"metaworld:{self.task}"
        self.max_steps = max(0, min(int(max_steps), MAX_PATH_LENGTH))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self._env = gym.make(
                "Meta-World/MT1",
                env_name=self.env_name,
                seed=self.seed,
                disable_env_checker=True,
            )
            obs, _ = self._env.reset(seed=self.seed)
        self._mw: Any = cast(Any, self._env.unwrapped)  # metaworld's SawyerXYZEnv
        self.tick_period: float = float(self._mw.dt)
        self._obs: Any = np.asarray(obs, dtype=np.float64)
        self._info: dict[str, Any] | None = None
        self._steps = 0
        self._over = self.max_steps == 0
        self._first_success: int | None = None
        self._pending: Any = None
        self._pending_owner: object = None
        self.grip: float = -1.0
        """The persistent finger command (``-1`` open ... ``1`` closed)."""
        self._points = self._point_readers()
        self._pad_geoms, self._graspable_geoms = self._contact_geoms()
        self._mocap_low = np.asarray(self._mw.mocap_low, dtype=np.float64)
        self._mocap_high = np.asarray(self._mw.mocap_high, dtype=np.float64)

    # ----------------------------------------------------------------- World API

    def leaf_ids(self) -> frozenset[str]:
        """Every leaf ID of ``stdlib_skills/metaworld.skill``."""
        return frozenset(_LEAVES)

    def make_leaf(self, spec: LeafSpec) -> Leaf:
        """A fresh leaf instance for ``spec.id``; unknown IDs raise :class:`WorldError`."""
        cls = _LEAVES.get(spec.id)
        if cls is None:
            raise WorldError(f"world {self.name} has no leaf `{spec.id}` (at {spec.path})")
        if spec.kind and spec.kind.lower() != cls.KIND.lower():
            raise WorldError(
                f"`{spec.id}` is a {cls.KIND} in world {self.name}, "
                f"but the tree declares it as {spec.kind} (at {spec.path})"
            )
        return cls(self, spec)

    def advance(self) -> None:
        """One ``env.step`` with the pending hand motion and the grip command."""
        if self._over:
            return
        motion = self._pending if self._pending is not None else np.zeros(3)
        self._pending = self._pending_owner = None
        action = np.clip(np.append(motion, self.grip), -1.0, 1.0).astype(np.float32)
        obs, _reward, terminated, truncated, info = self._env.step(action)
        self._obs = np.asarray(obs, dtype=np.float64)
        self._info = dict(info)
        self._steps += 1
        if self._info.get("success") and self._first_success is None:
            self._first_success = self._steps
        if terminated or truncated or self._steps >= self.max_steps:
            self._over = True

    def sim_time(self) -> float:
        """Simulated seconds since the reset (steps times the control period)."""
        return self._steps * self.tick_period

    def check_goal(self, goal: str) -> GoalReport:
        """MetaWorld's own ``info["success"]`` after the latest step, whatever ``goal`` names."""
        if self._info is None:
            return GoalReport(goal, False, f"{self.name}: no step taken yet")
        success = bool(self._info.get("success"))
        first = f", first at step {self._first_success}" if self._first_success is not None else ""
        detail = (
            f"{self.name} seed {self.seed}: info['success']={float(success):g} "
            f"after {self._steps} steps{first}"
        )
        return GoalReport(goal, success, detail)

    def close(self) -> None:
        """Close the environment (no renderer is ever opened)."""
        self._env.close()

    # ----------------------------------------------------------------- state for leaves

    @property
    def steps(self) -> int:
        """Environment steps taken since the reset."""
        return self._steps

    @property
    def episode_over(self) -> bool:
        """True once ``max_steps`` steps were taken: the world no longer moves."""
        return self._over

    @property
    def obs(self) -> Any:
        """The latest observation (39 floats); a copy."""
        return self._obs.copy()

    @property
    def info(self) -> dict[str, Any]:
        """The latest step's ``info`` (empty before the first step)."""
        return dict(self._info or {})

    def success(self) -> bool:
        """MetaWorld's ``info["success"]`` from the latest step."""
        return bool(self._info and self._info.get("success"))

    def has_point(self, name: str) -> bool:
        """Whether this task has the named point."""
        return name in self._points

    def point(self, name: str) -> Any:
        """The current position of a named point (raises :class:`KeyError` if absent)."""
        return np.array(self._points[name](), dtype=np.float64)

    def hand(self) -> Any:
        """The hand's position (``obs[0:3]``)."""
        return self._obs[0:3].copy()

    def finger_gap(self) -> float:
        """The normalised finger gap ``obs[3]`` (1 open, 0 shut)."""
        return float(self._obs[3])

    def clip_to_workspace(self, pos: Any) -> Any:
        """``pos`` clipped to the box the hand's mocap may move in."""
        return np.clip(pos, self._mocap_low, self._mocap_high)

    def set_motion(self, motion: Any, owner: object = None) -> None:
        """Set the hand motion ``[dx, dy, dz]`` (clipped to ``[-1, 1]``) for the next step."""
        self._pending = np.clip(np.asarray(motion, dtype=np.float64), -1.0, 1.0)
        self._pending_owner = owner

    def stop(self, owner: object = None) -> None:
        """Drop the pending motion (only ``owner``'s, when given): the hand holds still."""
        if owner is None or owner is self._pending_owner:
            self._pending = None
            self._pending_owner = None

    def holding(self) -> bool:
        """The grip is closed and both finger pads touch the task's graspable part."""
        if self.grip <= 0.0 or not self._graspable_geoms:
            return False
        data = self._mw.data
        left, right = self._pad_geoms
        touch_left = touch_right = False
        for i in range(int(data.ncon)):
            contact = data.contact[i]
            g1, g2 = int(contact.geom1), int(contact.geom2)
            if g1 in self._graspable_geoms:
                other = g2
            elif g2 in self._graspable_geoms:
                other = g1
            else:
                continue
            touch_left |= other == left
            touch_right |= other == right
        return touch_left and touch_right

    # ----------------------------------------------------------------- internals

    def _point_readers(self) -> dict[str, Callable[[], Any]]:
        data = self._mw.data
        readers: dict[str, Callable[[], Any]] = {
            "hand": lambda: self._obs[0:3],
            "object": lambda: self._obs[4:7],
            "goal": lambda: self._obs[-3:],
        }
        if self.task == "assembly":
            readers["wrench"] = readers["object"]
            readers["nut"] = lambda: data.site("RoundNut").xpos
            readers["peg"] = readers["goal"]
        elif self.task == "bin-picking":
            readers["cube"] = readers["object"]
            readers["bin"] = readers["goal"]
            readers["start_bin"] = lambda: data.body("binA").xpos
        elif self.task == "button-press":
            readers["button"] = readers["object"]
        elif self.task == "drawer-open":
            readers["handle"] = readers["object"]
        elif self.task == "hammer":
            readers["hammer"] = readers["object"]
            readers["hammer_head"] = lambda: data.geom("HammerHead").xpos
            readers["nail"] = lambda: data.body("nail_link").xpos
        return readers

    def _contact_geoms(self) -> tuple[tuple[int, int], frozenset[int]]:
        model = self._mw.model
        pads = (int(model.geom("leftpad_geom").id), int(model.geom("rightpad_geom").id))
        root_name = _GRASPABLE_ROOT.get(self.task)
        if root_name is None:
            return pads, frozenset()
        root = int(model.body(root_name).id)
        geoms = frozenset(
            g
            for g in range(int(model.ngeom))
            if int(model.body_rootid[model.geom_bodyid[g]]) == root
        )
        return pads, geoms


# --------------------------------------------------------------------------- leaves


def _as_float(value: Any, port: str) -> float:
    try:
        result = float(value)
    except (TypeError, ValueError):
        raise WorldError(f"port `{port}`: expected a number, got {value!r}") from None
    if not math.isfinite(result):
        raise WorldError(f"port `{port}`: expected a finite number, got {value!r}")
    return result


def _as_int(value: Any, port: str) -> int:
    number = _as_float(value, port)
    if number != int(number):
        raise WorldError(f"port `{port}`: expected an integer, got {value!r}")
    return int(number)


def _as_choice(value: Any, port: str, choices: Sequence[str] | Mapping[str, Any]) -> str:
    text = str(value).strip()
    if text not in choices:
        raise WorldError(f"port `{port}`: `{text}` is not one of {', '.join(choices)}")
    return text


_PortReader = Callable[[Any, str], Any]
Ports = dict[str, tuple[_PortReader, Any]]
"""port -> (converter, default); a default of ``None`` marks a required port."""

_TARGET: _PortReader = lambda v, p: _as_choice(v, p, TARGETS)  # noqa: E731
_AXES: _PortReader = lambda v, p: _as_choice(v, p, AXES)  # noqa: E731


class _MWLeaf:
    """Shared plumbing: typed ports with defaults (mirroring the .skill declarations)."""

    KIND: ClassVar[str] = "Action"
    PORTS: ClassVar[Ports] = {}
    """The leaf's ports (see :data:`Ports`), in declaration order."""

    def __init__(self, world: MetaWorldWorld, spec: LeafSpec) -> None:
        self.world = world
        self.spec = spec
        self.message = ""
        """Why the leaf last failed (for traces and tests)."""

    def read(self, inputs: Mapping[str, Any]) -> dict[str, Any]:
        """The inputs converted, with the declared defaults filled in."""
        try:
            return resolve_inputs(self.spec.id, inputs)
        except WorldError as err:
            raise WorldError(f"{err} (at {self.spec.path})") from None

    def fail(self, message: str) -> Status:
        """Record ``message`` and return FAILURE."""
        self.message = message
        return Status.FAILURE

    def on_halted(self) -> None:
        """Stop: drop this leaf's pending motion, so the hand holds its position."""
        self.world.stop(self)


def _offset(values: Mapping[str, Any]) -> Any:
    return np.array([values["dx"], values["dy"], values["dz"]], dtype=np.float64)


def _mask(values: Mapping[str, Any]) -> Any:
    return np.array(AXES[values["axes"]], dtype=bool)


_OFFSET_PORTS: Ports = {
    "dx": (_as_float, 0.0),
    "dy": (_as_float, 0.0),
    "dz": (_as_float, 0.0),
}


# ---- conditions


class _Condition(_MWLeaf):
    KIND = "Condition"

    def holds(self, values: Mapping[str, Any]) -> bool:
        raise NotImplementedError

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        return Status.SUCCESS if self.holds(self.read(inputs)) else Status.FAILURE

    def on_running(self, inputs: Mapping[str, Any]) -> Status:
        return self.on_start(inputs)


class Exists(_Condition):
    """``exists(target)``: this task has the named point."""

    PORTS: ClassVar[Ports] = {"target": (_TARGET, None)}

    def holds(self, values: Mapping[str, Any]) -> bool:
        return self.world.has_point(values["target"])


class Near(_Condition):
    """``near(target, dx, dy, dz, tol, axes)``: the hand is within ``tol`` of target + offset."""

    PORTS: ClassVar[Ports] = {
        "target": (_TARGET, None),
        **_OFFSET_PORTS,
        "tol": (_as_float, 0.01),
        "axes": (_AXES, "xyz"),
    }

    def holds(self, values: Mapping[str, Any]) -> bool:
        if not self.world.has_point(values["target"]):
            return False
        error = self.world.point(values["target"]) + _offset(values) - self.world.hand()
        return bool(np.linalg.norm(error[_mask(values)]) <= values["tol"])


class At(_Condition):
    """``at(item, to, dx, dy, dz, tol, axes)``: point ``item`` is within ``tol`` of ``to`` + offset."""

    PORTS: ClassVar[Ports] = {
        "item": (_TARGET, None),
        "to": (_TARGET, None),
        **_OFFSET_PORTS,
        "tol": (_as_float, 0.02),
        "axes": (_AXES, "xyz"),
    }

    def holds(self, values: Mapping[str, Any]) -> bool:
        world = self.world
        if not (world.has_point(values["item"]) and world.has_point(values["to"])):
            return False
        error = world.point(values["to"]) + _offset(values) - world.point(values["item"])
        return bool(np.linalg.norm(error[_mask(values)]) <= values["tol"])


class Holding(_Condition):
    """``holding()``: the grip is closed on the task's graspable part (both pads touch it)."""

    def holds(self, values: Mapping[str, Any]) -> bool:
        return self.world.holding()


class GripperOpen(_Condition):
    """``gripper_open()``: the fingers are (nearly) fully open."""

    def holds(self, values: Mapping[str, Any]) -> bool:
        return self.world.finger_gap() >= GAP_OPEN


class Solved(_Condition):
    """``solved()``: MetaWorld's ``info["success"]`` after the latest step."""

    def holds(self, values: Mapping[str, Any]) -> bool:
        return self.world.success()


# ---- actions


class _Action(_MWLeaf):
    """A stateful action with a step budget.

    Every tick (the first from ``on_start``, later ones from ``on_running``):
    SUCCESS when ``done()``; FAILURE when ``check()`` gives a reason or the
    budget is spent; otherwise ``command()`` sets this tick's motion and the
    leaf stays RUNNING.  ``begin()`` runs once, on the first tick.
    """

    def __init__(self, world: MetaWorldWorld, spec: LeafSpec) -> None:
        super().__init__(world, spec)
        self.values: dict[str, Any] = {}
        self.ticks = 0

    def budget(self) -> int:
        return int(self.values.get("budget", 100))

    def begin(self) -> str | None:
        """Latch goals; return a failure message to fail at once."""
        return None

    def done(self) -> bool:
        raise NotImplementedError

    def command(self) -> None:
        """Set this tick's motion; by default none: the hand holds still."""

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        self.values = self.read(inputs)
        self.ticks = 0
        self.message = ""
        if self.world.episode_over:
            return self.fail("the episode is over")
        problem = self.begin()
        if problem is not None:
            return self.fail(problem)
        return self._tick()

    def on_running(self, inputs: Mapping[str, Any]) -> Status:
        self.ticks += 1
        if self.world.episode_over:
            self.world.stop(self)
            return self.fail("the episode is over")
        return self._tick()

    def _tick(self) -> Status:
        if self.done():
            self.world.stop(self)
            return Status.SUCCESS
        problem = self.check()
        if problem is not None:
            self.world.stop(self)
            return self.fail(problem)
        if self.ticks >= self.budget():
            self.world.stop(self)
            return self.fail(f"`{self.spec.id}` ran out of its budget of {self.budget()} steps")
        self.command()
        return Status.RUNNING

    def check(self) -> str | None:
        """A reason to give up now (checked every tick before the budget)."""
        return None


_MOTION_PORTS: Ports = {
    "tol": (_as_float, 0.01),
    "axes": (_AXES, "xyz"),
    "gain": (_as_float, 10.0),
    "budget": (_as_int, 100),
}


class Reach(_Action):
    """``reach(target, dx, dy, dz, tol, axes, gain, budget)``: move the hand to target + offset.

    The goal is latched on the first tick (so ``reach(hand, dz=0.1)`` lifts by
    10 cm) and clipped to the hand's workspace; axes left out of ``axes`` are
    held where they were.  Each tick sets ``clip(gain * (goal - hand), -1, 1)``.
    SUCCESS once the selected coordinates are within ``tol``; FAILURE after
    ``budget`` steps.
    """

    PORTS: ClassVar[Ports] = {"target": (_TARGET, None), **_OFFSET_PORTS, **_MOTION_PORTS}

    def begin(self) -> str | None:
        target = self.values["target"]
        if not self.world.has_point(target):
            return f"{self.world.name} has no point `{target}`"
        hand = self.world.hand()
        self.mask = _mask(self.values)
        goal = np.where(self.mask, self.world.point(target) + _offset(self.values), hand)
        self.goal = self.world.clip_to_workspace(goal)
        return None

    def done(self) -> bool:
        error = self.goal - self.world.hand()
        return bool(np.linalg.norm(error[self.mask]) <= self.values["tol"])

    def command(self) -> None:
        self.world.set_motion(self.values["gain"] * (self.goal - self.world.hand()), self)


class Drive(_Action):
    """``push``/``pull``/``carry(item, to, dx, dy, dz, tol, axes, gain, budget)``.

    Move point ``item`` to ``to`` + offset (latched on the first tick) by moving
    the hand along the item's remaining error: each tick sets
    ``clip(gain * (goal - item), -1, 1)`` on the selected axes and holds the hand
    on the others.  The hand must be in contact with the item (pushing, hooking)
    or hold it (``carry``).  SUCCESS once the selected coordinates of the item are
    within ``tol``; FAILURE after ``budget`` steps (for instance when the item
    does not follow the hand).
    """

    PORTS: ClassVar[Ports] = {
        "item": (_TARGET, None),
        "to": (_TARGET, None),
        **_OFFSET_PORTS,
        **_MOTION_PORTS,
        "tol": (_as_float, 0.02),
        "budget": (_as_int, 150),
    }
    NEEDS_GRIP: ClassVar[bool] = False

    def begin(self) -> str | None:
        world = self.world
        for port in ("item", "to"):
            if not world.has_point(self.values[port]):
                return f"{world.name} has no point `{self.values[port]}`"
        self.mask = _mask(self.values)
        self.goal = world.point(self.values["to"]) + _offset(self.values)
        self.hold = world.hand()
        return None

    def error(self) -> Any:
        return self.goal - self.world.point(self.values["item"])

    def done(self) -> bool:
        return bool(np.linalg.norm(self.error()[self.mask]) <= self.values["tol"])

    def check(self) -> str | None:
        if self.NEEDS_GRIP and not self.world.holding():
            return f"`{self.spec.id}`: not holding `{self.values['item']}`"
        return None

    def command(self) -> None:
        motion = np.where(self.mask, self.error(), self.hold - self.world.hand())
        self.world.set_motion(self.values["gain"] * motion, self)


class Push(Drive):
    """``push(item, to, ...)``: push ``item`` (a button, a nail) with the hand until it is at ``to``."""


class Pull(Drive):
    """``pull(item, to, ...)``: drag a hooked ``item`` (a drawer handle) until it is at ``to``."""


class Carry(Drive):
    """``carry(item, to, ...)``: move a held ``item`` to ``to``; fails as soon as it is dropped."""

    NEEDS_GRIP = True


class _Fingers(_Action):
    """Shared by grasp and release: set the grip command, then watch the finger gap settle."""

    MIN_TICKS: ClassVar[int] = 5
    SETTLED_TICKS: ClassVar[int] = 3

    def set_grip(self, command: float) -> None:
        self.world.grip = command
        self.last_gap = self.world.finger_gap()
        self.still = 0
        self.seen = -1

    def settled(self) -> bool:
        """Whether the gap has changed by less than GAP_SETTLE for SETTLED_TICKS steps."""
        if self.seen != self.ticks:  # update once per tick, however often asked
            self.seen = self.ticks
            gap = self.world.finger_gap()
            moving = abs(gap - self.last_gap) >= GAP_SETTLE
            self.still = 0 if moving or self.ticks == 0 else self.still + 1
            self.last_gap = gap
        return self.ticks >= self.MIN_TICKS and self.still >= self.SETTLED_TICKS


class Grasp(_Fingers):
    """``grasp(effort, budget)``: close the fingers with ``effort`` and hold the hand still.

    SUCCESS once the finger gap has settled with the part between the pads
    (``holding()``); FAILURE if they settled on nothing, or after ``budget`` steps.
    """

    PORTS: ClassVar[Ports] = {"effort": (_as_float, 0.8), "budget": (_as_int, 40)}

    def begin(self) -> str | None:
        if not 0.0 < self.values["effort"] <= 1.0:
            return f"grasp effort must lie in (0, 1], got {self.values['effort']}"
        self.set_grip(self.values["effort"])
        return None

    def done(self) -> bool:
        return self.settled() and self.world.holding()

    def check(self) -> str | None:
        return "the fingers closed on nothing" if self.settled() else None


class Release(_Fingers):
    """``release(budget)``: open the fingers and hold the hand still until they are open."""

    PORTS: ClassVar[Ports] = {"budget": (_as_int, 30)}

    def begin(self) -> str | None:
        self.set_grip(-1.0)
        return None

    def done(self) -> bool:
        return self.world.finger_gap() >= GAP_OPEN or self.settled()


class Wait(_Action):
    """``wait(steps)``: hold the hand still for ``steps`` environment steps."""

    PORTS: ClassVar[Ports] = {"steps": (_as_int, 10)}

    def budget(self) -> int:
        return int(self.values["steps"]) + 1

    def done(self) -> bool:
        return bool(self.ticks >= self.values["steps"])


_LEAVES: dict[str, type[_MWLeaf]] = {
    "exists": Exists,
    "near": Near,
    "at": At,
    "holding": Holding,
    "gripper_open": GripperOpen,
    "solved": Solved,
    "reach": Reach,
    "push": Push,
    "pull": Pull,
    "carry": Carry,
    "grasp": Grasp,
    "release": Release,
    "wait": Wait,
}
"""Leaf ID -> implementation; the IDs and ports mirror ``stdlib_skills/metaworld.skill``."""


def resolve_inputs(leaf_id: str, inputs: Mapping[str, Any]) -> dict[str, Any]:
    """The inputs a leaf reads for ``inputs``: converted to the port types, defaults filled in."""
    cls = _LEAVES.get(leaf_id)
    if cls is None:
        raise WorldError(f"no metaworld leaf `{leaf_id}`")
    values: dict[str, Any] = {}
    for port, (convert, default) in cls.PORTS.items():
        raw = inputs.get(port, default)
        if raw is None:
            raise WorldError(f"`{leaf_id}` needs port `{port}`")
        values[port] = convert(raw, port)
    return values


def leaf_ports() -> dict[str, tuple[str, dict[str, Any]]]:
    """Leaf ID -> (kind, {port: default}) for consistency checks against the .skill file."""
    return {
        leaf_id: (cls.KIND, {port: default for port, (_, default) in cls.PORTS.items()})
        for leaf_id, cls in _LEAVES.items()
    }


# --------------------------------------------------------------------------- reference driver


@dataclass(frozen=True, init=False)
class Call:
    """One leaf call: ``Call("reach", target="cube", dz=0.1)``; as a statement of a condition: ``check``."""

    leaf: str
    args: Mapping[str, Any]

    def __init__(self, leaf: str, **args: Any) -> None:
        object.__setattr__(self, "leaf", leaf)
        object.__setattr__(self, "args", dict(args))

    def __hash__(self) -> int:
        return hash((self.leaf, tuple(sorted(self.args.items()))))


@dataclass(frozen=True)
class Not:
    """A negated condition call (``not gripper_open()``)."""

    call: Call


Cond = Call | Not


@dataclass(frozen=True)
class Prim:
    """A primitive: ``Sequence[requires..., Fallback[skip_when, do]]``."""

    do: Call
    requires: tuple[Cond, ...] = ()
    skip_when: Cond | None = None


@dataclass(frozen=True)
class If:
    """``if cond { then } else { orelse }``."""

    cond: Cond
    then: tuple[Step, ...]
    orelse: tuple[Step, ...] = ()


Step = Call | Not | Prim | If | tuple["Step", ...]
"""One statement of a plan: a leaf call (a ``check`` for a condition), a primitive,
an ``if``, or a nested sequence (a tuple: what a skill call expands to)."""


def is_condition(leaf: str) -> bool:
    """Whether ``leaf`` is one of this world's condition leaves."""
    cls = _LEAVES.get(leaf)
    return cls is not None and cls.KIND == "Condition"


def _holds(world: MetaWorldWorld, cond: Cond) -> bool:
    call = cond.call if isinstance(cond, Not) else cond
    leaf = world.make_leaf(LeafSpec(call.leaf, "Condition", {}, f"plan/{call.leaf}"))
    value = leaf.on_start(call.args) is Status.SUCCESS
    return not value if isinstance(cond, Not) else value


def _run_action(world: MetaWorldWorld, call: Call, log: Callable[[str], None] | None) -> Status:
    leaf = world.make_leaf(LeafSpec(call.leaf, "Action", {}, f"plan/{call.leaf}"))
    status = leaf.on_start(call.args)
    while status is Status.RUNNING:
        world.advance()
        status = leaf.on_running(call.args)
    if log is not None:
        why = f"  ({leaf.message})" if isinstance(leaf, _MWLeaf) and leaf.message else ""
        log(f"step {world.steps:3d}  {call.leaf:<8} {status.value}{why}")
    return status


def run_plan(
    world: MetaWorldWorld,
    plan: Sequence[Step],
    log: Callable[[str], None] | None = None,
) -> Status:
    """Run ``plan`` as a Sequence, each leaf to completion, with ``advance()`` between ticks.

    This mirrors what the executor does for the example tasks: a leaf's first
    tick follows the previous leaf's last tick in the same root tick, and the
    world advances after every tick that leaves a leaf RUNNING.  Returns the
    first FAILURE, or SUCCESS.
    """
    for step in plan:
        if isinstance(step, tuple):
            status = run_plan(world, step, log)
        elif isinstance(step, Prim):
            if not all(_holds(world, cond) for cond in step.requires):
                status = Status.FAILURE
            elif step.skip_when is not None and _holds(world, step.skip_when):
                status = Status.SUCCESS
            else:
                status = _run_action(world, step.do, log)
        elif isinstance(step, If):
            branch = step.then if _holds(world, step.cond) else step.orelse
            status = run_plan(world, branch, log)
        elif isinstance(step, Not) or is_condition(step.leaf):
            status = Status.SUCCESS if _holds(world, step) else Status.FAILURE
        else:
            status = _run_action(world, step, log)
        if status is not Status.SUCCESS:
            return status
    return Status.SUCCESS


# ---- Python mirrors of stdlib_skills/metaworld.skill's primitives and skills


def _offsets(dx: float, dy: float, dz: float) -> dict[str, float]:
    return {"dx": dx, "dy": dy, "dz": dz}


def reach_p(
    target: str,
    dx: float = 0.0,
    dy: float = 0.0,
    dz: float = 0.0,
    axes: str = "xyz",
    tol: float = 0.01,
) -> Prim:
    """Primitive ``Reach``."""
    args = {**_offsets(dx, dy, dz), "tol": tol, "axes": axes}
    return Prim(
        do=Call("reach", target=target, **args),
        requires=(Call("exists", target=target),),
        skip_when=Call("near", target=target, **args),
    )


def lift_p(height: float = 0.1) -> Prim:
    """Primitive ``Lift``."""
    return Prim(do=Call("reach", target="hand", dz=height))


def grasp_p(effort: float = 0.8) -> Prim:
    """Primitive ``Grasp``."""
    return Prim(do=Call("grasp", effort=effort), skip_when=Call("holding"))


def release_p() -> Prim:
    """Primitive ``Release``."""
    return Prim(do=Call("release"), skip_when=Call("gripper_open"))


def drive_p(
    leaf: str,
    item: str,
    to: str,
    dx: float = 0.0,
    dy: float = 0.0,
    dz: float = 0.0,
    axes: str = "xyz",
    tol: float = 0.02,
) -> Prim:
    """Primitives ``Push``, ``Pull`` (requires both points) and ``Carry`` (requires holding)."""
    args = {**_offsets(dx, dy, dz), "tol": tol, "axes": axes}
    requires: tuple[Cond, ...] = (
        (Call("holding"),)
        if leaf == "carry"
        else (Call("exists", target=item), Call("exists", target=to))
    )
    return Prim(
        do=Call(leaf, item=item, to=to, **args),
        requires=requires,
        skip_when=Call("at", item=item, to=to, **args),
    )


def pick_s(
    item: str,
    dx: float = 0.0,
    dy: float = 0.0,
    dz: float = 0.0,
    hover: float = 0.1,
    lift: float = 0.1,
    effort: float = 0.8,
) -> tuple[Step, ...]:
    """Skill ``pick``."""
    return (
        release_p(),
        reach_p(item, dx=dx, dy=dy, dz=hover),
        reach_p(item, dx=dx, dy=dy, dz=dz),
        grasp_p(effort),
        lift_p(lift),
    )


def place_s(item: str, to: str, dz: float = 0.0, hover: float = 0.1) -> tuple[Step, ...]:
    """Skill ``place``."""
    return (
        drive_p("carry", item, to, dz=hover),
        drive_p("carry", item, to, dz=dz),
        release_p(),
    )


_SOLVED = Call("solved")

REFERENCE_PLANS: dict[str, tuple[Step, ...]] = {
    # examples/metaworld/assembly.skill
    "assembly": (
        pick_s("wrench", dx=-0.02, dz=0.03),
        place_s("nut", "peg", dz=-0.06, hover=0.05),
        _SOLVED,
    ),
    # examples/metaworld/bin_picking.skill
    "bin-picking": (
        If(
            Call("at", item="cube", to="start_bin", dy=0.05, axes="y", tol=0.03),
            (pick_s("cube", dy=-0.015, dz=0.03, hover=0.15),),
            (
                If(
                    Call("at", item="cube", to="start_bin", dy=-0.05, axes="y", tol=0.03),
                    (pick_s("cube", dy=0.015, dz=0.03, hover=0.15),),
                    (pick_s("cube", dz=0.03, hover=0.15),),
                ),
            ),
        ),
        place_s("cube", "bin", dz=0.03, hover=0.15),
        _SOLVED,
    ),
    # examples/metaworld/button_press.skill
    "button-press": (
        release_p(),
        reach_p("button", axes="xz"),
        drive_p("push", "button", "goal", axes="y", tol=0.015),
        _SOLVED,
    ),
    # examples/metaworld/drawer_open.skill
    "drawer-open": (
        release_p(),
        reach_p("handle", dz=0.1),
        reach_p("handle", dz=-0.02),
        drive_p("pull", "handle", "goal", axes="y", tol=0.01),
        _SOLVED,
    ),
    # examples/metaworld/hammer.skill
    "hammer": (
        pick_s("hammer", dx=-0.04, dz=0.02),
        drive_p("carry", "hammer_head", "nail", dy=-0.1),
        drive_p("push", "nail", "goal", axes="y", tol=0.008),
        _SOLVED,
    ),
}
"""Each example task of ``examples/metaworld/`` as a plan for :func:`run_plan`.

Skill calls are expanded (nested tuples) and primitives spelled out with the
arguments they pass to their leaves, so a plan is exactly the sequence of
leaf ticks the compiled tree performs.
"""


def run_task(
    task: str,
    seed: int = 0,
    log: Callable[[str], None] | None = None,
) -> tuple[Status, GoalReport, int]:
    """Run a task's reference plan on a fresh world: (tree status, goal report, env steps)."""
    world = MetaWorldWorld(task, seed)
    try:
        status = run_plan(world, REFERENCE_PLANS[world.task], log)
        return status, world.check_goal(world.task), world.steps
    finally:
        world.close()
