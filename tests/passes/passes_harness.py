"""A trace-comparison harness for the optimiser: same world, same ticks, same actions?

A program is compiled at some ``-O`` level through the public API
(``api.compile_program``), loaded by the runtime (``parse_string`` /
``build_tree``) and ticked against a :class:`TableWorld`, whose leaves are
pure functions of the tick:

* a condition call returns SUCCESS or FAILURE from a hash of
  ``(seed, tick, leaf ID, inputs)`` — the same call gives the same answer for
  the whole root tick, so removing, repeating or reordering condition ticks
  (what ``minimize_conditions`` may do) cannot change what it answers;
* an action call returns SUCCESS, FAILURE or RUNNING from the same kind of
  hash — keyed by the call's text (ID and inputs), not by the leaf instance,
  because ``merge_subtrees`` turns two instances into one shared one.

The observation is the root status of every tick and every *action* event
(tick, ID, inputs, status, halts) of the runtime's trace.  The tree is
ticked a fixed number of times, on past completion (a completed root starts
again), and halted at the end.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from skillc.compiler import api, ir
from skillc.compiler.diagnostics import DiagnosticSink
from skillc.compiler.typecheck import check_program
from skillc.runtime import LeafSpec, Status, TreeError, WorldError, build_tree, parse_string
from skillc.runtime.worlds.base import GoalReport

_CONDITION = (Status.SUCCESS, Status.FAILURE)
_ACTION = (Status.SUCCESS, Status.SUCCESS, Status.FAILURE, Status.RUNNING, Status.RUNNING)


class TableWorld:
    """A world whose leaves answer from a hash of (seed, tick, leaf ID, inputs)."""

    name = "table"
    tick_period = 0.01

    def __init__(self, leaves: Mapping[str, str], seed: int) -> None:
        self._leaves = dict(leaves)
        self.seed = seed
        self.tick = 1

    def leaf_ids(self) -> frozenset[str]:
        """The leaves the tree file declares."""
        return frozenset(self._leaves)

    def make_leaf(self, spec: LeafSpec) -> _TableLeaf:
        """Every instance answers the same table."""
        return _TableLeaf(self, spec.id, spec.kind)

    def outcome(self, leaf_id: str, kind: str, inputs: Mapping[str, Any]) -> Status:
        """The status of ``leaf_id`` called with ``inputs`` at the current tick."""
        key = f"{self.seed}|{self.tick}|{leaf_id}|{sorted(inputs.items())}".encode()
        value = int.from_bytes(hashlib.blake2b(key, digest_size=4).digest(), "big")
        choices = _CONDITION if kind == "Condition" else _ACTION
        return choices[value % len(choices)]

    def advance(self) -> None:
        """The next root tick."""
        self.tick += 1

    def sim_time(self) -> float:
        """Tick N runs at (N - 1) × the tick period, as in the executor."""
        return (self.tick - 1) * self.tick_period

    def check_goal(self, goal: str) -> GoalReport:
        """No goals."""
        raise WorldError("the table world has no goals")

    def close(self) -> None:
        """Nothing to release."""


@dataclass
class _TableLeaf:
    world: TableWorld
    leaf_id: str
    kind: str

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        return self.world.outcome(self.leaf_id, self.kind, inputs)

    on_running = on_start

    def on_halted(self) -> None:
        pass


Observation = tuple[list[str], list[tuple[Any, ...]]]


def compile_ir(program: ir.Program, level: int, main: str | None = None) -> api.CompileResult:
    """Check and compile an IR program at ``-O<level>`` (asserts it compiles)."""
    sink = DiagnosticSink()
    scope = check_program(program, sink)
    assert not sink.has_errors, sink.render()
    result = api.CompileResult(sink=sink, program=program, scope=scope)
    api.compile_program(result, main, level)
    assert result.ok and result.xml is not None, result.render()
    return result


def observe(xml: str, seed: int, ticks: int = 30) -> Observation:
    """Root statuses per tick and the action events of ``ticks`` root ticks."""
    doc = parse_string(xml)
    leaves = doc.declared_leaves()
    world = TableWorld(leaves, seed)
    tree = build_tree(doc, world, trace=True)
    statuses: list[str] = []
    for _ in range(ticks):
        try:
            statuses.append(tree.tick_once().value)
        except TreeError as exc:
            statuses.append(f"ERROR {type(exc).__name__}")
            break
        world.advance()
    tree.halt()
    events = [
        (e["tick"], e["node"], e["status"], tuple(sorted(e.get("inputs", {}).items())))
        for e in tree.trace or []
        if "node" in e and leaves.get(e["node"]) == "Action"
    ]
    return statuses, events
