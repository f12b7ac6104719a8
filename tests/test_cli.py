"""The `skillc` command line: exit codes, help, `compile -o`, `--main`, `fmt`, `lib`, examples."""

from __future__ import annotations

import json
import os
from pathlib import Path

import click
import pytest
from click.testing import CliRunner, Result
from skillc.compiler import cli as cli_module
from skillc.compiler import fileio
from skillc.compiler.cli import cli

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.skill"))
STDLIB = sorted((ROOT / "stdlib_skills").glob("*.skill"))

TWO_TASKS = "action a()\n\ntask first {\n    a()\n}\n\ntask second {\n    a()\n}\n"
ONE_TASK = "action a()\n\ntask only {\n    a()\n}\n"
UNFORMATTED = "action a()\ntask only {   a() ; a()\n}\n"


def run(*args: str | Path) -> Result:
    result = CliRunner().invoke(cli, [str(a) for a in args])
    assert "Traceback" not in result.output + result.stderr
    return result


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# --------------------------------------------------------------------------- exit codes


def test_exit_0_on_success(tmp_path: Path) -> None:
    path = write(tmp_path, "ok.skill", ONE_TASK)
    assert run("check", path).exit_code == 0
    result = run("compile", path)
    assert result.exit_code == 0 and result.stdout.startswith("<?xml")
    assert result.stderr == ""


def test_exit_1_on_diagnostics(tmp_path: Path) -> None:
    path = write(tmp_path, "bad.skill", "task t { nothing() }\n")
    for command in ("check", "compile", "lib", "fmt"):
        args = [command, path] if command != "fmt" else [command, write(tmp_path, "syn.skill", "task {")]
        result = run(*args)
        assert result.exit_code == 1, command
        assert "error[E0" in result.stderr, command
        assert result.stdout == "", command


def test_warnings_alone_exit_0(tmp_path: Path) -> None:
    path = write(tmp_path, "warn.skill", "action a()\nskill s(x: Int) { a() }\n")
    result = run("check", path)
    assert result.exit_code == 0 and "warning[W101]" in result.stderr


@pytest.mark.parametrize(
    "args",
    [
        [],
        ["no-such-command"],
        ["check"],
        ["compile"],
        ["compile", "x.skill", "--no-such-option"],
        ["fmt", "--check", "--write", "x.skill"],
        ["lib", "--json"],
        ["compile", "a.skill", "b.skill"],
    ],
    ids=lambda a: " ".join(a) or "<none>",
)
def test_exit_2_on_usage_errors(args: list[str]) -> None:
    result = run(*args)
    assert result.exit_code == 2, result.output


def test_check_reports_every_file(tmp_path: Path) -> None:
    good = write(tmp_path, "good.skill", ONE_TASK)
    bad1 = write(tmp_path, "bad1.skill", "task t { x() }\n")
    bad2 = write(tmp_path, "bad2.skill", "task t { y() }\n")
    result = run("check", bad1, good, bad2)
    assert result.exit_code == 1
    assert "bad1.skill" in result.stderr and "bad2.skill" in result.stderr


def test_version() -> None:
    result = run("--version")
    assert result.exit_code == 0 and "version" in result.stdout


# --------------------------------------------------------------------------- help


def _commands() -> list[str]:
    return sorted(cli.commands)


@pytest.mark.parametrize("command", _commands())
def test_help_mentions_every_option(command: str) -> None:
    result = run(command, "--help")
    assert result.exit_code == 0
    cmd = cli.commands[command]
    assert cmd.help and cmd.help.split("\n")[0].strip()[:30] in result.stdout
    for param in cmd.params:
        if isinstance(param, click.Option):
            for opt in param.opts:
                assert opt in result.stdout, f"{command} --help does not mention {opt}"
        else:
            assert (param.human_readable_name or "").upper() in result.stdout


def test_top_level_help_lists_commands() -> None:
    result = run("--help")
    assert result.exit_code == 0
    for command in ("check", "compile", "fmt", "decompile", "lib"):
        assert command in result.stdout


# --------------------------------------------------------------------------- compile -o


def test_compile_output_file_matches_stdout(tmp_path: Path) -> None:
    source = write(tmp_path, "t.skill", ONE_TASK)
    target = tmp_path / "out.xml"
    result = run("compile", source, "-o", target)
    assert result.exit_code == 0 and result.stdout == ""
    assert target.read_text(encoding="utf-8") == run("compile", source).stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.xml", "t.skill"]


def test_compile_output_replaces_an_existing_target(tmp_path: Path) -> None:
    source = write(tmp_path, "t.skill", ONE_TASK)
    target = write(tmp_path, "out.xml", "old content that is longer than nothing " * 1000)
    old_inode = target.stat().st_ino
    assert run("compile", source, "--output", target).exit_code == 0
    text = target.read_text(encoding="utf-8")
    assert text.startswith("<?xml") and text.endswith("</root>\n")
    assert "old content" not in text
    assert target.stat().st_ino != old_inode  # replaced by a rename, not rewritten in place


def test_failed_compile_writes_nothing(tmp_path: Path) -> None:
    source = write(tmp_path, "t.skill", "task t { nothing() }\n")
    target = tmp_path / "out.xml"
    assert run("compile", source, "-o", target).exit_code == 1
    assert not target.exists()
    existing = write(tmp_path, "keep.xml", "keep me")
    assert run("compile", source, "-o", existing).exit_code == 1
    assert existing.read_text(encoding="utf-8") == "keep me"


@pytest.mark.parametrize("failing", ["fsync", "replace"])
def test_interrupted_write_leaves_old_target_and_no_temp(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, failing: str
) -> None:
    """A write that fails half-way: the target is the old file (or absent), no temp file is left."""
    source = write(tmp_path, "t.skill", ONE_TASK)

    def boom(*args: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(fileio.os, failing, boom)
    absent = tmp_path / "new.xml"
    result = run("compile", source, "-o", absent)
    assert result.exit_code == 1 and "cannot write" in result.stderr
    assert not absent.exists()
    existing = write(tmp_path, "old.xml", "previous")
    assert run("compile", source, "-o", existing).exit_code == 1
    assert existing.read_text(encoding="utf-8") == "previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.xml", "t.skill"]


def test_output_into_missing_directory_is_an_error(tmp_path: Path) -> None:
    source = write(tmp_path, "t.skill", ONE_TASK)
    result = run("compile", source, "-o", tmp_path / "no" / "such" / "dir.xml")
    assert result.exit_code == 1 and "cannot write" in result.stderr


def test_write_atomically_directly(tmp_path: Path) -> None:
    target = tmp_path / "x.bin"
    fileio.write_atomically(target, b"one")
    fileio.write_atomically(target, b"two")
    assert target.read_bytes() == b"two"
    assert os.listdir(tmp_path) == ["x.bin"]


# --------------------------------------------------------------------------- --main


def test_main_picks_a_task(tmp_path: Path) -> None:
    source = write(tmp_path, "two.skill", TWO_TASKS)
    result = run("compile", source, "--main", "second")
    assert result.exit_code == 0
    assert 'main_tree_to_execute="second"' in result.stdout


def test_main_unknown_is_e030_with_a_suggestion(tmp_path: Path) -> None:
    source = write(tmp_path, "two.skill", TWO_TASKS)
    result = run("compile", source, "--main", "secnod")
    assert result.exit_code == 1 and result.stdout == ""
    assert "error[E030]" in result.stderr
    assert "`secnod`" in result.stderr
    assert "did you mean `second`?" in result.stderr


def test_several_tasks_without_main_is_e030(tmp_path: Path) -> None:
    source = write(tmp_path, "two.skill", TWO_TASKS)
    result = run("compile", source)
    assert result.exit_code == 1 and result.stdout == ""
    assert "error[E030]" in result.stderr
    assert "first" in result.stderr and "second" in result.stderr
    assert "--main" in result.stderr
    # positioned at the second task's name
    assert "two.skill:7:6:" in result.stderr


def test_main_may_name_a_skill(tmp_path: Path) -> None:
    source = write(tmp_path, "s.skill", "action a()\nskill helper() { a() }\n")
    result = run("compile", source, "--main", "helper")
    assert result.exit_code == 0 and 'main_tree_to_execute="helper"' in result.stdout


def test_library_without_trees_warns_w103(tmp_path: Path) -> None:
    source = write(tmp_path, "decls.skill", 'import "assembly"\n')
    result = run("compile", source)
    assert result.exit_code == 0
    assert "warning[W103]" in result.stderr
    assert "main_tree_to_execute" not in result.stdout


def test_library_with_trees_has_no_main(tmp_path: Path) -> None:
    source = write(tmp_path, "lib.skill", "action a()\nskill s() { a() }\n")
    result = run("compile", source)
    assert result.exit_code == 0 and result.stderr == ""
    assert "main_tree_to_execute" not in result.stdout and '<BehaviorTree ID="s">' in result.stdout


# --------------------------------------------------------------------------- fmt


def test_fmt_check_fails_on_unformatted(tmp_path: Path) -> None:
    path = write(tmp_path, "u.skill", UNFORMATTED)
    result = run("fmt", "--check", path)
    assert result.exit_code == 1 and "not formatted" in result.stderr
    assert result.stdout == ""
    assert path.read_text(encoding="utf-8") == UNFORMATTED


def test_fmt_check_passes_on_formatted(tmp_path: Path) -> None:
    formatted = run("fmt", write(tmp_path, "u.skill", UNFORMATTED)).stdout
    path = write(tmp_path, "f.skill", formatted)
    result = run("fmt", "--check", path)
    assert result.exit_code == 0 and result.stdout == "" and result.stderr == ""


def test_fmt_prints_canonical_source(tmp_path: Path) -> None:
    result = run("fmt", write(tmp_path, "u.skill", UNFORMATTED))
    assert result.exit_code == 0
    assert result.stdout == "action a()\n\ntask only {\n    a()\n    a()\n}\n"


def test_fmt_write_rewrites(tmp_path: Path) -> None:
    path = write(tmp_path, "u.skill", UNFORMATTED)
    result = run("fmt", "-w", path)
    assert result.exit_code == 0 and result.stdout == ""
    assert path.read_text(encoding="utf-8") == "action a()\n\ntask only {\n    a()\n    a()\n}\n"
    assert run("fmt", "--check", path).exit_code == 0
    assert os.listdir(tmp_path) == ["u.skill"]


def test_fmt_write_leaves_formatted_files_alone(tmp_path: Path) -> None:
    path = write(tmp_path, "f.skill", ONE_TASK)
    os.utime(path, (1_000_000, 1_000_000))
    assert run("fmt", "--write", path).exit_code == 0
    assert path.stat().st_mtime == 1_000_000


def test_fmt_write_keeps_a_file_with_syntax_errors(tmp_path: Path) -> None:
    path = write(tmp_path, "bad.skill", "task t { a( }\n")
    assert run("fmt", "-w", path).exit_code == 1
    assert path.read_text(encoding="utf-8") == "task t { a( }\n"


def test_fmt_checks_syntax_only(tmp_path: Path) -> None:
    # Undefined names are the checker's business, not the formatter's.
    path = write(tmp_path, "names.skill", "task t {\n    nothing(nowhere)\n}\n")
    assert run("fmt", "--check", path).exit_code == 0


def test_fmt_several_files(tmp_path: Path) -> None:
    good = write(tmp_path, "good.skill", ONE_TASK)
    bad = write(tmp_path, "bad.skill", UNFORMATTED)
    result = run("fmt", "--check", good, bad)
    assert result.exit_code == 1
    assert "bad.skill: not formatted" in result.stderr and "good.skill" not in result.stderr


# --------------------------------------------------------------------------- lib


def test_lib_text() -> None:
    result = run("lib", ROOT / "examples" / "sim_card.skill")
    assert result.exit_code == 0
    lines = result.stdout.splitlines()
    assert lines[0].startswith("[2] task") and "sim_card_assembly()" in lines[0]
    assert any(line.startswith("[1] skill") and "transfer(part: Object, des: Location)" in line for line in lines)
    assert any(line.startswith("[0] primitive") and "MoveTo(des: Location)" in line for line in lines)
    assert "calls: transfer, Move" in result.stdout
    assert "Pick `part` up with the suction cup" in result.stdout


def test_lib_json_levels() -> None:
    result = run("lib", "--json", ROOT / "examples" / "sim_card.skill")
    assert result.exit_code == 0
    entries = {e["name"]: e for e in json.loads(result.stdout)["skills"]}
    assert entries["sim_card_assembly"]["kind"] == "task"
    assert entries["sim_card_assembly"]["level"] == 2
    assert entries["transfer"]["level"] == 1
    assert entries["transfer"]["callees"] == ["MoveTo", "OpenPump", "ClosePump"]
    for name in ("MoveTo", "OpenPump", "ClosePump", "Move"):
        assert entries[name]["kind"] == "primitive" and entries[name]["level"] == 0
    for name in ("move_to", "exists", "pump_open"):
        assert entries[name]["level"] == 0
    levels = [e["level"] for e in json.loads(result.stdout)["skills"]]
    assert levels == sorted(levels, reverse=True)
    keys = {"name", "kind", "level", "signature", "description", "callees", "aliases", "source", "line"}
    assert all(set(e) == keys for e in entries.values())


def test_lib_deduplicates_entries_across_files() -> None:
    result = run("lib", "--json", *EXAMPLES)
    assert result.exit_code == 0
    names = [e["name"] for e in json.loads(result.stdout)["skills"]]
    assert len(names) == len(set(names))
    assert {"ffc_assembly", "front_camera_assembly", "sim_card_assembly", "transfer"} <= set(names)


def test_lib_shows_aliases(tmp_path: Path) -> None:
    path = write(tmp_path, "a.skill", "action pick()\nalias grab = pick\nskill s() { grab() }\n")
    entries = {e["name"]: e for e in json.loads(run("lib", "--json", path).stdout)["skills"]}
    assert entries["pick"]["aliases"] == ["grab"]
    assert entries["s"]["callees"] == ["pick"] and entries["s"]["level"] == 1


def test_lib_reports_errors(tmp_path: Path) -> None:
    path = write(tmp_path, "bad.skill", "skill s() { s() }\n")
    result = run("lib", path)
    assert result.exit_code == 1 and "E013" in result.stderr and result.stdout == ""


# --------------------------------------------------------------------------- examples and stdlib


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.stem)
def test_every_example_compiles(example: Path) -> None:
    result = run("compile", example)
    assert result.exit_code == 0, result.stderr
    assert result.stderr == ""


NOT_YET_FORMATTED: dict[str, str] = {}


def _fmt_params() -> list[object]:
    params: list[object] = []
    for path in [*EXAMPLES, *STDLIB]:
        marks = []
        if path.parent.name == "stdlib_skills" and path.stem in NOT_YET_FORMATTED:
            marks.append(pytest.mark.xfail(strict=True, reason=NOT_YET_FORMATTED[path.stem]))
        params.append(pytest.param(path, marks=marks, id=f"{path.parent.name}/{path.stem}"))
    return params


@pytest.mark.parametrize("source", _fmt_params())
def test_fmt_check_passes(source: Path) -> None:
    result = run("fmt", "--check", source)
    assert result.exit_code == 0, result.stderr


@pytest.mark.parametrize("source", STDLIB, ids=lambda p: p.stem)
def test_stdlib_checks_clean(source: Path) -> None:
    result = run("check", source)
    assert result.exit_code == 0 and result.stderr == ""
