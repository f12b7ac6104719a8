"""A teaching session: utterance → stage I (NLU) → stage II → BT-Generation → run → reply.

One :class:`TeachingSession` is one conversation with one robot: one world
(real-time teaching — every primitive taught and every skill called runs at
once), one library (saved after every change) and one BT-Generation stack.

Tasks: an instruction handled at the top level (nothing being taught) is a
task — a skill *taught* there (its outcome is known when its teaching
completes: every step run while teaching it succeeded) or a skill *called*
there (its run succeeded).  Its goal check is the world's NL2BT goal that it
corresponds to (see :mod:`.execution`); :attr:`TeachingSession.last_task`
is what ``skillc teach`` reports and bases its exit status on.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

from ... import ir
from ...frontends.dialogue.generation import BTGeneration
from ...frontends.dialogue.language import Language
from ...frontends.dialogue.stage2 import (
    SLOT_ORDER,
    Act,
    Context,
    Decision,
    ParseLike,
    PendingSynonym,
    SynonymMatcher,
    decide,
)
from .execution import Executor, GoalResult, StepResult, call_symbols
from .library import LibraryError, SkillLibrary


class UtteranceParser(Protocol):
    """Stage I: anything with ``parse(text) -> Parse`` (the NLU's ``Parser``)."""

    def parse(self, text: str) -> ParseLike:
        """Parse one utterance."""
        ...


@dataclass
class TaskOutcome:
    """A task taught or called at the top level, and how it went."""

    name: str
    how: str
    """``taught`` or ``called``."""
    ok: bool
    goals: list[GoalResult] = field(default_factory=list)

    @property
    def success(self) -> bool:
        """The task's steps succeeded and every goal it corresponds to holds."""
        return self.ok and all(g.success for g in self.goals)

    def lines(self) -> list[str]:
        """Human-readable summary lines."""
        verdict = "SUCCESS" if self.ok else "FAILURE"
        out = [f"task {self.name} ({self.how}): {verdict}"]
        for g in self.goals:
            detail = f" ({g.detail})" if g.detail else ""
            out.append(f"goal {g.goal}: {'PASS' if g.success else 'FAIL'}{detail}")
        return out


@dataclass
class Turn:
    """What one utterance did."""

    number: int
    utterance: str
    intent: str
    decision: Decision
    replies: list[str]
    runs: list[StepResult] = field(default_factory=list)
    task: TaskOutcome | None = None


@dataclass
class TeachingSession:
    """A conversation that teaches (and runs) skills; see the module docstring."""

    parser: UtteranceParser
    library: SkillLibrary
    executor: Executor
    lang: Language
    synonyms: SynonymMatcher | None = None
    """The synonym module; None switches synonym detection and merging off."""
    source: str = "<dialogue>"
    autosave: bool = True
    on_save: Callable[[SkillLibrary], None] | None = None
    generation: BTGeneration = field(default_factory=BTGeneration)
    pending: PendingSynonym | None = None
    last_task: TaskOutcome | None = None
    turns: int = 0
    merged: list[tuple[str, str]] = field(default_factory=list)

    # ---------------------------------------------------------------- turns

    def handle(self, utterance: str, line: int | None = None) -> Turn:
        """Process one utterance: parse, decide, update the trees, run, reply."""
        self.turns += 1
        number = line if line is not None else self.turns
        origin = ir.Origin(
            self.source, number, 1, number, len(utterance) + 1, kind="dialogue", detail=utterance
        )
        parse = self.parser.parse(utterance)
        ctx = Context(
            self.lang, self.library, self.generation.teaching(), self.pending, self.synonyms
        )
        decision = decide(parse, ctx)
        self.pending = decision.pending if decision.act is Act.CONFIRM else None
        turn = Turn(number, utterance, str(parse.intent), decision, [])
        if decision.act is Act.CALL:
            self._call(decision, origin, turn)
        elif decision.act is Act.LEARN:
            self._learn(decision, origin, turn)
        elif decision.act is Act.COMPLETION:
            self._complete(decision, turn)
        else:
            reply = decision.reply
            if decision.act is Act.UNK and decision.note:
                reply = f"{reply} ({decision.note})"
            turn.replies.append(reply)
        return turn

    def _call(self, decision: Decision, origin: ir.Origin, turn: Turn) -> None:
        assert decision.call is not None
        if decision.alias is not None:
            self.library.add(decision.alias)
            self._save()
        turn.replies.append(decision.reply)
        call = ir.Call(decision.call.name, decision.call.args, origin=origin)
        try:
            xml = self.library.step_xml(call)
        except LibraryError as exc:  # e.g. an argument of the wrong type for a hand-written skill
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else "it does not check"
            turn.replies[-1] = f"{self.lang.replies.unknown} ({first})"
            return
        top_level = self.generation.depth == 0
        self.generation.add_call(call)
        result = self.executor.run(self.library, call, xml)
        turn.runs.append(result)
        symbols = call_symbols(call, self.library.scope)
        self.generation.record(result.ok, symbols)
        turn.replies.append(f"  [{result.summary()}]")
        for message in result.messages:
            turn.replies.append(f"  note: {message}")
        if top_level:
            goals = self.executor.check_goals(self.library, self.executor.goals_for(symbols))
            task = TaskOutcome(call.name, "called", result.ok, goals)
            self.last_task = task
            turn.task = task

    def _learn(self, decision: Decision, origin: ir.Origin, turn: Turn) -> None:
        instr = decision.instruction
        assert instr is not None and decision.learn_name is not None
        params = self._params(decision.learn_args)
        self.generation.learn(
            decision.learn_name, instr.display(decision.learn_args), params, origin
        )
        turn.replies.append(decision.reply)

    def _params(self, args: tuple[tuple[str, str], ...]) -> list[tuple[ir.Param, str]]:
        """The new skill's parameters: one per slot of the teaching call (see generation)."""
        out: list[tuple[ir.Param, str]] = []
        for slot, value in args:
            if slot == "direction":
                type_name = "Direction"
            elif slot == "object" and self.library.symbol_kind(value) == "object":
                type_name = "Object"
            else:
                type_name = "Location"
            out.append((ir.Param(slot, ir.TypeRef(type_name)), value))
        assert all(p.name in SLOT_ORDER for p, _ in out)
        return out

    def _complete(self, decision: Decision, turn: Turn) -> None:
        template = self.lang.replies.completion
        for _ in range(decision.complete):
            frame = self.generation.top()
            assert frame is not None
            text = frame.origin.detail
            frame, skill = self.generation.complete(f'Taught by dialogue: "{text}".')
            if skill is None:
                turn.replies.append(
                    f"{self.lang.replies.unknown} (you taught me no step of "
                    f"{frame.phrase}; I forget it)"
                )
                continue
            try:
                self.library.add(skill)
            except LibraryError as exc:  # pragma: no cover - a bug in generation
                turn.replies.append(f"{self.lang.replies.unknown} ({exc})")
                continue
            reply = template.format(skill=frame.phrase)
            if self.synonyms is not None:
                merged = self.library.merge_equal_skills()
                self.merged.extend(merged)
                for dup, kept in merged:
                    reply += f" (It does what `{kept}` does: stored as `alias {dup} = {kept}`.)"
            turn.replies.append(reply)
            self._save()
            if self.generation.depth == 0:
                symbols: list[str] = list(frame.symbols)
                goals = self.executor.check_goals(self.library, self.executor.goals_for(symbols))
                task = TaskOutcome(skill.name, "taught", frame.ok, goals)
                self.last_task = task
                turn.task = task

    def _save(self) -> None:
        if self.autosave and self.library.directory is not None:
            self.library.save()
        if self.on_save is not None:
            self.on_save(self.library)

    # ---------------------------------------------------------------- end

    def unfinished(self) -> list[str]:
        """Skills still being taught (not saved)."""
        return [f.phrase for f in self.generation.stack]

    def close(self) -> None:
        """Release the world."""
        self.executor.close()
