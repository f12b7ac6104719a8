"""``skillc run`` (``run_command``): exit codes, the trace format, bad files, summaries."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner, Result
from rt_support import document
from skillc.runtime.cli import run_command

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
        {"tick": 1, "node": "at", "status": "FAILURE", "inputs": {"target": "platform"}},
        {"tick": 1, "node": "move_to", "status": "RUNNING", "inputs": {"target": "platform"}},
        {"tick": 2, "node": "move_to", "status": "SUCCESS", "inputs": {"target": "platform"}},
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
    assert {"tick": 2, "node": "move_to", "status": "HALTED"} in lines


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
    assert result.stderr.startswith(f"{path}:4: error: malformed XML")
    assert "Traceback" not in result.output


def test_load_errors_are_listed(tmp_path: Path) -> None:
    path = tmp_path / "t.xml"
    path.write_text(document('<Sequence><fly/><Repeat><move_to target="a"/></Repeat></Sequence>',
                             LEAVES, ports=PORTS))
    result = invoke(path, "--world", "scripted")
    assert result.exit_code == 1
    errors = result.stderr.splitlines()
    assert len(errors) == 2 and all(e.startswith(f"{path}:3: error: ") for e in errors)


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


def test_goal_in_the_scripted_world_fails(tree_file: Path) -> None:
    result = invoke(tree_file, "--world", "scripted", "--goal", "sim_card")
    assert result.exit_code == 1
    assert "goal sim_card: ERROR" in result.stdout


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
            "inputs": {"target": "sim_card"}} in lines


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
