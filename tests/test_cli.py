"""The `skillc` command line: exit codes, help, `compile -o`, `--main`, `fmt`, `lib`, examples."""

from __future__ import annotations

import json
import os
from pathlib import Path

import click
import pytest
from click.testing import CliRunner, Result
from skillc.compiler import fileio
from skillc.compiler.apps.cli import cli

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


def test_fmt_diff_shows_a_unified_diff(tmp_path: Path) -> None:
    path = write(tmp_path, "u.skill", UNFORMATTED)
    result = run("fmt", "--diff", path)
    assert result.exit_code == 1
    assert result.stdout.splitlines()[:3] == [f"--- {path}", f"+++ {path}", "@@ -1,3 +1,6 @@"]
    assert "-task only {   a() ; a()" in result.stdout and "+    a()" in result.stdout
    assert path.read_text(encoding="utf-8") == UNFORMATTED  # --diff writes nothing


def test_fmt_diff_applies_as_a_patch(tmp_path: Path) -> None:
    import difflib

    text = "action a()\ntask only {  a()\n}"  # no final newline either
    path = write(tmp_path, "u.skill", text)
    diff = run("fmt", "--diff", path).stdout
    formatted = run("fmt", path).stdout
    assert "\\ No newline at end of file" in diff
    # the diff's + and context lines give the formatted text back
    kept = [line[1:] for line in diff.splitlines(keepends=True)[3:]
            if line[:1] in " +" and not line.startswith("\\")]
    assert "".join(kept) == formatted
    assert list(difflib.unified_diff(text.splitlines(True), formatted.splitlines(True)))


def test_fmt_diff_of_formatted_files_is_empty(tmp_path: Path) -> None:
    path = write(tmp_path, "f.skill", run("fmt", write(tmp_path, "u.skill", UNFORMATTED)).stdout)
    result = run("fmt", "--diff", "--check", path)
    assert result.exit_code == 0 and result.stdout == "" and result.stderr == ""


def test_fmt_diff_and_write_exclude_each_other(tmp_path: Path) -> None:
    path = write(tmp_path, "u.skill", UNFORMATTED)
    result = run("fmt", "--diff", "-w", path)
    assert result.exit_code == 2 and "--diff and --write exclude each other" in result.stderr
    assert path.read_text(encoding="utf-8") == UNFORMATTED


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


# --------------------------------------------------------------------------- lazy commands, startup


def test_every_application_command_is_listed_with_its_own_short_help() -> None:
    # `skillc --help` lists these from cli.APPLICATIONS without importing them: the text
    # there must be the command's own, and the command must exist where it says.
    from skillc.compiler.apps.cli import APPLICATIONS

    ctx = click.Context(cli)
    for name, (_, _, short_help) in APPLICATIONS.items():
        command = cli.get_command(ctx, name)
        assert command is not None, name
        assert command.get_short_help_str(limit=1000) == short_help, name


def test_help_lists_every_command() -> None:
    result = run("--help")
    assert result.exit_code == 0
    listed = result.stdout.split("Commands:")[1]
    for name in ("check", "compile", "fmt", "decompile", "lib", "run", "learn", "demo",
                 "teach", "nlu", "eval"):
        assert f"\n  {name} " in listed, name


def test_startup_imports_only_what_the_command_needs(tmp_path: Path) -> None:
    # What makes `skillc --help`/`check`/`compile` start fast (benchmarks/bench_startup.py
    # measures the time): none of them imports networkx, the runtime or an application
    # module, and --help not even the compiler.
    import subprocess
    import sys

    path = write(tmp_path, "ok.skill", ONE_TASK)
    code = (
        "import sys\n"
        "from skillc.compiler.apps.cli import main\n"
        "sys.argv = ['skillc', *sys.argv[1:]]\n"
        "try:\n    main()\n"
        "except SystemExit:\n    pass\n"
        "names = ('networkx', 'skillc.runtime', 'skillc.compiler.api', 'lxml',\n"
        "         'skillc.compiler.apps.run', 'skillc.compiler.apps.teach',\n"
        "         'skillc.compiler.passes.manager')\n"
        "sys.stderr.write(' '.join(n for n in names if n in sys.modules))\n"
    )

    def loaded(*args: str | Path) -> set[str]:
        proc = subprocess.run([sys.executable, "-c", code, *map(str, args)],
                              capture_output=True, text=True, timeout=120)
        return set(proc.stderr.split())

    assert loaded("--help") == set()
    assert loaded("check", path) == {"skillc.compiler.api"}
    assert loaded("fmt", path) == set()
    assert loaded("compile", path) == {"skillc.compiler.api", "lxml"}


def test_a_long_check_shows_a_status_line_on_a_terminal_only() -> None:
    import io
    import time

    from skillc.compiler.apps.progress import Status

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    terminal, pipe = Terminal(), io.StringIO()
    with Status("checking big.skill (5.2 MB)", delay=0.0, interval=0.01, stream=terminal):
        time.sleep(0.2)
    with Status("checking big.skill", delay=0.0, interval=0.01, stream=pipe):
        time.sleep(0.05)
    assert "\r\x1b[Kchecking big.skill (5.2 MB)… 0 s" in terminal.getvalue()
    assert terminal.getvalue().endswith("\r\x1b[K")  # erased at the end
    assert pipe.getvalue() == ""
    quick = Terminal()
    with Status("checking small.skill", stream=quick):  # done before the 1 s delay
        pass
    assert quick.getvalue() == ""


def test_the_parser_cache_gives_the_same_parser(tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    from skillc.compiler.frontends import lark_cache
    from skillc.compiler.keywords import grammar_text

    monkeypatch.setenv("SKILLC_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("SKILLC_NO_CACHE", raising=False)
    text = "action a()\ntask t {\n    a()\n}\n"
    built = lark_cache.build_lark(grammar_text(), lexer="contextual")
    (cached_file,) = (tmp_path / "cache").iterdir()
    assert oct((tmp_path / "cache").stat().st_mode & 0o777) == "0o700"
    loaded = lark_cache.build_lark(grammar_text(), lexer="contextual")
    assert loaded is not built
    assert loaded.parse(text) == built.parse(text)
    assert [t.name for t in loaded.terminals] == [t.name for t in built.terminals]
    # a damaged file is never unpickled: the parser is built again (and the file mended)
    cached_file.write_bytes(cached_file.read_bytes()[:-10])
    assert lark_cache.build_lark(grammar_text(), lexer="contextual").parse(text) == built.parse(text)
    assert lark_cache._load(cached_file, {}) is not None


def test_the_parser_cache_is_not_used_in_a_folder_others_may_write(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from skillc.compiler.frontends import lark_cache

    shared = tmp_path / "shared"
    shared.mkdir()
    shared.chmod(0o777)
    monkeypatch.setenv("SKILLC_CACHE_DIR", str(shared))
    monkeypatch.delenv("SKILLC_NO_CACHE", raising=False)
    assert lark_cache.cache_dir() is None
    monkeypatch.setenv("SKILLC_CACHE_DIR", str(tmp_path / "mine"))
    assert lark_cache.cache_dir() == tmp_path / "mine"
    monkeypatch.setenv("SKILLC_NO_CACHE", "1")
    assert lark_cache.cache_dir() is None


def test_progress_bar_on_a_terminal_only(monkeypatch: pytest.MonkeyPatch) -> None:
    import io
    import sys

    pytest.importorskip("tqdm")
    from skillc.compiler.apps.progress import bar

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    terminal = Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    with bar(3, "recording", "episode") as progress:
        for i in range(3):
            progress.write(f"episode {i}: 12 steps")
            progress.update(postfix=f"ok {i + 1}/{i + 1}")
    shown = terminal.getvalue()
    assert "recording:" in shown and "/3 [" in shown and "episode 2: 12 steps" in shown
    pipe = io.StringIO()
    monkeypatch.setattr(sys, "stderr", pipe)
    with bar(3, "recording", "episode") as progress:
        progress.write("episode 0: 12 steps")
        progress.update()
    assert pipe.getvalue() == "episode 0: 12 steps\n"  # the lines, no bar
