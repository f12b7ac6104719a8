"""Recording (scripted, interactive, MetaWorld policies) and running learned skills in the worlds."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.cli import cli
from skillc.compiler.apps.learn.teachers import record

from .conftest import DEMOS

# --------------------------------------------------------------------------- simulation

pytest.importorskip("mujoco")
sim = pytest.mark.sim


def test_the_flip_teacher_shows_both_orientations_and_the_reflip() -> None:
    from skillc.compiler.apps.learn.teachers.assembly import flip_episode_options

    assert [flip_episode_options(i).get("sim_card_face_down") for i in range(5)] == [
        True, False, True, False, None]
    assert [flip_episode_options(i).get("flip_slips", 0) for i in range(5)] == [1, 0, 2, 0, 0]
    lines = [json.loads(line) for line in (DEMOS / "flip.jsonl").read_text().splitlines()]
    flips = {e: [(d["action"], d["result"]) for d in lines if d["episode"] == e and d["action"] == "Flip(sim_card)"]
             for e in range(4)}
    assert flips[1] == flips[3] == []
    assert flips[0][0] == flips[2][0] == flips[2][1] == ("Flip(sim_card)", "FAILURE")
    assert flips[0][-1] == flips[2][-1] == ("Flip(sim_card)", "SUCCESS")


@sim
@pytest.mark.parametrize(("teacher", "goal", "options"), [
    ("front_camera", "front_camera", {}),
    ("ffc", "ffc", {}),
    ("sim_card", "sim_card", {}),
    ("flip", "sim_card", {"sim_card_face_down": None}),
])
def test_scripted_teacher_learn_and_replay(tmp_path: Path, teacher: str, goal: str, options: dict[str, object]) -> None:
    """Record 6 episodes, learn, and replay on 3 unseen seeds (examples/demos uses 10 and 10)."""
    summary = record("assembly", teacher, episodes=6, seed=100, options={})  # flip: slips at 101, 103
    assert len(summary.records) == 6 and not summary.dropped
    path = tmp_path / f"{teacher}.jsonl"
    with path.open("w") as out:
        from skillc.compiler.apps.learn.teachers.recorder import write_lines

        write_lines(summary.records, out)
    learned = tmp_path / f"{teacher}.skill"
    result = CliRunner().invoke(cli, ["learn", str(path), "--verify", "-o", str(learned)])
    assert result.exit_code == 0, result.output
    flags = [f"--option=sim_card_face_down={'none'}"] if options else []
    replay = CliRunner().invoke(
        cli, ["demo", "eval", str(learned), "--world", "assembly", "--goal", goal, "--seeds", "0,6,9", *flags]
    )
    assert replay.exit_code == 0, replay.output
    assert "success: 3/3" in replay.output


@sim
def test_flip_demonstrations_contain_the_recovery() -> None:
    lines = [json.loads(x) for x in (DEMOS / "flip.jsonl").read_text().splitlines()]
    flips = [x for x in lines if x["action"] == "Flip(sim_card)"]
    assert any(x["result"] == "FAILURE" for x in flips), "a slip and a second flip"
    assert any(not x["state"]["face_up(sim_card)"] for x in lines if x["step"] == 0)
    text = (DEMOS / "flip_learned.skill").read_text()
    # the learned tree tells a face-down card (flip it, again after a slip) from a face-up one
    assert "face_up(sim_card)" in text and 'last_action_is(1, "Flip(sim_card)")' in text
    assert "Flip(sim_card)\n" in text


@sim
def test_interactive_teacher_reads_a_script(tmp_path: Path) -> None:
    # menu: 4 MoveTo(front_camera), 10 OpenPump(), 11 ClosePump(); a typed call; `d` ends the
    # episode, `q` stops before the second one
    script = "?\n4\n99\n10\nm\nMoveTo(camera_slot)\nbogus\n11\nd\nq\n"
    shown = io.StringIO()
    summary = record("assembly", "interactive", episodes=3, seed=5, goal="front_camera",
                     stdin=io.StringIO(script), stdout=shown)
    assert summary.quit and len(summary.records) == 1
    actions = [line["action"] for line in summary.records[0].lines]
    assert actions == ["MoveTo(front_camera)", "OpenPump()", "MoveTo(camera_slot)", "ClosePump()", None]
    assert summary.records[0].goal is True
    text = shown.getvalue()
    assert "4. MoveTo(front_camera)" in text and "no primitive 99" in text and "`bogus`?" in text
    assert "last:  MoveTo(front_camera) -> SUCCESS" in text
    assert text.count("4. MoveTo(front_camera)") == 3  # two episode starts and `m`


@sim
def test_record_command_writes_jsonl(tmp_path: Path) -> None:
    out = tmp_path / "d.jsonl"
    result = CliRunner().invoke(cli, ["demo", "record", "--world", "assembly", "--teacher", "front_camera",
                                      "--episodes", "2", "-o", str(out)])
    assert result.exit_code == 0, result.output
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert len(lines) == 10 and lines[-1]["action"] is None and lines[0]["library"] == "assembly"
    bad = CliRunner().invoke(cli, ["demo", "record", "--world", "assembly", "--teacher", "nobody", "-o", str(out)])
    assert bad.exit_code == 1 and "available: front_camera" in bad.output


@sim
@pytest.mark.parametrize("task", ["drawer-open", "button-press"])
def test_metaworld_policy_demonstrations(tmp_path: Path, task: str) -> None:
    pytest.importorskip("metaworld")
    summary = record(f"metaworld:{task}", "policy", episodes=2, seed=300)
    assert len(summary.records) == 2
    lines = summary.records[0].lines
    assert lines[-1]["action"] is None and lines[-1]["state"]["solved()"]
    assert len(lines) >= 3
    example = DEMOS / f"{task.replace('-', '_')}_learned.skill"
    replay = CliRunner().invoke(cli, ["demo", "eval", str(example), "--world", f"metaworld:{task}",
                                      "--goal", task, "--seeds", "3"])
    assert replay.exit_code == 0, replay.output


@pytest.mark.parametrize(("world", "teacher", "message"), [
    ("moon", "flip", "cannot record in world `moon`"),
    ("scripted", "interactive", "cannot record in world `scripted`"),
    ("assembly", "juggle", "no teacher `juggle` for world assembly; available: front_camera"),
])
def test_record_refuses_unknown_worlds_and_teachers(world: str, teacher: str, message: str) -> None:
    result = CliRunner().invoke(cli, ["demo", "record", "--world", world, "--teacher", teacher,
                                      "-o", "never.jsonl"])
    assert result.exit_code == 1
    assert message in result.output and "Traceback" not in result.output
