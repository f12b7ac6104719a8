"""``skillc run --btlog``: BT.CPP's FileLogger2 file, read back with the format's definition."""

from __future__ import annotations

import json
import time
from collections import Counter
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.cli import cli
from skillc.runtime.executor import run
from skillc.runtime.loader import build_tree, parse_string
from skillc.runtime.loggers.btlog import BtlogWriter
from skillc.runtime.loggers.observer import hooked
from skillc.runtime.status import Status
from skillc.runtime.worlds.scripted import ScriptedWorld

from ..runtime.rt_support import btcpp_available, document
from .btlog_reader import read_btlog

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _run_cli(tmp_path: Path, source: Path, *args: str) -> tuple[list[dict], Path]:
    log = tmp_path / "run.btlog"
    trace = tmp_path / "run.jsonl"
    result = CliRunner().invoke(cli, ["run", str(source), "--btlog", str(log),
                                      "--trace", str(trace), *args])
    assert log.exists(), result.output
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    return records, log


def check_against_trace(log: Path, records: list[dict], period: float) -> int:
    """Every leaf transition of the log is a record of the trace at the same tick, and every
    trace record is a transition of the log or repeats the status a leaf already had.

    Returns the number of leaf transitions checked."""
    btlog = read_btlog(log)
    nodes = btlog.nodes()
    leaf_ids = {uid: (el.tag if el.tag not in ("Action", "Condition") else el.get("ID"))
                for uid, el in nodes.items() if len(el) == 0 and el.tag != "SubTree"}
    status: dict[int, str] = dict.fromkeys(nodes, "IDLE")
    by_tick: dict[int, list[tuple[int, str, str]]] = {}
    for usec, uid, word in btlog.transitions:
        by_tick.setdefault(round(usec / (period * 1e6)) + 1, []).append((uid, word, ""))
    traced: dict[int, list[tuple[str, str]]] = {}
    for r in records:
        if "node" in r:
            traced.setdefault(r["tick"], []).append((r["node"], r["status"]))
    checked = 0
    for tick in sorted(set(by_tick) | set(traced)):
        before = dict(status)
        expected: Counter[tuple[str, str]] = Counter()
        for uid, word, _ in by_tick.get(tick, []):
            prev = status[uid]
            status[uid] = word
            if uid not in leaf_ids:
                continue
            if word != "IDLE":
                expected[(leaf_ids[uid], word)] += 1
            elif prev == "RUNNING":  # a RUNNING leaf went IDLE: it was halted
                expected[(leaf_ids[uid], "HALTED")] += 1
        got = Counter(traced.get(tick, []))
        assert expected <= got, f"tick {tick}: log {expected} not in trace {got}"
        checked += sum(expected.values())
        for (leaf, word), n in (got - expected).items():  # re-ticks that change nothing
            held = sum(1 for uid, w in before.items() if leaf_ids.get(uid) == leaf and w == word)
            assert n <= held, f"tick {tick}: trace has {n} x {leaf} {word} the log lacks"
    return checked


def test_btlog_of_a_scripted_run_matches_its_trace(tmp_path: Path) -> None:
    outcomes = tmp_path / "outcomes.txt"
    outcomes.write_text("move_to: RUNNING RUNNING SUCCESS\nat: FAILURE\n")
    records, log = _run_cli(tmp_path, EXAMPLES / "sim_card.skill", "--world", "scripted",
                            "--outcomes", str(outcomes))
    btlog = read_btlog(log)
    assert btlog.protocol == 1
    nodes = btlog.nodes()
    assert sorted(nodes) == list(range(1, len(nodes) + 1))  # UIDs 1..N, as BT.CPP numbers them
    assert check_against_trace(log, records, 0.01) > 10
    assert btlog.transitions[0][1:] == (1, "RUNNING")
    assert btlog.transitions[-1][1:] == (1, "IDLE")  # the root completes and is reset


def test_btlog_of_an_assembly_run_matches_its_trace(tmp_path: Path) -> None:
    pytest.importorskip("mujoco", reason="the assembly world needs the sim extra (mujoco)")
    records, log = _run_cli(tmp_path, EXAMPLES / "front_camera.skill", "--world", "assembly")
    assert records[-1] == {"result": "SUCCESS"}
    from skillc.runtime.worlds.assembly import AssemblyWorld

    period = AssemblyWorld(0).tick_period
    assert check_against_trace(log, records, period) > 10


XML = document(
    """
    <Sequence>
      <c/>
      <SubTree ID="S" name="sub"/>
      <ReactiveFallback>
        <c name="again"/>
        <Inverter><a/></Inverter>
      </ReactiveFallback>
      <SubTree ID="S"/>
      <a name="last"/>
    </Sequence>
    """,
    {"c": "Condition", "a": "Action"},
    extra_trees='<BehaviorTree ID="S"><Fallback><c/><a/></Fallback></BehaviorTree>',
)
OUTCOMES = {"c": ["SUCCESS", "FAILURE", "FAILURE", "SUCCESS"], "a": ["RUNNING", "SUCCESS"]}


def _ours(path: Path) -> BtlogWriter:
    doc = parse_string(XML)
    world = ScriptedWorld({"c": "Condition", "a": "Action"},
                          {k: tuple(Status(s) for s in v) for k, v in OUTCOMES.items()})
    tree = hooked(build_tree(doc, world))
    writer = BtlogWriter(path, doc, tree, start_usec=0)
    assert run(tree, world, 50).status is Status.SUCCESS
    writer.close()
    return writer


def _skeleton(xml: str) -> list[tuple[str, dict[str, str]]]:
    from lxml import etree
    from skillc.compiler.btcpp.xml_io import safe_parser

    root = etree.fromstring(xml.encode(), safe_parser())
    out = []
    for el in root.iter():
        if el.tag == "TreeNodesModel":
            break
        out.append((el.tag, dict(el.attrib)))
    return out


@pytest.mark.skipif(not btcpp_available(), reason="behaviortreepy is not installed")
def test_same_uids_xml_and_transitions_as_btcpp(tmp_path: Path) -> None:
    import behaviortreepy as bt

    counters: dict[int, int] = {}
    factory = bt.BehaviorTreeFactory()

    def scripted(leaf: str):  # type: ignore[no-untyped-def]
        def next_status(node):  # type: ignore[no-untyped-def]
            i = counters.get(node.uid(), 0)
            counters[node.uid()] = i + 1
            return getattr(bt.NodeStatus, OUTCOMES[leaf][min(i, len(OUTCOMES[leaf]) - 1)])
        return next_status

    factory.register_simple_condition("c", scripted("c"))
    factory.register_simple_stateful_action("a", scripted("a"), scripted("a"), lambda n: None)
    tree = factory.create_tree_from_text(XML)
    theirs_path = tmp_path / "theirs.btlog"
    logger = bt.FileLogger(tree, str(theirs_path))  # FileLogger2 in BT.CPP 4.x
    while tree.tick_exactly_once() == bt.NodeStatus.RUNNING:
        pass
    # BT.CPP's writer thread drains its queue every 10 ms and drops what is left when the
    # logger is destroyed: wait until the file stops growing before letting it go
    size = -1
    for _ in range(100):
        time.sleep(0.05)
        logger.flush()
        if theirs_path.stat().st_size == size:
            break
        size = theirs_path.stat().st_size
    del logger
    ours = read_btlog(_write_ours(tmp_path))
    theirs = read_btlog(theirs_path)
    assert ours.protocol == theirs.protocol
    assert _skeleton(ours.xml) == _skeleton(theirs.xml)
    assert [t[1:] for t in ours.transitions] == [t[1:] for t in theirs.transitions]


def _write_ours(tmp_path: Path) -> Path:
    path = tmp_path / "ours.btlog"
    _ours(path)
    return path


def test_writer_refuses_another_suffix(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"\.btlog"):
        _ours(tmp_path / "x.log")
