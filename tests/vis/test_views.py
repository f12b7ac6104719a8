"""``--trace``'s blackboard records and ``skillc run --tree``."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner
from skillc.compiler.apps.cli import cli
from skillc.runtime.executor import run
from skillc.runtime.loader import build_tree, parse_string
from skillc.runtime.loggers.blackboard import BlackboardTracer, merge
from skillc.runtime.loggers.observer import hooked
from skillc.runtime.status import Status
from skillc.runtime.worlds.scripted import ScriptedWorld

from ..runtime.rt_support import document

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_trace_records_the_blackboard_per_tick(tmp_path: Path) -> None:
    trace = tmp_path / "t.jsonl"
    result = CliRunner().invoke(cli, ["run", str(EXAMPLES / "sim_card.skill"), "--world",
                                      "scripted", "--trace", str(trace),
                                      "--trace-blackboard"])
    assert result.exit_code == 0, result.output
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    first = records[0]
    assert first["tick"] == 0
    assert first["blackboard"]["transfer::2/part"] == "sim_card"  # a SubTree literal port
    assert records[-1] == {"result": "SUCCESS"}
    ticks = [r["tick"] for r in records if "tick" in r]
    assert ticks == sorted(ticks)


def test_tracer_records_changes_only() -> None:
    leaves = {"a": "Action"}
    doc = parse_string(document('<a x="{k}"/>', leaves, ports={"a": '<input_port name="x"/>'}))
    world = ScriptedWorld(leaves, {"a": (Status.RUNNING,) * 3 + (Status.SUCCESS,)})
    tree = hooked(build_tree(doc, world, trace=True))
    tree.blackboard.set("k", 1)
    values = iter([1, 2, 2, None])

    def write(t, status):  # type: ignore[no-untyped-def]
        value = next(values)
        if value is None:
            t.blackboard.unset("k")
        else:
            t.blackboard.set("k", value)

    tree.before.append(write)
    tracer = BlackboardTracer(tree)
    result = run(tree, world, 10)
    assert tracer.records == [{"tick": 0, "blackboard": {"k": 1}},
                              {"tick": 2, "blackboard": {"k": 2}},
                              {"tick": 4, "blackboard": {"k": None}}]
    merged = merge(result.trace or [], tracer.records)
    assert "result" in merged[-1]  # (tick 4 reads the emptied entry: FAILURE)
    assert [r.get("tick") for r in merged[:-1]] == sorted(r.get("tick") for r in merged[:-1])


def test_tree_view_prints_the_last_state_off_a_terminal(tmp_path: Path) -> None:
    outcomes = tmp_path / "o.txt"
    outcomes.write_text("exists: FAILURE\n")
    result = CliRunner().invoke(cli, ["run", str(EXAMPLES / "sim_card.skill"), "--world",
                                      "scripted", "--outcomes", str(outcomes), "--tree"])
    assert result.exit_code == 1
    text = result.output
    assert "→ Sequence [✕]" in text
    assert "--> exists [✕]" in text
