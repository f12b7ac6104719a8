"""Hot reload (``skillc run --watch``): edits swap the tree between ticks, keeping what did not change."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from skillc.compiler.apps.run import load_program
from skillc.runtime.loader import build_tree, parse_file, parse_string
from skillc.runtime.loggers.observer import hooked
from skillc.runtime.reload import ReloadRefused, Watcher, reload_tree
from skillc.runtime.status import Status
from skillc.runtime.worlds.scripted import ScriptedWorld

from ..runtime.rt_support import document

LEAVES = {"a": "Action", "b": "Action", "c": "Condition"}
PORTS = {"a": '<input_port name="x"/>', "b": '<input_port name="x"/>'}
OUTCOMES = {"a": (Status.RUNNING,) * 4 + (Status.SUCCESS,), "b": (Status.SUCCESS,)}


def xml(a_x: str = "1", b_x: str = "1", extra: str = "") -> str:
    return document(f'<Sequence><c/><a x="{a_x}"/><b x="{b_x}"/>{extra}</Sequence>', LEAVES,
                    ports=PORTS)


def start(text: str) -> tuple[object, object, ScriptedWorld]:
    world = ScriptedWorld(LEAVES, OUTCOMES)
    doc = parse_string(text)
    tree = hooked(build_tree(doc, world, trace=True))
    return tree, doc, world


def tick(tree, world, n: int) -> list[Status]:  # type: ignore[no-untyped-def]
    out = []
    for _ in range(n):  # stops when the tree completes
        out.append(tree.tick_once())
        world.advance()
        if out[-1] is not Status.RUNNING:
            break
    return out


def events(tree, leaf: str) -> list[tuple[int, str]]:  # type: ignore[no-untyped-def]
    return [(r["tick"], r["status"]) for r in tree.trace if r["node"] == leaf]


def test_unchanged_running_action_keeps_running() -> None:
    tree, doc, world = start(xml())
    assert tick(tree, world, 2) == [Status.RUNNING] * 2  # a is RUNNING (its 2nd of 4 ticks)
    report = reload_tree(tree, doc, parse_string(xml(b_x="2")), world)  # only b changed
    assert any(path.startswith("a::") for path in report.kept)
    assert report.halted == []
    statuses = tick(tree, world, 5)
    assert statuses[-1] is Status.SUCCESS
    # a went on from its third tick: RUNNING, RUNNING, SUCCESS after the reload, no restart
    assert events(tree, "a") == [(1, "RUNNING"), (2, "RUNNING"), (3, "RUNNING"),
                                 (4, "RUNNING"), (5, "SUCCESS")]
    assert statuses.index(Status.SUCCESS) == 2  # ticks 3, 4, then 5 finishes


def test_changed_running_action_is_halted_and_restarted() -> None:
    tree, doc, world = start(xml())
    tick(tree, world, 2)
    report = reload_tree(tree, doc, parse_string(xml(a_x="2")), world)
    assert [p for p in report.halted if p.startswith("a::")]
    statuses = tick(tree, world, 10)
    a = events(tree, "a")
    assert (2, "HALTED") in a
    # restarted from its first tick: four RUNNING, then SUCCESS
    assert [s for t, s in a if t > 2] == ["RUNNING"] * 4 + ["SUCCESS"]
    assert Status.SUCCESS in statuses


def test_adding_a_child_restarts_the_parent_but_keeps_the_blackboard() -> None:
    text = document('<Sequence><c/><a x="{k}"/>'
                    '</Sequence>', LEAVES, ports=PORTS)
    tree, doc, world = start(text)
    tree.blackboard.set("k", "7")  # as a leaf's output port would
    tick(tree, world, 1)
    new = document('<Sequence><c/><a x="{k}"/><b x="1"/>'
                   '</Sequence>', LEAVES, ports=PORTS)
    report = reload_tree(tree, doc, parse_string(new), world)
    assert report.kept  # b was appended: the Sequence and a keep their state
    assert tree.blackboard.get("k") == "7"


def test_a_file_with_errors_is_refused_and_the_old_tree_runs_on(tmp_path: Path) -> None:
    path = tmp_path / "tree.xml"
    path.write_text(xml())
    tree, doc, world = start(path.read_text())
    said: list[str] = []
    watcher = Watcher(path, tree, doc, world, lambda: parse_file(path), said.append,
                      interval=0)
    tick(tree, world, 2)
    path.write_text(xml().replace("<b ", "<nonexistent "))
    os.utime(path, ns=(1, 1))
    old_root = tree.root
    tick(tree, world, 1)  # the watcher looks before the tick
    assert "reload refused" in said[-1]
    assert tree.root is old_root
    assert tick(tree, world, 3)[-1] is Status.SUCCESS
    assert watcher.reports == []


def test_watcher_reloads_an_edited_skill_file_between_ticks(tmp_path: Path) -> None:
    source = tmp_path / "task.skill"
    body = ('action walk(distance: Int)\naction wave()\ncondition ready()\n\n'
            'task go {\n    ready()\n    walk(3)\n    wave()\n}\n')
    source.write_text(body)
    doc = load_program(source, episodes=False)[0]
    leaves = doc.declared_leaves()
    world = ScriptedWorld(leaves, {"walk": (Status.RUNNING,) * 3 + (Status.SUCCESS,)})
    tree = hooked(build_tree(doc, world, main=doc.main_tree(), trace=True))

    def load():  # type: ignore[no-untyped-def]
        try:
            return load_program(source, episodes=False)[0]
        except Exception as exc:
            raise ReloadRefused(str(exc)) from None

    said: list[str] = []
    watcher = Watcher(source, tree, doc, world, load, said.append, interval=0)
    tick(tree, world, 2)
    source.write_text(body.replace("walk(3)\n    wave()", "walk(3)\n    wave()\n    wave()"))
    os.utime(source, ns=(2, 2))
    source.write_text(body.replace("wave()\n}", "wave()\n    ready()\n}"))
    os.utime(source, ns=(3, 3))
    statuses = tick(tree, world, 6)
    assert watcher.reports, said
    walk = events(tree, "walk")
    if "HALTED" in [s for _, s in walk]:
        pytest.fail(f"walk was restarted: {walk}")
    assert Status.SUCCESS in statuses
    assert [r["node"] for r in tree.trace if r["status"] == "SUCCESS"][-1] == "ready"


def test_run_watch_reloads_an_edit_made_during_the_run(tmp_path: Path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    import json
    import threading

    from click.testing import CliRunner
    from skillc.compiler.apps.cli import cli
    from skillc.runtime import reload as reload_module

    source = tmp_path / "task.skill"
    body = ('action walk(distance: Int)\naction wave(times: Int)\n\n'
            'task go {\n    walk(3)\n    wave(1)\n}\n')
    source.write_text(body)
    outcomes = tmp_path / "outcomes.txt"
    outcomes.write_text("walk: RUNNING*60 SUCCESS\n")  # 0.6 s of simulated time at speed 1
    started = threading.Event()
    original = reload_module.Watcher.__init__

    def init(self, *args, **kwargs):  # type: ignore[no-untyped-def]
        original(self, *args, **kwargs)
        started.set()

    monkeypatch.setattr(reload_module.Watcher, "__init__", init)

    def edit() -> None:
        started.wait(30)
        source.write_text(body.replace("wave(1)", "wave(2)"))
        os.utime(source, ns=(5, 5))

    editor = threading.Thread(target=edit)
    editor.start()
    trace = tmp_path / "trace.jsonl"
    result = CliRunner().invoke(cli, ["run", str(source), "--world", "scripted", "--outcomes",
                                      str(outcomes), "--watch", "--trace", str(trace)])
    editor.join()
    assert result.exit_code == 0, result.output
    assert "reloaded:" in result.output
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    walk = [r["status"] for r in records if r.get("node") == "walk"]
    assert walk == ["RUNNING"] * 60 + ["SUCCESS"]  # never halted, never restarted
    assert [r["inputs"] for r in records if r.get("node") == "wave"] == [{"times": 2}]


def test_reload_in_the_assembly_cell_keeps_a_running_move(tmp_path: Path) -> None:
    pytest.importorskip("mujoco", reason="the assembly world needs the sim extra (mujoco)")
    from skillc.runtime.worlds import make_world

    examples = Path(__file__).resolve().parents[2] / "examples"
    source = tmp_path / "task.skill"
    body = (examples / "front_camera.skill").read_text()
    source.write_text(body)
    include = (examples,)
    doc = load_program(source, episodes=False, include=include)[0]
    world = make_world("assembly", seed=0, leaves=doc.declared_leaves())
    try:
        tree = hooked(build_tree(doc, world, main=doc.main_tree(), trace=True))
        for _ in range(200):  # until the first move_to runs
            tree.tick_once()
            world.advance()
            if any(r["node"] == "move_to" for r in tree.trace or []):
                break
        moving = [r for r in tree.trace if r["node"] == "move_to"]
        assert moving and moving[-1]["status"] == "RUNNING"
        # an edit after the running move: a push forward once the camera is in
        edited = body.replace("transfer(front_camera, camera_slot)",
                              "transfer(front_camera, camera_slot)\n    Move(forward)")
        source.write_text(edited)
        new_doc = load_program(source, episodes=False, include=include)[0]
        report = reload_tree(tree, doc, new_doc, world)
        assert report.halted == []
        status = Status.RUNNING
        for _ in range(5000):
            status = tree.tick_once()
            world.advance()
            if status is not Status.RUNNING:
                break
        assert status is Status.SUCCESS
        assert "HALTED" not in [r["status"] for r in tree.trace if r["node"] == "move_to"]
        assert [r["status"] for r in tree.trace if r["node"] == "move"][-1] == "SUCCESS"
    finally:
        world.close()
