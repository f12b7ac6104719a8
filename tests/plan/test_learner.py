"""The Learner: --learn stores the plan as a skill, `skillc lib` shows its level, plans reuse it."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from click.testing import CliRunner
from skillc.compiler.apps.cli import cli
from skillc.compiler.apps.plan.cli import plan_group

from .conftest import TRANSCRIPTS, TRANSFER

FFC = "put the FFC on its connector, staging it on the platform first"


def _answer(instruction: str, steps: list[dict[str, object]]) -> str:
    return json.dumps({"instruction": instruction, "round": 0, "structured": True,
                       "response": {"choices": [{"message": {"content": json.dumps(
                           {"steps": steps})}}]}})


def test_learn_then_reuse(tmp_path: Path) -> None:
    lib = tmp_path / "transfer.skill"
    shutil.copy(TRANSFER, lib)
    runner = CliRunner()
    first = runner.invoke(plan_group, [FFC, "--library", str(lib), "--replay", str(TRANSCRIPTS),
                                       "--learn", "stage_and_place"])
    assert first.exit_code == 0, first.output
    text = lib.read_text()
    assert "skill stage_and_place(part: Object, place: Location, place2: Location)" in text
    assert "transfer(part, place)" in text and "Learned from `skillc plan`" in text
    assert (tmp_path / "transfer.xml").read_text().count('<BehaviorTree ID="stage_and_place"') == 1
    listing = runner.invoke(cli, ["lib", str(lib)])
    assert "[2] skill     stage_and_place(" in listing.output
    # a second plan uses the learned skill
    transcript = tmp_path / "second.jsonl"
    instruction = "stage the SIM card on the platform, then put it in its slot"
    transcript.write_text(_answer(instruction, [
        {"skill": "stage_and_place", "args": ["sim_card", "platform", "sim_slot"]},
        {"skill": "Move", "args": ["forward"]}]) + "\n")
    second = runner.invoke(plan_group, [instruction, "--library", str(lib), "--replay",
                                        str(transcript)])
    assert second.exit_code == 0, second.output
    assert "stage_and_place(sim_card, platform, sim_slot)" in second.stdout


def test_equal_body_becomes_an_alias(tmp_path: Path) -> None:
    lib = tmp_path / "transfer.skill"
    shutil.copy(TRANSFER, lib)
    transcript = tmp_path / "t.jsonl"
    instruction = "pick the camera and drop it in its slot"
    transcript.write_text(_answer(instruction, [
        {"skill": "MoveTo", "args": ["front_camera"]}, {"skill": "OpenPump", "args": []},
        {"skill": "MoveTo", "args": ["camera_slot"]}, {"skill": "ClosePump", "args": []}]) + "\n")
    result = CliRunner().invoke(plan_group, [instruction, "--library", str(lib), "--replay",
                                             str(transcript), "--learn", "pick_and_drop"])
    assert result.exit_code == 0, result.output
    assert "alias pick_and_drop = transfer" in lib.read_text()


def test_learning_a_taken_name_fails_and_leaves_the_file(tmp_path: Path) -> None:
    lib = tmp_path / "transfer.skill"
    shutil.copy(TRANSFER, lib)
    before = lib.read_text()
    result = CliRunner().invoke(plan_group, [FFC, "--library", str(lib), "--replay",
                                             str(TRANSCRIPTS), "--learn", "transfer"])
    assert result.exit_code == 1 and "already declared" in result.stderr
    assert lib.read_text() == before
