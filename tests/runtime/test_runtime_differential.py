"""Differential test: random trees of standard nodes, our executor vs BehaviorTree.CPP 4.10.

Hypothesis draws trees of the standard controls and decorators over scripted,
port-less leaves (stateful actions and conditions); both executors must give the
same root status and the same leaf ticks and halts, tick by tick.  Ticking goes
on after the root completes, so re-entry (root reset, stale child statuses) is
compared too.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rt_support import btcpp_available, document, run_btcpp, run_ours

pytestmark = pytest.mark.skipif(not btcpp_available(),
                                reason="behaviortreepy (BehaviorTree.CPP 4.10) is not installed")

CONTROLS = ("Sequence", "SequenceWithMemory", "ReactiveSequence", "Fallback", "ReactiveFallback",
            "AsyncSequence", "AsyncFallback", "Parallel", "ParallelAll", "IfThenElse",
            "WhileDoElse")
DECORATORS = ("Inverter", "ForceSuccess", "ForceFailure", "RetryUntilSuccessful", "Repeat",
              "KeepRunningUntilFailure", "Timeout", "RunOnce", "SubTree")
ACTION_STATUSES = ("SUCCESS", "FAILURE", "RUNNING")
CONDITION_STATUSES = ("SUCCESS", "FAILURE")
TICKS = 10


@dataclass
class Gen:
    """Accumulates leaves and subtrees while a tree is drawn."""

    leaves: dict[str, str] = field(default_factory=dict)
    outcomes: dict[str, list[str]] = field(default_factory=dict)
    subtrees: list[str] = field(default_factory=list)


@st.composite
def leaf(draw: st.DrawFn, gen: Gen) -> str:
    """A scripted leaf with a fresh ID, or a constant builtin."""
    choice = draw(st.integers(0, 9))
    if choice == 0:
        return "<AlwaysSuccess/>"
    if choice == 1:
        return "<AlwaysFailure/>"
    kind = "Condition" if choice <= 3 else "Action"
    leaf_id = f"{'C' if kind == 'Condition' else 'A'}{len(gen.leaves)}"
    pool = CONDITION_STATUSES if kind == "Condition" else ACTION_STATUSES
    skipped = draw(st.integers(0, 19)) == 0
    statuses = draw(st.lists(st.sampled_from(pool + (("SKIPPED",) if skipped else ())),
                             min_size=1, max_size=5))
    gen.leaves[leaf_id] = kind
    gen.outcomes[leaf_id] = statuses
    return f'<{leaf_id} name="{leaf_id}"/>'


@st.composite
def node(draw: st.DrawFn, gen: Gen, depth: int) -> str:
    """A subtree of at most ``depth`` levels."""
    if depth == 0 or draw(st.integers(0, 3)) == 0:
        return draw(leaf(gen))
    if draw(st.booleans()):
        ctrl = draw(st.sampled_from(CONTROLS))
        if ctrl in ("IfThenElse", "WhileDoElse"):
            n = draw(st.integers(2, 3))
        else:
            n = draw(st.integers(1, 4))
        children = [draw(node(gen, depth - 1)) for _ in range(n)]
        attrs = ""
        if ctrl == "Parallel":
            s = draw(st.integers(-(n + 1), n))
            f = draw(st.integers(-(n + 1), n))
            attrs = f' success_count="{s}" failure_count="{f}"'
        elif ctrl == "ParallelAll":
            attrs = f' max_failures="{draw(st.integers(-(n + 1), n))}"'
        return f"<{ctrl}{attrs}>" + "".join(children) + f"</{ctrl}>"
    deco = draw(st.sampled_from(DECORATORS))
    child = draw(node(gen, depth - 1))
    if deco == "SubTree":
        tree_id = f"Sub{len(gen.subtrees)}"
        gen.subtrees.append(f'<BehaviorTree ID="{tree_id}">{child}</BehaviorTree>')
        return f'<SubTree ID="{tree_id}"/>'
    attrs = ""
    if deco == "RetryUntilSuccessful":
        attrs = f' num_attempts="{draw(st.integers(-1, 3))}"'
    elif deco == "Repeat":
        attrs = f' num_cycles="{draw(st.integers(-1, 3))}"'
    elif deco == "Timeout":
        attrs = ' msec="100000"'  # never fires: BT.CPP's timer is wall-clock
    elif deco == "RunOnce":
        attrs = f' then_skip="{draw(st.sampled_from(["true", "false"]))}"'
    return f"<{deco}{attrs}>{child}</{deco}>"


@st.composite
def trees(draw: st.DrawFn) -> tuple[str, dict[str, str], dict[str, list[str]]]:
    """A whole document, its leaves and their scripts."""
    gen = Gen()
    body = draw(node(gen, 4))
    xml = document(body, gen.leaves, extra_trees="\n".join(gen.subtrees))
    return xml, gen.leaves, gen.outcomes


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(trees())
def test_random_trees_match_btcpp(case: tuple[str, dict[str, str], dict[str, list[str]]]) -> None:
    """Same root status and leaf ticks/halts, tick by tick, as BehaviorTree.CPP."""
    xml, leaves, outcomes = case
    expected = run_btcpp(xml, leaves, outcomes, TICKS)
    actual = run_ours(xml, leaves, outcomes, TICKS)
    assert actual == expected, xml
