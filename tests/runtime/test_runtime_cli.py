"""``skillc run`` (``run_command``): exit codes, the trace format, bad files, summaries."""

from __future__ import annotations

import json
import signal
from pathlib import Path

import pytest
from click.testing import CliRunner, Result
from rt_support import document
from skillc.compiler.apps.run import run_command

ROOT = Path(__file__).resolve().parents[2]
LEAVES = {"move_to": "Action", "at": "Condition"}
PORTS = {"move_to": '<input_port name="target" type="std::string"/>',
         "at": '<input_port name="target" type="std::string"/>'}


@pytest.fixture
def tree_file(tmp_path: Path) -> Path:
    """A small tree file: go to ``des`` unless already there."""
    body = ('<Sequence><SetBlackboard value="platform" output_key="des"/>'
            '<Fallback><at target="{des}"/><move_to target="{des}"/></Fallback></Sequence>')
    path = tmp_path / "tree.xml"
    path.write_text(document(body, LEAVES, ports=PORTS))
    return path


def invoke(*args: str | Path) -> Result:
    """Run the command (stdout and stderr kept apart)."""
    return CliRunner().invoke(run_command, [str(a) for a in args])


def outcomes(tmp_path: Path, text: str) -> Path:
    """An outcomes file."""
    path = tmp_path / "outcomes.txt"
    path.write_text(text)
    return path


def test_success_summary_on_stdout(tree_file: Path) -> None:
    result = invoke(tree_file, "--world", "scripted")
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines() == ["result: SUCCESS", "ticks: 1",
                                          "sim time: 0.010 s (tick period 0.01 s)"]
    assert result.stderr == ""


def test_trace_to_stdout_puts_the_summary_on_stderr(tree_file: Path, tmp_path: Path) -> None:
    out = outcomes(tmp_path, "at: FAILURE\nmove_to: RUNNING SUCCESS\n")
    result = invoke(tree_file, "--world", "scripted", "--outcomes", out, "--trace", "-")
    assert result.exit_code == 0, result.output
    lines = [json.loads(line) for line in result.stdout.splitlines()]
    assert lines == [
        {"tick": 1, "node": "at", "status": "FAILURE", "inputs": {"target": "platform"}, "uid": 4},
        {"tick": 1, "node": "move_to", "status": "RUNNING", "inputs": {"target": "platform"},
         "uid": 5},
        {"tick": 2, "node": "move_to", "status": "SUCCESS", "inputs": {"target": "platform"},
         "uid": 5},
        {"result": "SUCCESS"},
    ]
    assert "result: SUCCESS" in result.stderr and "ticks: 2" in result.stderr


def test_trace_to_a_file(tree_file: Path, tmp_path: Path) -> None:
    trace = tmp_path / "trace.jsonl"
    out = outcomes(tmp_path, "at: FAILURE\nmove_to: FAILURE\n")
    result = invoke(tree_file, "--world", "scripted", "--outcomes", out, "--trace", trace)
    assert result.exit_code == 1
    assert "result: FAILURE" in result.stdout
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    assert records[-1] == {"result": "FAILURE"}
    assert trace.read_text() == invoke(tree_file, "--world", "scripted", "--outcomes", out,
                                       "--trace", "-").stdout  # deterministic


def test_halts_are_traced(tmp_path: Path) -> None:
    path = tmp_path / "r.xml"
    path.write_text(document('<ReactiveSequence><at target="x"/><move_to target="x"/>'
                             '</ReactiveSequence>', LEAVES, ports=PORTS))
    out = outcomes(tmp_path, "at: SUCCESS FAILURE\nmove_to: RUNNING\n")
    result = invoke(path, "--world", "scripted", "--outcomes", out, "--trace", "-")
    assert result.exit_code == 1
    lines = [json.loads(line) for line in result.stdout.splitlines()]
    assert {"tick": 2, "node": "move_to", "status": "HALTED", "uid": 3} in lines


def test_max_ticks(tree_file: Path, tmp_path: Path) -> None:
    out = outcomes(tmp_path, "at: FAILURE\nmove_to: RUNNING\n")
    result = invoke(tree_file, "--world", "scripted", "--outcomes", out, "--max-ticks", "4")
    assert result.exit_code == 1
    assert "result: RUNNING" in result.stdout and "ticks: 4" in result.stdout
    assert "still RUNNING after 4 ticks" in result.stderr


def test_bad_xml_file(tmp_path: Path) -> None:
    path = tmp_path / "bad.xml"
    path.write_text('<root BTCPP_format="4">\n<BehaviorTree ID="M">\n<Sequence>\n</root>\n')
    result = invoke(path, "--world", "scripted")
    assert result.exit_code == 1
    assert result.stderr.startswith(f"{path}:4:1: error[E040]: ")
    assert "Traceback" not in result.output


def test_load_errors_are_listed(tmp_path: Path) -> None:
    path = tmp_path / "t.xml"
    path.write_text(document('<Sequence><fly/><Repeat><move_to target="a"/></Repeat></Sequence>',
                             LEAVES, ports=PORTS))
    result = invoke(path, "--world", "scripted")
    assert result.exit_code == 1
    errors = [e for e in result.stderr.splitlines() if ": error[" in e]
    assert len(errors) == 2 and all(e.startswith(f"{path}:3:") for e in errors)


def test_missing_file() -> None:
    result = invoke("/nonexistent/tree.xml", "--world", "scripted")
    assert result.exit_code == 1 and "no such file" in result.stderr


def test_bad_outcomes_file(tree_file: Path, tmp_path: Path) -> None:
    out = outcomes(tmp_path, "at: FAILURE\nmove_to RUNNING\n")
    result = invoke(tree_file, "--world", "scripted", "--outcomes", out)
    assert result.exit_code == 1
    assert result.stderr.startswith(f"{out}:2: error: expected 'LEAF_ID: STATUS")


@pytest.mark.parametrize("args", [
    ["--world", "moon"],
    [],
    ["--world", "scripted", "--max-ticks", "0"],
    ["--world", "assembly", "--outcomes", "x.txt"],
    ["--world", "scripted", "--seed", "abc"],
    ["--world", "scripted", "--option", "no_equals_sign"],
    ["--world", "scripted", "--option", "seed=3"],
    ["--world", "scripted", "-O", "3"],
    ["--world", "scripted", "-O2"],  # -O applies to .skill files, not to XML
])
def test_usage_errors_exit_2(tree_file: Path, args: list[str]) -> None:
    result = invoke(tree_file, *args)
    assert result.exit_code == 2, result.output


def test_goal_in_the_scripted_world_is_rejected_before_the_run(tree_file: Path) -> None:
    result = invoke(tree_file, "--world", "scripted", "--goal", "sim_card")
    assert result.exit_code == 2
    assert "the scripted world has no goals" in result.stderr
    assert result.stdout == ""  # nothing ran: no summary


def test_unknown_assembly_goal_is_rejected_before_the_world_is_made(
    tree_file: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("mujoco")
    from skillc.compiler.apps import run

    def no_world(*args: object, **kwargs: object) -> None:
        raise AssertionError("the world was made")

    monkeypatch.setattr(run, "make_world", no_world)
    result = invoke(tree_file, "--world", "assembly", "--goal", "sim_crad")
    assert result.exit_code == 2
    assert "no goal 'sim_crad'" in result.stderr and "did you mean 'sim_card'?" in result.stderr


def test_main_option(tmp_path: Path) -> None:
    path = tmp_path / "two.xml"
    path.write_text('<root BTCPP_format="4"><BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>'
                    '<BehaviorTree ID="B"><AlwaysFailure/></BehaviorTree></root>')
    assert invoke(path, "--world", "scripted").exit_code == 1  # ambiguous
    assert invoke(path, "--world", "scripted", "--main", "A").exit_code == 0
    assert invoke(path, "--world", "scripted", "--main", "B").exit_code == 1


def test_skill_file_is_compiled_on_the_fly() -> None:
    pytest.importorskip("skillc.compiler.api", reason="the compiler API is not available")
    example = ROOT / "examples" / "sim_card.skill"
    if not example.exists():
        pytest.skip("examples/sim_card.skill is not there")
    result = invoke(example, "--world", "scripted", "--trace", "-")
    assert result.exit_code == 0, result.output
    lines = [json.loads(line) for line in result.stdout.splitlines()]
    assert lines[-1] == {"result": "SUCCESS"}
    assert {"tick": 1, "node": "exists", "status": "SUCCESS",
            "inputs": {"target": "sim_card"}, "uid": 6} in lines


def test_bad_skill_file(tmp_path: Path) -> None:
    pytest.importorskip("skillc.compiler.api", reason="the compiler API is not available")
    path = tmp_path / "bad.skill"
    path.write_text("task t {\n    nosuch(\n}\n")
    result = invoke(path, "--world", "scripted")
    assert result.exit_code == 1
    assert "error" in result.stderr and "Traceback" not in result.output


def test_run_O2_without_pyeda_is_an_error_not_a_smaller_O2(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import sys

    pytest.importorskip("skillc.compiler.api", reason="the compiler API is not available")
    path = tmp_path / "t.skill"
    path.write_text("condition a()\naction x()\ntask t { check a() or a()\n x() }\n")
    monkeypatch.setitem(sys.modules, "pyeda.inter", None)  # the import raises ImportError
    result = invoke(path, "--world", "scripted", "-O2")
    assert result.exit_code == 1
    assert "-O2 needs pyeda" in result.stderr and "Traceback" not in result.output
    assert invoke(path, "--world", "scripted", "-O1").exit_code == 0


def test_outcomes_for_a_leaf_the_tree_lacks_are_a_warning(tree_file: Path, tmp_path: Path) -> None:
    # outcome files outlive a tree's edits: a leaf the tree no longer has is ignored
    out = outcomes(tmp_path, "at: FAILURE\nholding: SUCCESS\nmove_to: SUCCESS\n")
    result = invoke(tree_file, "--world", "scripted", "--outcomes", out)
    assert result.exit_code == 0, result.output
    assert result.stderr.splitlines() == [
        f"{out}:2: warning: 'holding' is not a leaf of the tree (its leaves: at, move_to); "
        "its outcomes are ignored"
    ]
    assert result.stdout.splitlines()[0] == "result: SUCCESS"


@pytest.mark.parametrize(("key", "leaf"), [("move_too", "move_to"), ("Move_To", "move_to"),
                                          ("att", "at")])
def test_outcomes_key_that_looks_like_a_typo_is_an_error(
    tree_file: Path, tmp_path: Path, key: str, leaf: str
) -> None:
    out = outcomes(tmp_path, f"at: FAILURE\n{key}: RUNNING\n")
    result = invoke(tree_file, "--world", "scripted", "--outcomes", out)
    assert result.exit_code == 1
    assert result.stderr.strip() == (
        f"{out}:2: error: '{key}' is not a leaf of the tree; did you mean '{leaf}'?"
    )
    assert result.stdout == ""


def test_trace_file_is_written_atomically(tree_file: Path, tmp_path: Path) -> None:
    trace = tmp_path / "trace.jsonl"
    trace.write_text("old\n")
    trace.chmod(0o640)
    assert invoke(tree_file, "--world", "scripted", "--trace", trace).exit_code == 0
    assert trace.read_text().splitlines()[-1] == '{"result": "SUCCESS"}'
    assert oct(trace.stat().st_mode & 0o777) == "0o640"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["trace.jsonl", "tree.xml"]


def test_interrupted_run_says_how_many_ticks_ran(tree_file: Path, tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    # (tests/test_interrupts.py sends real signals to a real process)
    from skillc.runtime.worlds.scripted import ScriptedWorld

    advance = ScriptedWorld.advance

    def advance_then_interrupt(self: ScriptedWorld) -> None:
        advance(self)
        if self.sim_time() >= 0.05 - 1e-9:
            raise KeyboardInterrupt

    monkeypatch.setattr(ScriptedWorld, "advance", advance_then_interrupt)
    out = outcomes(tmp_path, "at: FAILURE\nmove_to: RUNNING\n")
    handler = signal.getsignal(signal.SIGINT)
    try:
        result = invoke(tree_file, "--world", "scripted", "--outcomes", out, "--trace",
                        tmp_path / "t.jsonl")
    finally:  # interrupted() ignores further Ctrl-C on its way out: not in pytest
        signal.signal(signal.SIGINT, handler)
    assert result.exit_code == 130
    assert result.stderr == "interrupted: 5 ticks run\n" and result.stdout == ""
    assert not (tmp_path / "t.jsonl").exists()
