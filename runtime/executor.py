"""The tick loop: tick the root once per tick, then advance the world by one period.

Tick numbering: the first root tick is tick 1.  Tick ``N`` runs at simulated
time ``(N - 1) * world.tick_period``; the world is advanced after every tick,
so after a run of ``N`` ticks the simulated time is ``N * tick_period``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .errors import TreeError
from .nodes.base import FAILURE, RUNNING, SKIPPED, SUCCESS
from .status import Status
from .tree import Tree
from .worlds.base import World

DEFAULT_MAX_TICKS = 10_000


@dataclass(slots=True)
class RunResult:
    """The outcome of :func:`run`."""

    status: Status
    """SUCCESS or FAILURE; SKIPPED when the root was skipped; RUNNING when max_ticks ran out."""
    ticks: int
    """Root ticks performed."""
    sim_time: float
    """The world's simulated time at the end, in seconds."""
    messages: list[str] = field(default_factory=list)
    """Leaf errors and the reason a run stopped early, in order."""
    trace: list[dict[str, Any]] | None = None
    """Trace records (tracing on), the last one ``{"result": S}``."""

    @property
    def ok(self) -> bool:
        """True when the tree succeeded."""
        return self.status is SUCCESS


def run(tree: Tree, world: World, max_ticks: int = DEFAULT_MAX_TICKS) -> RunResult:
    """Tick ``tree`` against ``world`` until it completes or ``max_ticks`` ticks have run."""
    if max_ticks < 1:
        raise ValueError("max_ticks must be at least 1")
    status: Status = RUNNING
    ticks = 0
    extra: list[str] = []
    tick_once = tree.tick_once
    advance = world.advance
    for _ in range(max_ticks):
        try:
            status = tick_once()
        except TreeError as exc:
            status = FAILURE
            extra.append(f"tick {tree.ctx.tick}: {exc}")
            tree.halt()
            advance()
            ticks += 1
            break
        advance()
        ticks += 1
        if status is not RUNNING:
            break
    if status is RUNNING:
        tree.halt()  # leaves that are still running get on_halted(), like ~Tree()
        extra.append(f"the tree was still RUNNING after {ticks} ticks (--max-ticks); "
                     "counted as a failure")
    elif status is SKIPPED:
        extra.append("the root node was SKIPPED")
    trace = tree.trace
    if trace is not None:
        trace.append({"result": status.value})
    messages = [*tree.messages, *extra]
    return RunResult(status, ticks, world.sim_time(), messages, trace)
