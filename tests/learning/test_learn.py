"""BT-Espresso end to end: the learned tree picks the decision tree's action, in every shape."""

from __future__ import annotations

import itertools
import random
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from skillc.compiler import ir
from skillc.compiler.api import compile_text
from skillc.compiler.apps.learn.evaluate import run_decision
from skillc.compiler.apps.learn.verify import verify
from skillc.compiler.backends.skill_source import format_call
from skillc.compiler.diagnostics import DiagnosticSink
from skillc.compiler.frontends.demos import (
    DONE,
    LearnOptions,
    LearnResult,
    count_nodes,
    learn,
    predict_with_rules,
    read_demos_text,
)
from skillc.compiler.logic import METHODS

from .conftest import demo_text, random_demos

SHAPES = ("fallback", "parallel", "tree")


def learn_text(text: str, **options: object) -> LearnResult:
    sink = DiagnosticSink()
    demos = read_demos_text(text, "demos.jsonl", sink)
    assert demos is not None, sink.render()
    result = learn(demos, LearnOptions(**options))  # type: ignore[arg-type]
    assert result.ok, result.sink.render()
    return result


def picked(result: LearnResult, answers: dict[str, bool]) -> str:
    """The label the learned IR policy's decision runs, by the IR evaluator."""
    assert result.module is not None
    task = next(d for d in result.module.decls if isinstance(d, ir.Skill) and d.is_task)

    def value(call: ir.Call) -> bool:
        return answers[format_call(call)]

    _ok, calls = run_decision(task.body[0], value)
    runs = [c for c in calls if c.name != "note_action"]
    assert len(runs) <= 1, calls
    if not runs:
        return DONE
    text = format_call(runs[0])
    if result.options.history:
        assert calls[0].name == "note_action" and calls[0].args[0].value == ir.Literal(text)
    return text


def every_assignment(result: LearnResult) -> list[tuple[dict[str, bool], str]]:
    """(answers, decision tree label) for every assignment of the learned conditions' variables."""
    assert result.vocab is not None and result.x is not None
    variables = result.vocab.variables
    texts = [format_call(result.vocab.predicate(p)) for p in variables]
    out = []
    for bits in itertools.product((False, True), repeat=len(variables)):
        row = np.array(result.x[0], dtype=float)
        for p, b in zip(variables, bits, strict=True):
            row[p.column] = 1.0 if b else 0.0
        label = str(result.classifier.predict(row.reshape(1, -1))[0])
        assert label == predict_with_rules(result.rules, row)  # type: ignore[arg-type]
        out.append((dict(zip(texts, bits, strict=True)), label))
    return out


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 10_000),
    n_features=st.integers(1, 5),
    n_actions=st.integers(1, 4),
    n_steps=st.integers(1, 12),
    history=st.sampled_from((0, 1, 2)),
    minimizer=st.sampled_from(METHODS),
    shape=st.sampled_from(SHAPES),
)
def test_rules_equal_the_decision_tree_everywhere(
    seed: int, n_features: int, n_actions: int, n_steps: int, history: int, minimizer: str, shape: str
) -> None:
    """With at most 16 boolean features the learned tree equals the decision tree on every state."""
    text = random_demos(random.Random(seed), n_features, n_actions, n_steps)
    result = learn_text(text, minimizer=minimizer, shape=shape, history=history)
    assert not result.unseen_dont_care
    for answers, label in every_assignment(result):
        assert picked(result, answers) == label


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 10_000),
    n_features=st.integers(14, 20),
    n_steps=st.integers(2, 20),
    minimizer=st.sampled_from(("espresso", "none")),
    shape=st.sampled_from(("fallback", "parallel")),
)
def test_unseen_states_as_dont_cares_keep_every_demonstrated_state(
    seed: int, n_features: int, n_steps: int, minimizer: str, shape: str
) -> None:
    """With unseen states as don't-cares the learned tree still agrees on every demonstrated state."""
    text = random_demos(random.Random(seed), n_features, 3, n_steps)
    result = learn_text(text, minimizer=minimizer, shape=shape, history=1, dont_care="unseen")
    assert result.vocab is not None and result.x is not None
    texts = [(p, format_call(result.vocab.predicate(p))) for p in result.vocab.variables]
    labels = [str(c) for c in result.classifier.predict(result.x)]
    for row, label in zip(result.x, labels, strict=True):
        assert picked(result, {t: p.holds(row) for p, t in texts}) == label


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), history=st.sampled_from((0, 2)), shape=st.sampled_from(SHAPES))
def test_verify_runs_the_compiled_xml(seed: int, history: int, shape: str) -> None:
    text = random_demos(random.Random(seed), 3, 3, 6)
    result = learn_text(text, shape=shape, history=history)
    report = verify(result)
    assert report.ok, report.mismatches
    assert report.exhaustive and report.states >= report.seen


def test_verify_catches_a_wrong_tree() -> None:
    text = demo_text([[({"a()": False}, "x()"), ({"a()": True}, "y()"), ({"a()": True}, None)]])
    result = learn_text(text, history=0, shape="parallel")
    assert result.module is not None
    # swap the two actions in the learned module
    source = (result.source or "").replace("    x()", "    TMP()").replace("    y()", "    x()").replace("    TMP()", "    y()")
    from skillc.compiler.frontends.loader import program_from_text

    program = program_from_text(source, "swapped", DiagnosticSink())
    assert program is not None
    result.module = program.root_module
    report = verify(result)
    assert not report.ok and report.mismatch_count >= 2
    assert "the decision tree picks" in report.mismatches[0]


def test_history_tells_aliased_states_apart() -> None:
    # the same world state twice, with different actions: only the last action separates them
    s = {"holding()": False}
    h = {"holding()": True}
    episode = [(s, "pick(a)"), (h, "place(b)"), (s, "pick(c)"), (h, "place(d)"), (s, None)]
    without = learn_text(demo_text([episode, episode]), history=0)
    assert any(d.code.code == "W151" for d in without.sink.diagnostics)
    with_history = learn_text(demo_text([episode, episode]), history=4)
    assert not with_history.sink.diagnostics
    assert "last_action_is(" in (with_history.source or "")
    assert verify(with_history).ok


def test_output_compiles_alone_and_is_deterministic(tmp_path: Path) -> None:
    text = demo_text([[
        ({"near(door)": False, "open()": False}, "go_to(door)"),
        ({"near(door)": True, "open()": False}, "push(door, side=left, force=2)"),
        ({"near(door)": True, "open()": True}, 'say("done")'),
        ({"near(door)": True, "open()": True}, None),
    ]])
    a = learn_text(text)
    b = learn_text(text)
    assert a.source == b.source
    path = tmp_path / "learned.skill"
    path.write_text(a.source or "")
    compiled = compile_text(a.source or "", shown="learned.skill")
    assert compiled.ok, compiled.render()
    assert compiled.main == "learned"
    assert "object door, left" in (a.source or "")
    assert "action push(side: Object, force: Float)" in (a.source or "") or "action push(arg1: Object" in (a.source or "")
    assert "skill learned_episode()" in (a.source or "")


def test_numeric_features_become_threshold_conditions() -> None:
    episode = [({"dist(door)": 2.0}, "walk()"), ({"dist(door)": 1.25}, "walk()"),
               ({"dist(door)": 0.5}, "open()"), ({"dist(door)": 0.125}, None)]
    result = learn_text(demo_text([episode]), history=0)
    src = result.source or ""
    assert "condition dist_at_most(arg1: Object, limit: Float)" in src
    assert "dist_at_most(door, 0.8" in src or "dist_at_most(door, 1.0)" in src or "dist_at_most(door, 0.5)" in src
    report = verify(result)
    assert report.ok and not report.exhaustive


def test_name_and_episode_loop() -> None:
    text = demo_text([[({"a()": False}, "x()"), ({"a()": True}, None)]])
    result = learn_text(text, name="wipe", history=0)
    src = result.source or ""
    assert "task wipe {" in src and "skill wipe_episode()" in src
    assert "until a() max 10 {" in src
    nodes = count_nodes(compile_text(src).xml or "", "wipe")
    assert nodes > 0


def test_single_action_needs_no_condition() -> None:
    text = demo_text([[({"a()": False}, "x()"), ({"a()": True}, "x()")]])
    result = learn_text(text, history=0)
    assert "check" not in (result.source or "").split("task learned")[1]


@pytest.mark.parametrize("shape", SHAPES)
def test_every_shape_on_the_flip_demonstrations(shape: str) -> None:
    from .conftest import DEMOS

    text = (DEMOS / "flip.jsonl").read_text()
    sink = DiagnosticSink()
    demos = read_demos_text(text, "flip.jsonl", sink, base_dir=DEMOS)
    assert demos is not None
    result = learn(demos, LearnOptions(shape=shape))
    report = verify(result, DEMOS)
    assert report.ok, report.mismatches
    assert "Flip(sim_card)" in (result.source or "")


def test_same_input_same_output_whatever_ran_before() -> None:
    """Espresso is run so that its answer does not depend on earlier calls in the process."""
    text = random_demos(random.Random(7), 24, 5, 60, n_episodes=5)
    first = learn_text(text, history=0, dont_care="none").source
    for _ in range(3):
        learn_text(random_demos(random.Random(8), 10, 3, 20), history=1)
        assert learn_text(text, history=0, dont_care="none").source == first
