"""The tick loop, the scripted world and the worlds registry."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pytest
from rt_support import document
from skillc.runtime.executor import run
from skillc.runtime.loader import load_tree
from skillc.runtime.status import Status
from skillc.runtime.worlds import WORLDS, make_world
from skillc.runtime.worlds.base import GoalReport, LeafSpec, WorldError
from skillc.runtime.worlds.scripted import OutcomesError, ScriptedWorld, parse_outcomes

LEAVES = {"a": "Action", "b": "Action", "c": "Condition"}


def scripted(outcomes: str = "", leaves: Mapping[str, str] = LEAVES) -> ScriptedWorld:
    """A scripted world reading ``outcomes``."""
    return ScriptedWorld(leaves, parse_outcomes(outcomes))


# --------------------------------------------------------------------------- outcomes files


def test_outcomes_format() -> None:
    table = parse_outcomes("# header\n\na: RUNNING running SUCCESS  # trailing\n"
                           "b:FAILURE*2 SUCCESS\n")
    assert table == {"a": (Status.RUNNING, Status.RUNNING, Status.SUCCESS),
                     "b": (Status.FAILURE, Status.FAILURE, Status.SUCCESS)}


@pytest.mark.parametrize(("text", "line", "fragment"), [
    ("a: SUCCESS\nb SUCCESS\n", 2, "expected 'LEAF_ID: STATUS"),
    ("a: DONE\n", 1, "unknown status 'DONE'"),
    ("\n\na:\n", 3, "no status given"),
    ("a: SUCCESS\na: FAILURE\n", 2, "already scripted on line 1"),
    ("a: RUNNING*0\n", 1, "bad repeat count"),
])
def test_bad_outcome_lines(text: str, line: int, fragment: str) -> None:
    with pytest.raises(OutcomesError) as info:
        parse_outcomes(text, "out.txt")
    assert info.value.line == line and fragment in info.value.message
    assert info.value.render().startswith(f"out.txt:{line}: error: ")


def test_outcomes_must_name_declared_leaves() -> None:
    # a leaf the tree lacks is a warning (outcome files outlive a tree's edits); the
    # typos of a leaf it has stay errors (tests/runtime/test_runtime_cli.py: the CLI)
    world = scripted("zz: SUCCESS")
    assert world.warnings and "'zz' is not a leaf of the tree" in world.warnings[0]
    with pytest.raises(WorldError, match="did you mean 'move_to'"):
        scripted("move_too: SUCCESS", {"move_to": "Action"})
    with pytest.raises(WorldError, match="condition 'c' cannot be RUNNING"):
        scripted("c: RUNNING")


def test_last_status_repeats_and_unlisted_leaves_succeed() -> None:
    world = scripted("a: FAILURE SUCCESS")
    leaf = world.make_leaf(LeafSpec("a", "Action", {}, "a"))
    assert [leaf.on_start({}) for _ in range(4)] == [Status.FAILURE] + [Status.SUCCESS] * 3
    other = world.make_leaf(LeafSpec("b", "Action", {}, "b"))
    assert other.on_start({}) is Status.SUCCESS
    assert world.leaf_ids() == frozenset(LEAVES)


def test_scripted_world_clock_and_goals() -> None:
    world = scripted()
    world.advance()
    world.advance()
    assert world.sim_time() == pytest.approx(0.02)
    with pytest.raises(WorldError, match="no goal"):
        world.check_goal("sim_card")


# --------------------------------------------------------------------------- tick loop


def test_tick_numbering_sim_time_and_trace_format() -> None:
    world = scripted("a: RUNNING RUNNING SUCCESS")
    tree = load_tree(document("<Sequence><a/><b/></Sequence>", LEAVES), world, trace=True)
    result = run(tree, world, max_ticks=10)
    assert result.status is Status.SUCCESS and result.ok
    assert result.ticks == 3
    assert result.sim_time == pytest.approx(3 * world.tick_period)
    assert result.trace == [
        {"tick": 1, "node": "a", "status": "RUNNING", "inputs": {}},
        {"tick": 2, "node": "a", "status": "RUNNING", "inputs": {}},
        {"tick": 3, "node": "a", "status": "SUCCESS", "inputs": {}},
        {"tick": 3, "node": "b", "status": "SUCCESS", "inputs": {}},
        {"result": "SUCCESS"},
    ]


def test_max_ticks_is_a_failure_and_halts_the_running_leaf() -> None:
    world = scripted("a: RUNNING")
    tree = load_tree(document("<a/>", LEAVES), world, trace=True)
    result = run(tree, world, max_ticks=3)
    assert result.status is Status.RUNNING and not result.ok
    assert "still RUNNING after 3 ticks" in result.messages[-1]
    assert result.trace is not None
    assert result.trace[-2:] == [{"tick": 3, "node": "a", "status": "HALTED"},
                                 {"result": "RUNNING"}]


def test_tracing_off_records_nothing() -> None:
    world = scripted()
    tree = load_tree(document("<a/>", LEAVES), world)
    assert tree.trace is None and run(tree, world).trace is None


class _Raising:
    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        raise RuntimeError("motor stalled")

    on_running = on_start

    def on_halted(self) -> None:
        pass


class _RaisingWorld(ScriptedWorld):
    def make_leaf(self, spec: LeafSpec) -> Any:
        return _Raising() if spec.id == "a" else super().make_leaf(spec)


def test_a_raising_leaf_fails_with_its_path_and_the_run_goes_on() -> None:
    world = _RaisingWorld(LEAVES)
    tree = load_tree(document("<Fallback><a/><b/></Fallback>", LEAVES), world, trace=True)
    result = run(tree, world)
    assert result.status is Status.SUCCESS
    assert result.messages == ["tick 1: a::2: leaf 'a' raised RuntimeError: "
                               "motor stalled"]
    assert result.trace is not None
    assert result.trace[0] == {"tick": 1, "node": "a", "status": "FAILURE", "inputs": {},
                               "error": "leaf 'a' raised RuntimeError: motor stalled"}


class _BadStatus(_Raising):
    def on_start(self, inputs: Mapping[str, Any]) -> Any:
        return "SUCCESS"  # a string, not a Status


class _BadWorld(ScriptedWorld):
    def make_leaf(self, spec: LeafSpec) -> Any:
        return _BadStatus()


def test_a_leaf_returning_garbage_fails() -> None:
    world = _BadWorld(LEAVES)
    result = run(load_tree(document("<a/>", LEAVES), world), world)
    assert result.status is Status.FAILURE and "not a Status" in result.messages[0]


def test_tree_errors_end_the_run_as_failure() -> None:
    world = scripted("a: SKIPPED")
    xml = document("<IfThenElse><a/><b/></IfThenElse>", LEAVES)
    result = run(load_tree(xml, world), world)
    assert result.status is Status.FAILURE and "IfThenElse" in result.messages[-1]


def test_skipped_root() -> None:
    world = scripted("a: SKIPPED")
    result = run(load_tree(document("<Sequence><a/></Sequence>", LEAVES), world), world)
    assert result.status is Status.SKIPPED and not result.ok


# --------------------------------------------------------------------------- registry


def test_registry_scripted(tmp_path: Path) -> None:
    out = tmp_path / "o.txt"
    out.write_text("a: FAILURE\n")
    world = make_world("scripted", seed=3, outcomes=out, leaves=LEAVES)
    assert world.name == "scripted" and world.leaf_ids() == frozenset(LEAVES)


def test_registry_errors(tmp_path: Path) -> None:
    with pytest.raises(WorldError, match="known worlds: scripted, assembly, metaworld:<task>"):
        make_world("moon", seed=0, outcomes=None)
    with pytest.raises(WorldError, match="needs a task"):
        make_world("metaworld:", seed=0, outcomes=None)
    with pytest.raises(WorldError, match="only used by the scripted world"):
        make_world("assembly", seed=0, outcomes=tmp_path / "o.txt")
    with pytest.raises(WorldError, match="cannot read the outcomes file"):
        make_world("scripted", seed=0, outcomes=tmp_path / "missing.txt")
    assert WORLDS == ("scripted", "assembly", "metaworld:<task>")


def test_goal_report_type() -> None:
    report = GoalReport("sim_card", True, "seated")
    assert report.success and report.goal == "sim_card"
