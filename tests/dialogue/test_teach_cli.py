"""`skillc teach`: registration, failing loudly without a model, the REPL and the summary."""

from __future__ import annotations

import builtins
from collections.abc import Iterator
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.cli import cli
from skillc.compiler.apps.teach import cli as teach_cli

from .conftest import TASK1, SessionFactory


def test_teach_is_registered() -> None:
    result = CliRunner().invoke(cli, ["teach", "--help"])
    assert result.exit_code == 0
    assert "--script" in result.output and "--no-synonyms" in result.output
    assert "--live" in result.output


def test_without_a_model_it_fails_loudly(tmp_path: Path) -> None:
    script = tmp_path / "d.txt"
    script.write_text("assemble the FFC\n")
    result = CliRunner().invoke(
        cli,
        [
            "teach",
            "--script",
            str(script),
            "--world",
            "scripted",
            "--library",
            str(tmp_path / "lib"),
            "--model",
            str(tmp_path / "no-model"),
        ],
    )
    assert result.exit_code == 1
    assert "error: cannot load the NLU" in result.output
    assert not (tmp_path / "lib").exists()


def test_script_and_summary(
    make_session: SessionFactory, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "task1.txt"
    script.write_text("# task 1\n" + TASK1 + "\n")
    session = make_session(directory=tmp_path / "lib")
    teach_cli._run_script(session, script, None)
    code = teach_cli._report(session)
    out = capsys.readouterr().out
    assert code == 0
    assert "you> assemble the front camera" in out
    assert "robot> transfer is learned." in out
    assert "[task assemble_front_camera (taught): SUCCESS; stored subtrees: 5]" in out
    assert "stored subtrees: 5 (taught skills and tasks: 2, aliases: 0)" in out
    assert "task assemble_front_camera (taught): SUCCESS" in out


def test_unfinished_or_no_task_exits_1(
    make_session: SessionFactory, capsys: pytest.CaptureFixture[str]
) -> None:
    session = make_session()
    assert teach_cli._report(session) == 1
    session.handle("assemble the FFC")
    assert teach_cli._report(session) == 1
    assert "teaching not finished" in capsys.readouterr().err


def test_repl(
    make_session: SessionFactory,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    lines: Iterator[str] = iter(["move to the FFC", ":library", "", ":quit", "never read"])
    monkeypatch.setattr(builtins, "input", lambda prompt="": next(lines))
    session = make_session()
    teach_cli._repl(session, None)
    out = capsys.readouterr().out
    assert "robot> Executing the move to skill." in out
    assert 'import "assembly"' in out
    assert session.last_task is not None and session.last_task.name == "MoveTo"


@pytest.mark.parametrize("word", ["quit", "Exit", "bye.", ":q"])
def test_repl_ends_on_a_plain_quit(
    word: str,
    make_session: SessionFactory,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    lines: Iterator[str] = iter([word, "move to the FFC"])
    monkeypatch.setattr(builtins, "input", lambda prompt="": next(lines))
    session = make_session()
    teach_cli._repl(session, None)
    assert "Executing" not in capsys.readouterr().out
    assert session.last_task is None
