"""Real-time teaching: each instruction runs at once in the world, through the compiled XML.

A session keeps one world for its whole life (the robot does not reset
between utterances).  A step — a primitive taught, or a skill called — is
compiled with the library into a one-call task (:data:`~.library.STEP_TASK`),
loaded by the runtime from that XML and ticked to completion.

Goals: a task corresponds to an NL2BT goal of the world when the world
symbols it uses (its expansion through the library, with the call's
arguments bound) include both a part and that part's final seat
(:data:`GOAL_SEATS`): a task that puts the SIM card into the SIM slot is
checked with the ``sim_card`` goal (seated, pushed home, pump closed); one
that only moves it to the phone is not checked against a goal.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from ... import ir
from ...typecheck import Scope
from .library import STEP_TASK, SkillLibrary

GOAL_SEATS: Mapping[str, Mapping[str, str]] = {
    "assembly": {"front_camera": "camera_slot", "ffc": "ffc_connector", "sim_card": "sim_slot"},
}
"""World → NL2BT goal (a part) → the location the part must end in."""

DEFAULT_STEP_TICKS = 20_000
"""Tick limit of one step (the assembly tasks take a few hundred ticks)."""


class LiveRunner(Protocol):
    """The part of ``skillc.compiler.apps.teach.liveview.LiveView`` a session uses."""

    def run(
        self,
        tree: Any,
        world: Any,
        *,
        label: str,
        max_ticks: int,
        speed: float,
        document: Any = None,
    ) -> Any: ...

    def set_library(self, xml: str, title: str = "") -> None: ...

    def say(self, who: str, text: str) -> None: ...


@dataclass(frozen=True)
class StepResult:
    """The outcome of one executed step."""

    call: str
    status: str
    ticks: int
    sim_time: float
    messages: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        """True when the step's tree succeeded."""
        return self.status == "SUCCESS"

    def summary(self) -> str:
        """``MoveTo(ffc): SUCCESS (96 ticks, 1.92 s simulated)``."""
        return f"{self.call}: {self.status} ({self.ticks} ticks, {self.sim_time:.2f} s simulated)"


@dataclass(frozen=True)
class GoalResult:
    """A goal check after a task."""

    goal: str
    success: bool
    detail: str


@dataclass
class Executor:
    """One world for a session, and the runs of its steps."""

    world_name: str
    seed: int = 0
    live: LiveRunner | None = None
    speed: float = 0.0
    """Real-time factor when a live view watches (0: as fast as possible)."""
    max_ticks: int = DEFAULT_STEP_TICKS
    world_options: dict[str, Any] = field(default_factory=dict)
    _world: Any = field(default=None, init=False, repr=False)
    _start_time: float = field(default=0.0, init=False, repr=False)

    def world(self, library: SkillLibrary) -> Any:
        """The session's world (made at first use; raises ``WorldError``)."""
        if self._world is None:
            from skillc.runtime.worlds import make_world

            leaves = {
                name: "Condition" if d.kind == "condition" else "Action"
                for name, d in library.scope.leaves.items()
            }
            self._world = make_world(
                self.world_name, seed=self.seed, leaves=leaves, **self.world_options
            )
        return self._world

    def run(self, library: SkillLibrary, call: ir.Call, xml: str | None = None) -> StepResult:
        """Compile ``call`` with the library (unless ``xml`` is given) and run it in the world."""
        from skillc.runtime import build_tree, parse_string, run

        from ...backends.skill_source import format_call

        if xml is None:
            xml = library.step_xml(call)
        world = self.world(library)
        doc = parse_string(xml, source=f"<step {format_call(call)}>")
        tree = build_tree(doc, world, main=STEP_TASK)
        shown = format_call(call)
        if self.live is not None:
            result = self.live.run(
                tree, world, label=shown, max_ticks=self.max_ticks, speed=self.speed, document=doc
            )
        else:
            result = run(tree, world, self.max_ticks)
        return StepResult(
            shown, result.status.value, result.ticks, result.sim_time, tuple(result.messages)
        )

    def goals_for(self, symbols: list[str]) -> list[str]:
        """The world's goals that a task using ``symbols`` corresponds to."""
        seats = GOAL_SEATS.get(self.world_name, {})
        used = set(symbols)
        return [part for part, seat in seats.items() if part in used and seat in used]

    def check_goals(self, library: SkillLibrary, goals: list[str]) -> list[GoalResult]:
        """Evaluate the goals in the session's world."""
        world = self.world(library)
        out: list[GoalResult] = []
        for goal in goals:
            report = world.check_goal(goal)
            out.append(GoalResult(report.goal, report.success, report.detail))
        return out

    def close(self) -> None:
        """Release the world."""
        if self._world is not None:
            self._world.close()
            self._world = None


def call_symbols(call: ir.Call, scope: Scope, limit: int = 10_000) -> list[str]:
    """The world symbols a call uses, through skills, with its arguments bound (in order)."""
    out: list[str] = []
    budget = [limit]
    _expand(call, {}, scope, out, budget)
    return out


def _expand(
    call: ir.Call, env: dict[str, str], scope: Scope, out: list[str], budget: list[int]
) -> None:
    budget[0] -= 1
    if budget[0] < 0:
        return
    values: list[str | None] = []
    for arg in call.args:
        v = arg.value
        values.append(env.get(v.id, v.id) if isinstance(v, ir.Name) else None)
    out.extend(v for v in values if v is not None and v in scope.symbols)
    defn = scope.definitions.get(scope.resolve_alias(call.name))
    if not isinstance(defn, ir.Skill):
        return
    bound: dict[str, str] = {}
    positional = [(a, v) for a, v in zip(call.args, values, strict=True) if a.keyword is None]
    for param, (_, value) in zip(defn.params, positional, strict=False):
        if value is not None:
            bound[param.name] = value
    for arg, value in zip(call.args, values, strict=True):
        if arg.keyword is not None and value is not None:
            bound[arg.keyword] = value
    for stmt in ir.walk_body(defn.body):
        if isinstance(stmt, ir.Call):
            _expand(stmt, bound, scope, out, budget)
