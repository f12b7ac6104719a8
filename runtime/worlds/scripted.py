"""The scripted world: leaves return statuses read from an outcomes file.

The outcomes file holds one line per leaf ID::

    # comments and blank lines are allowed
    exists: SUCCESS
    move_to: RUNNING RUNNING SUCCESS     # successive ticks; the last one repeats
    at: FAILURE*2 SUCCESS                # STATUS*N repeats a status N times

A line is ``LEAF_ID: STATUS [STATUS ...]`` with statuses SUCCESS, FAILURE,
RUNNING (and SKIPPED); upper case is the documented form, any case is read.
Leaves that are not listed succeed.  Each instance of a leaf in the tree works
through its own copy of the list: tick ``k`` of that instance (``on_start`` and
``on_running`` both count, halts do not reset it) returns status ``k``.

The world implements exactly the leaves it is given (the file's
``<TreeNodesModel>`` Action and Condition entries); a condition cannot be
scripted RUNNING.  A line for a leaf the tree does not have is ignored with a
warning (:attr:`ScriptedWorld.warnings`): outcome files outlive edits of the
tree, say a minimised tree that no longer tests a condition.  A leaf ID that
looks like a misspelt leaf of the tree (``move_too`` for ``move_to``) is an
error with a hint instead.  Simulated time advances by ``tick_period`` per root tick.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from ..status import Status
from .base import GoalReport, Leaf, LeafSpec, WorldError

_LINE = re.compile(r"\s*([^\s:#]+)\s*:\s*(.*)\Z")
_STATUS = re.compile(r"([A-Za-z]+)(?:\*([0-9]+))?\Z")
_ALLOWED = {"SUCCESS": Status.SUCCESS, "FAILURE": Status.FAILURE, "RUNNING": Status.RUNNING,
            "SKIPPED": Status.SKIPPED}
_MAX_REPEAT = 1_000_000
_SUCCESS = Status.SUCCESS  # a module constant: Status.SUCCESS costs an enum-class lookup
TYPO_CUTOFF = 0.75
"""How alike (difflib's ratio, ignoring case) an unknown leaf ID and a leaf of the tree must be
for the ID to count as a misspelling of it (an error) rather than a leaf the tree lost (a warning)."""


class OutcomesError(WorldError):
    """A line of an outcomes file is invalid."""

    def __init__(self, file: str, line: int, message: str) -> None:
        self.file = file
        self.line = line
        self.message = message
        super().__init__(f"{file}:{line}: {message}")

    def render(self) -> str:
        """``file:line: error: message``."""
        return f"{self.file}:{self.line}: error: {self.message}"


def parse_outcomes(text: str, source: str = "<outcomes>") -> dict[str, tuple[Status, ...]]:
    """Parse an outcomes file into ``{leaf ID: statuses}`` (raises OutcomesError)."""
    return parse_outcome_lines(text, source)[0]


def parse_outcome_lines(
    text: str, source: str = "<outcomes>"
) -> tuple[dict[str, tuple[Status, ...]], dict[str, int]]:
    """:func:`parse_outcomes`, and the line number of each leaf ID."""
    table: dict[str, tuple[Status, ...]] = {}
    lines: dict[str, int] = {}
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        match = _LINE.match(line)
        if not match:
            raise OutcomesError(source, number, f"expected 'LEAF_ID: STATUS [STATUS ...]', "
                                                f"got {raw.strip()!r}")
        leaf_id, rest = match.group(1), match.group(2).split()
        if not rest:
            raise OutcomesError(source, number, f"no status given for '{leaf_id}'")
        if leaf_id in table:
            raise OutcomesError(source, number, f"'{leaf_id}' is already scripted on line "
                                                f"{lines[leaf_id]}")
        statuses: list[Status] = []
        for word in rest:
            sm = _STATUS.match(word)
            status = _ALLOWED.get(sm.group(1).upper()) if sm else None
            if sm is None or status is None:
                raise OutcomesError(source, number, f"unknown status {word!r} (expected "
                                                    "SUCCESS, FAILURE, RUNNING or SKIPPED)")
            count = int(sm.group(2)) if sm.group(2) else 1
            if not 1 <= count <= _MAX_REPEAT:
                raise OutcomesError(source, number, f"bad repeat count in {word!r}")
            statuses.extend([status] * count)
        table[leaf_id] = tuple(statuses)
        lines[leaf_id] = number
    return table, lines


def misspelt_leaf(leaf_id: str, leaves: Iterable[str]) -> str | None:
    """The leaf of ``leaves`` that ``leaf_id`` looks like a misspelling of, if any."""
    by_folded = {leaf.lower(): leaf for leaf in sorted(leaves)}
    close = difflib.get_close_matches(leaf_id.lower(), by_folded, n=1, cutoff=TYPO_CUTOFF)
    return by_folded[close[0]] if close else None


class _Succeed:
    """An unlisted leaf: always SUCCESS."""

    __slots__ = ()

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        return _SUCCESS

    def on_running(self, inputs: Mapping[str, Any]) -> Status:
        return _SUCCESS

    def on_halted(self) -> None:
        pass


class ScriptedLeaf:
    """One leaf instance working through its outcome list."""

    __slots__ = ("index", "last", "outcomes")

    def __init__(self, outcomes: tuple[Status, ...]) -> None:
        self.outcomes = outcomes
        self.last = len(outcomes) - 1
        self.index = 0

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        i = self.index
        if i < self.last:
            self.index = i + 1
            return self.outcomes[i]
        return self.outcomes[self.last]

    on_running = on_start

    def on_halted(self) -> None:
        pass


class ScriptedWorld:
    """A world whose leaves follow an outcomes table; see the module docstring."""

    name = "scripted"

    def __init__(
        self,
        leaves: Mapping[str, str],
        outcomes: Mapping[str, tuple[Status, ...]] | None = None,
        *,
        seed: int = 0,
        tick_period: float = 0.01,
        outcomes_source: str = "<outcomes>",
        outcome_lines: Mapping[str, int] | None = None,
    ) -> None:
        self.tick_period = tick_period
        self.seed = seed
        self._leaves = dict(leaves)  # ID -> "Action" / "Condition"
        self._outcomes = dict(outcomes or {})
        self._ticks = 0
        self._succeed = _Succeed()
        self.warnings: list[str] = []
        """``file:line: warning: …`` for each outcomes line naming a leaf the tree lacks."""
        lines = outcome_lines or {}

        def error(leaf_id: str, message: str) -> WorldError:
            line = lines.get(leaf_id)
            if line is None:
                return WorldError(f"{outcomes_source}: {message}")
            return OutcomesError(outcomes_source, line, message)

        for leaf_id, statuses in list(self._outcomes.items()):
            if leaf_id not in self._leaves:
                typo = misspelt_leaf(leaf_id, self._leaves)
                if typo is not None:
                    raise error(leaf_id, f"'{leaf_id}' is not a leaf of the tree; "
                                         f"did you mean '{typo}'?")
                del self._outcomes[leaf_id]
                line = lines.get(leaf_id)
                where = outcomes_source if line is None else f"{outcomes_source}:{line}"
                known = ", ".join(sorted(self._leaves)) or "none"
                self.warnings.append(f"{where}: warning: '{leaf_id}' is not a leaf of the tree "
                                     f"(its leaves: {known}); its outcomes are ignored")
            elif self._leaves[leaf_id] == "Condition" and Status.RUNNING in statuses:
                raise error(leaf_id, f"condition '{leaf_id}' cannot be RUNNING")

    @classmethod
    def from_file(cls, leaves: Mapping[str, str], path: str | Path | None, *, seed: int = 0,
                  tick_period: float = 0.01) -> ScriptedWorld:
        """A world reading its outcomes from ``path`` (None: every leaf succeeds)."""
        if path is None:
            return cls(leaves, {}, seed=seed, tick_period=tick_period)
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise WorldError(f"{path}: cannot read the outcomes file: {exc.strerror}") from None
        except UnicodeDecodeError:
            raise WorldError(f"{path}: the outcomes file is not UTF-8 text") from None
        table, lines = parse_outcome_lines(text, str(path))
        return cls(leaves, table, seed=seed, tick_period=tick_period, outcomes_source=str(path),
                   outcome_lines=lines)

    def leaf_ids(self) -> frozenset[str]:
        """The leaves declared in the tree file."""
        return frozenset(self._leaves)

    def make_leaf(self, spec: LeafSpec) -> Leaf:
        """A fresh leaf instance with its own position in the outcome list."""
        statuses = self._outcomes.get(spec.id)
        if statuses is None:
            return self._succeed
        return ScriptedLeaf(statuses)

    def advance(self) -> None:
        """One tick period passes."""
        self._ticks += 1

    def sim_time(self) -> float:
        """Ticks so far × tick period."""
        return self._ticks * self.tick_period

    def check_goal(self, goal: str) -> GoalReport:
        """The scripted world defines no goals."""
        raise WorldError(f"the scripted world has no goal '{goal}' (goals exist in the "
                         "assembly and metaworld worlds)")

    def close(self) -> None:
        """Nothing to release."""
