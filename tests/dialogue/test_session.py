"""Sessions: real-time execution, task outcomes, synonyms on and off, the script format."""

from __future__ import annotations

from pathlib import Path

import pytest
from skillc.compiler.apps.teach import Executor, SkillLibrary, TeachingSession
from skillc.compiler.apps.teach.cli import read_script
from skillc.compiler.frontends.dialogue.lang_en import ENGLISH

from .conftest import TASK1, TASK2, TASK3, SessionFactory, run_lines
from .fakes import FakeParser, FakeSynonyms

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "dialogues"


def test_every_step_runs_at_once(make_session: SessionFactory) -> None:
    session = make_session()
    turns = [session.handle(u) for u in TASK1.splitlines()]
    ran = [t.runs[0].call for t in turns if t.runs]
    assert ran == ["MoveTo(front_camera)", "OpenPump()", "MoveTo(camera_slot)", "ClosePump()"]
    assert turns[-1].task is not None and turns[-1].task.success
    assert turns[-1].task.how == "taught"


def test_a_top_level_call_is_a_task(make_session: SessionFactory) -> None:
    session = make_session()
    run_lines(session, TASK1)
    turn = session.handle("transfer the SIM card to the phone")
    assert turn.task is not None and turn.task.name == "transfer" and turn.task.how == "called"
    assert session.last_task is turn.task


def test_a_failed_step_fails_the_task(tmp_path: Path) -> None:
    outcomes = tmp_path / "outcomes.txt"
    outcomes.write_text("pump_ready: FAILURE\n")
    executor = Executor("scripted", world_options={"outcomes": outcomes})
    session = TeachingSession(FakeParser(), SkillLibrary.open(tmp_path / "lib"), executor, ENGLISH)
    replies = run_lines(session, TASK1)
    assert any("OpenPump(): FAILURE" in r for r in replies)
    assert session.last_task is not None and not session.last_task.success


def test_unfinished_teaching_is_reported(make_session: SessionFactory) -> None:
    session = make_session()
    run_lines(session, "assemble the SIM card\nmove to the SIM card")
    assert session.unfinished() == ["assemble SIM card"]
    assert session.library.taught() == []


def _count(make_session: SessionFactory, directory: Path, synonyms: bool, script: str) -> int:
    session = make_session(directory=directory, synonyms=synonyms)
    run_lines(session, script)
    assert session.last_task is not None and session.last_task.success
    return session.library.subtree_count()


SYN_TASK2 = """assemble the FFC
carry the FFC to the platform
{answer}
carry the FFC to the FFC connector
that's it"""
TEACH_CARRY = """move to the FFC
open the pump
move to the platform
close the pump
that's it"""


def test_synonyms_store_fewer_subtrees(make_session: SessionFactory, tmp_path: Path) -> None:
    on = SYN_TASK2.format(answer="yes")
    off = SYN_TASK2.format(answer=TEACH_CARRY)
    with_syn = _count(make_session, tmp_path / "on", True, TASK1 + "\n" + on)
    without = _count(make_session, tmp_path / "off", False, TASK1 + "\n" + off)
    assert with_syn < without
    lib_on = SkillLibrary.open(tmp_path / "on")
    assert [a.name for a in lib_on.aliases()] == ["carry"]
    lib_off = SkillLibrary.open(tmp_path / "off")
    assert {s.name for s in lib_off.taught()} >= {"carry", "transfer"}


def test_merge_finds_a_synonym_the_teacher_denied(
    make_session: SessionFactory, tmp_path: Path
) -> None:
    """Said no, then taught the same steps: the merge stores an alias, not a second tree."""
    session = make_session(directory=tmp_path, synonyms=True)
    run_lines(session, TASK1 + "\n" + SYN_TASK2.format(answer="no\n" + TEACH_CARRY))
    assert ("carry", "transfer") in session.merged
    assert [a.name for a in session.library.aliases()] == ["carry"]


def test_examples_succeed_with_the_fake_parser(
    make_session: SessionFactory, tmp_path: Path
) -> None:
    for name in ("task1", "task2", "task3"):
        session = make_session(directory=tmp_path / "seq")
        for number, utterance in read_script(EXAMPLES / f"{name}.txt"):
            session.handle(utterance, number)
        assert session.last_task is not None and session.last_task.success, name
    session = make_session(directory=tmp_path / "all")
    for number, utterance in read_script(EXAMPLES / "all_tasks.txt"):
        session.handle(utterance, number)
    assert session.last_task is not None and session.last_task.name == "assemble_sim_card"


def test_read_script_strips_comments(tmp_path: Path) -> None:
    script = tmp_path / "d.txt"
    script.write_text("# header\n\nassemble the FFC   # a task\n  that's it\n")
    assert read_script(script) == [(3, "assemble the FFC"), (4, "that's it")]


def test_goals_follow_the_parts_and_seats(make_session: SessionFactory) -> None:
    executor = make_session().executor
    executor.world_name = "assembly"
    assert executor.goals_for(["sim_card", "platform", "sim_card", "sim_slot"]) == ["sim_card"]
    assert executor.goals_for(["sim_card", "phone"]) == []
    assert executor.goals_for(["ffc", "ffc_connector", "front_camera"]) == ["ffc"]


@pytest.mark.parametrize("tasks", [[TASK1, TASK2, TASK3]])
def test_all_three_tasks_in_one_session(make_session: SessionFactory, tasks: list[str]) -> None:
    session = make_session()
    for text in tasks:
        run_lines(session, text)
        assert session.last_task is not None and session.last_task.success
    assert len(session.library.taught()) == 4
    assert isinstance(session.synonyms, FakeSynonyms)


def test_synonym_example_dialogues(make_session: SessionFactory, tmp_path: Path) -> None:
    """The measurement dialogues: 8 subtrees with the module, 10 without."""
    counts = {}
    for name, synonyms in [("synonyms_on", True), ("synonyms_off", False)]:
        session = make_session(directory=tmp_path / name, synonyms=synonyms)
        per_task = []
        for number, utterance in read_script(EXAMPLES / f"{name}.txt"):
            if session.handle(utterance, number).task is not None:
                per_task.append(session.library.subtree_count())
        assert session.last_task is not None and session.last_task.success
        counts[name] = per_task
    assert counts == {"synonyms_on": [5, 6, 8], "synonyms_off": [5, 7, 10]}


def test_a_call_that_does_not_check_is_not_understood(
    make_session: SessionFactory, tmp_path: Path
) -> None:
    """A hand-edited library: `turn(side: Side)` cannot take the direction `left`."""
    (tmp_path / "library.skill").write_text(
        'import "assembly"\n\nenum Side { inner, outer }\n\n'
        "skill turn(side: Side) {\n    OpenPump()\n}\n"
    )
    session = make_session(directory=tmp_path)
    turn = session.handle("turn left")
    assert turn.replies[0].startswith("Sorry, I don't understand. (")
    assert not turn.runs and session.last_task is None
