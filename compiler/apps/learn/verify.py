"""``skillc learn --verify``: the learned tree picks the decision tree's action.

The check runs the *compiled XML* in skillc's executor — not the decision
tree again, and not the IR — against a probe world:

* every condition leaf answers from the state being checked (by its
  canonical call text, so ``at(sim_card)`` reads the feature ``at(sim_card)``;
  conditions the demonstrations do not record, such as a primitive's
  ``exists(des)``, are true);
* every action leaf succeeds at once and is logged with its arguments.

For each state the policy tree (``task NAME``) is ticked once and its log is
compared with what the decision tree's action does on its own in the same
probe world (one probe skill per action, compiled alongside):
``note_action("A")`` followed by A's leaves, or nothing for a final state.
States checked: every state of the demonstrations, and — when the
predicates the decision tree and the learned conditions test are all
boolean and at most :data:`EXHAUSTIVE_LIMIT` — every assignment of them,
i.e. every state (features that neither tests cannot change either pick).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ... import ir
from ...backends.skill_source import format_call, format_module
from ...frontends.demos import DONE, LearnResult, canonical_text
from ...typecheck import Scope

EXHAUSTIVE_LIMIT = 16
"""Check every state when the tested predicates number at most this many."""

PROBE_PREFIX = "verify_probe_"


@dataclass
class VerifyReport:
    """The outcome of the equivalence check."""

    states: int = 0
    """States checked (seen ones plus, when exhaustive, every assignment)."""
    seen: int = 0
    """Distinct demonstrated states checked."""
    exhaustive: bool = False
    predicates: int = 0
    mismatches: list[str] = field(default_factory=list)
    """One line per disagreeing state (at most :data:`MAX_REPORTED`)."""
    mismatch_count: int = 0
    error: str | None = None

    @property
    def ok(self) -> bool:
        """True when every checked state agrees."""
        return self.error is None and self.mismatch_count == 0

    def summary(self) -> str:
        """One line for the CLI."""
        if self.error is not None:
            return f"verify: could not run the check: {self.error}"
        scope = (
            f"every state of the {self.predicates} tested predicate(s)"
            if self.exhaustive
            else f"the {self.seen} demonstrated state(s)"
        )
        verdict = "ok" if self.ok else f"{self.mismatch_count} state(s) DISAGREE"
        return f"verify: {verdict}: {self.states} state(s) checked in the compiled XML ({scope})"


MAX_REPORTED = 5


class _ProbeLeaf:
    def __init__(self, world: _ProbeWorld, leaf: ir.LeafDecl) -> None:
        self.world = world
        self.leaf = leaf

    def text(self, inputs: Mapping[str, Any]) -> str:
        values: dict[str, ir.Value] = {}
        for param in self.leaf.params:
            if param.name not in inputs:
                continue
            v = inputs[param.name]
            t = param.type.name
            if t == "String":
                values[param.name] = ir.Literal(str(v))
            elif t == "Float":
                values[param.name] = ir.Literal(float(v))
            elif t == "Int":
                values[param.name] = ir.Literal(int(v))
            elif t == "Bool":
                values[param.name] = ir.Literal(bool(v))
            else:
                values[param.name] = ir.Name(str(v))
        return canonical_text(self.leaf.name, self.leaf.params, values)

    def on_start(self, inputs: Mapping[str, Any]) -> Any:
        from skillc.runtime.status import Status

        text = self.text(inputs)
        if self.leaf.kind == "condition":
            return Status.SUCCESS if self.world.answers.get(text, True) else Status.FAILURE
        self.world.log.append(text)
        return Status.SUCCESS

    def on_running(self, inputs: Mapping[str, Any]) -> Any:
        return self.on_start(inputs)

    def on_halted(self) -> None:
        pass


class _ProbeWorld:
    name = "probe"
    tick_period = 0.01

    def __init__(self, scope: Scope) -> None:
        self.scope = scope
        self.answers: dict[str, bool] = {}
        self.log: list[str] = []
        self.time = 0.0

    def leaf_ids(self) -> frozenset[str]:
        return frozenset(self.scope.leaves)

    def make_leaf(self, spec: Any) -> _ProbeLeaf:
        return _ProbeLeaf(self, self.scope.leaves[spec.id])

    def advance(self) -> None:
        self.time += self.tick_period

    def sim_time(self) -> float:
        return self.time

    def check_goal(self, goal: str) -> Any:  # pragma: no cover - not used
        raise NotImplementedError

    def close(self) -> None:
        pass


def _tick(tree: Any) -> None:
    from skillc.runtime.status import Status

    for _ in range(16):
        if tree.tick_once() is not Status.RUNNING:
            return
    tree.halt()


def verify(result: LearnResult, base_dir: Path | None = None) -> VerifyReport:
    """Check the learned file of ``result`` against its decision tree (see the module docstring)."""
    report = VerifyReport()
    if result.module is None or result.rules is None or result.vocab is None or result.x is None:
        report.error = "nothing was learned"
        return report
    rules, vocab, opts = result.rules, result.vocab, result.options
    labels = [c for c in rules.classes if c != DONE]
    probes = [
        ir.Skill(f"{PROBE_PREFIX}{i}", (), (ir.Call(vocab.calls[label].name, vocab.calls[label].args),))
        for i, label in enumerate(labels)
    ]
    module = ir.Module(result.module.path, (*result.module.decls, *probes))
    from ...api import compile_text

    compiled = compile_text(format_module(module), main=opts.name, shown="<verify>", base_dir=base_dir)
    if not compiled.ok or compiled.xml is None or compiled.scope is None:
        report.error = "the learned file does not compile: " + compiled.render().strip()
        return report
    try:
        from skillc.runtime.loader import build_tree, parse_string
    except ImportError as exc:  # pragma: no cover - the runtime ships with the compiler
        report.error = f"the runtime is not available: {exc}"
        return report
    doc = parse_string(compiled.xml, source="<verify>")
    world = _ProbeWorld(compiled.scope)
    policy = build_tree(doc, world, main=opts.name)
    probe_trees = {label: build_tree(doc, world, main=f"{PROBE_PREFIX}{i}") for i, label in enumerate(labels)}

    variables = vocab.variables
    pred_texts = [format_call(vocab.predicate(p)) for p in variables]
    # the predicates the learned conditions test besides the tree's own (none: they are the same)
    world_cols = [c for c in result.space.columns] if result.space else []

    def check(answers: dict[str, bool], label: str, where: str) -> None:
        world.answers = answers
        world.log = []
        _tick(policy)
        got = world.log
        world.log = []
        if label == DONE:
            expected: list[str] = []
        else:
            _tick(probe_trees[label])
            expected = ([format_call(vocab.act(label)[0])] if opts.history > 0 else []) + world.log  # type: ignore[arg-type]
        world.log = []
        report.states += 1
        if got != expected:
            report.mismatch_count += 1
            if len(report.mismatches) < MAX_REPORTED:
                report.mismatches.append(
                    f"{where}: the decision tree picks {label}, the learned tree runs "
                    f"[{', '.join(got)}] instead of [{', '.join(expected)}]"
                )

    # every demonstrated state
    x = result.x
    seen: set[bytes] = set()
    predicted = [str(p) for p in result.classifier.predict(x)]
    steps = _steps(result)
    for row, label, step in zip(x, predicted, steps, strict=True):
        key = row.tobytes()
        if key in seen:
            continue
        seen.add(key)
        answers = {col.text: bool(row[i]) for i, col in enumerate(world_cols) if not col.numeric}
        for p, text in zip(variables, pred_texts, strict=True):
            answers[text] = p.holds(row)
        report.seen += 1
        check(answers, label, f"line {step.line}")

    # every assignment of the tested predicates
    n = len(variables)
    report.predicates = n
    numeric = any(p.limit is not None for p in variables)
    if not result.unseen_dont_care and not numeric and n <= EXHAUSTIVE_LIMIT:
        report.exhaustive = True
        base = {col.text: bool(x[0][i]) for i, col in enumerate(world_cols) if not col.numeric} if len(x) else {}
        import numpy as np

        row0 = np.array(x[0], dtype=np.float64)
        assignments = list(itertools.product((False, True), repeat=n))
        for start in range(0, len(assignments), 4096):
            chunk = assignments[start : start + 4096]
            rows = np.tile(row0, (len(chunk), 1))
            for j, bits in enumerate(chunk):
                for p, b in zip(variables, bits, strict=True):
                    rows[j, p.column] = 1.0 if b else 0.0
            labels_chunk = [str(c) for c in result.classifier.predict(rows)]
            for bits, label in zip(chunk, labels_chunk, strict=True):
                answers = dict(base)
                for text, b in zip(pred_texts, bits, strict=True):
                    answers[text] = b
                where = "state " + ", ".join(f"{t}={int(b)}" for t, b in zip(pred_texts, bits, strict=True))
                check(answers, label, where)
    return report


def _steps(result: LearnResult) -> list[Any]:
    assert result.demos is not None
    out = []
    for episode in result.demos.episodes.values():
        out.extend(episode)
    return out
