"""``skillc plan`` end to end with replay transcripts: output, summary line, exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler import api
from skillc.compiler.apps.plan.cli import plan_group

from .conftest import SUITE, TRANSCRIPTS, TRANSFER

FFC = "put the FFC on its connector, staging it on the platform first"


def _plan(*args: str) -> tuple[int, dict[str, object], str]:
    result = CliRunner().invoke(plan_group, list(args))
    last = result.stdout.strip().splitlines()[-1]
    return result.exit_code, json.loads(last), result.stderr


def test_plan_writes_a_plan_that_compiles(tmp_path: Path) -> None:
    out = tmp_path / "p.skill"
    code, summary, _ = _plan(FFC, "--library", str(TRANSFER), "--replay", str(TRANSCRIPTS),
                             "-o", str(out))
    assert code == 0
    assert summary == {**summary, "instruction": FFC, "valid": True, "typechecked": True,
                       "dry_run": True, "goal": None, "repairs": 0}
    assert set(summary) == {"instruction", "valid", "typechecked", "repairs", "dry_run", "goal",
                            "tokens", "seconds"}
    assert api.compile_path(out).ok


def test_plan_in_the_simulator_with_its_goal(tmp_path: Path) -> None:
    pytest.importorskip("mujoco")
    out = tmp_path / "p.skill"
    code, summary, err = _plan(FFC, "--library", str(TRANSFER), "--replay", str(TRANSCRIPTS),
                               "--world", "assembly", "--goal", "ffc", "-o", str(out))
    assert code == 0 and summary["goal"] is True, err


def test_flip_is_repaired_after_a_failed_run() -> None:
    pytest.importorskip("mujoco")
    code, summary, err = _plan(
        "the SIM card is face down: flip it on the platform, then assemble it",
        "--library", str(TRANSFER), "--replay", str(TRANSCRIPTS), "--world", "assembly",
        "--goal", "sim_card", "--seed", "0", "--option", "sim_card_face_down=true")
    # seed 0 is face down and the first flip slips: round 1 wraps it in retry(5)
    assert code == 0 and summary["repairs"] == 1, err


def test_no_repairs_means_failure_and_exit_1(tmp_path: Path) -> None:
    out = tmp_path / "p.skill"
    code, summary, err = _plan("assemble the FFC", "--library", str(TRANSFER), "--replay",
                               str(TRANSCRIPTS), "--max-repairs", "0", "-o", str(out))
    assert code == 1 and summary["typechecked"] is False
    assert "missing `des`" in err and not out.exists()


def test_goal_needs_a_world() -> None:
    result = CliRunner().invoke(plan_group, ["x", "--library", str(TRANSFER), "--goal", "ffc"])
    assert result.exit_code == 2


def test_eval_prints_a_table_and_a_summary() -> None:
    result = CliRunner().invoke(plan_group, ["eval", str(SUITE), "--library", str(TRANSFER),
                                             "--replay", str(TRANSCRIPTS)])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    assert summary["tasks"] == 14 and summary["valid_rate"] == 1.0
    assert "flip/1" in result.stdout
