"""A sequential reference driver for the MetaWorld world, and Python mirrors of its examples.

Test and benchmark support, not part of the package: :class:`Call`,
:class:`Not`, :class:`Prim` and :class:`If` spell a plan (a tiny tree language:
a sequence of leaf calls, NL2BT primitives ``Sequence[requires...,
Fallback[skip_when, do]]`` and ifs), :func:`run_plan` runs one on a
:class:`~skillc.runtime.worlds.metaworld.MetaWorldWorld` without the compiler
and executor, and :data:`REFERENCE_PLANS` mirrors each task of
``examples/metaworld/`` statement for statement (``tests/worlds/test_metaworld.py``
checks the mirror against the `.skill` files).

Benchmarks import it as ``tests.worlds.metaworld_mirror`` with the repository
root on ``sys.path``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from skillc.runtime.status import Status
from skillc.runtime.worlds.base import GoalReport, LeafSpec
from skillc.runtime.worlds.metaworld import LEAVES, MetaWorldWorld

__all__ = [
    "REFERENCE_PLANS",
    "Call",
    "Cond",
    "If",
    "Not",
    "Prim",
    "Step",
    "is_condition",
    "run_plan",
    "run_task",
]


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
    cls = LEAVES.get(leaf)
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
        message = getattr(leaf, "message", "")  # every MetaWorld leaf says why it failed
        why = f"  ({message})" if message else ""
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
