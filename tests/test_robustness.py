"""Hostile and degenerate input through the CLI: a diagnostic and exit 1, never a traceback.

Most cases use click's CliRunner (fast, in process; a crash shows up as an
exception that is not SystemExit); a few run the real `skillc` console script
in a subprocess for true exit codes and stderr.
"""

from __future__ import annotations

import os
import random
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner, Result
from skillc.compiler.cli import cli
from skillc.compiler.frontends.source import MAX_NESTING, MAX_SOURCE_BYTES

COMMANDS = ("check", "compile", "fmt", "lib")


def run(*args: str | Path) -> Result:
    result = CliRunner().invoke(cli, [str(a) for a in args])
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise AssertionError(f"skillc {' '.join(map(str, args))} crashed") from result.exception
    assert "Traceback" not in result.output + result.stderr
    return result


def assert_refused(path: Path, code: str, *, commands: tuple[str, ...] = COMMANDS) -> None:
    """Every command exits 1 with a diagnostic of ``code`` on stderr and nothing on stdout."""
    for command in commands:
        result = run(command, path)
        assert result.exit_code == 1, (command, result.stderr)
        assert f"error[{code}]" in result.stderr, (command, result.stderr)
        assert result.stdout == "", command


def write_bytes(tmp_path: Path, name: str, data: bytes) -> Path:
    path = tmp_path / name
    path.write_bytes(data)
    return path


# --------------------------------------------------------------------------- bytes


def test_binary_garbage(tmp_path: Path) -> None:
    rng = random.Random(1234)
    data = bytes(rng.randrange(256) for _ in range(4096))
    path = write_bytes(tmp_path, "garbage.skill", data)
    assert_refused(path, "E002")


def test_png_header(tmp_path: Path) -> None:
    path = write_bytes(tmp_path, "image.skill", b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(range(256)))
    assert_refused(path, "E002")


def test_invalid_utf8_is_positioned(tmp_path: Path) -> None:
    path = write_bytes(tmp_path, "latin1.skill", b"action a()\ntask t {\n    a() # caf\xe9\n}\n")
    assert_refused(path, "E002")
    stderr = run("check", path).stderr
    assert "latin1.skill:3:14:" in stderr and "0xe9" in stderr


def test_truncated_utf8_sequence_at_end(tmp_path: Path) -> None:
    path = write_bytes(tmp_path, "cut.skill", "task t { succeed } # é".encode()[:-1])
    assert_refused(path, "E002")


def test_nul_bytes(tmp_path: Path) -> None:
    path = write_bytes(tmp_path, "nul.skill", b"task t {\x00 succeed }\n")
    assert_refused(path, "E002")


def test_nul_byte_diagnostic_points_at_the_byte(tmp_path: Path) -> None:
    path = write_bytes(tmp_path, "nul.skill", b"task t {\n  \x00 succeed }\n")
    stderr = run("check", path).stderr
    assert "nul.skill:2:3:" in stderr and "\x00" not in stderr


def test_control_characters_are_a_syntax_error(tmp_path: Path) -> None:
    path = write_bytes(tmp_path, "ctl.skill", b"task t { \x01\x02 succeed }\n")
    assert_refused(path, "E004")


def test_utf8_bom_is_accepted(tmp_path: Path) -> None:
    path = write_bytes(tmp_path, "bom.skill", b"\xef\xbb\xbfaction a()\ntask t { a() }\n")
    assert run("compile", path).exit_code == 0


# --------------------------------------------------------------------------- empty and trivial files


@pytest.mark.parametrize(
    "text", ["", "\n\n\n", "# only a comment\n", "   # two\n# comments\n", ";;;\n"],
    ids=["empty", "newlines", "comment", "comments", "semicolons"],
)
def test_file_without_definitions(tmp_path: Path, text: str) -> None:
    """A file that declares nothing is a valid, empty library: check is silent, compile warns W103."""
    path = tmp_path / "nothing.skill"
    path.write_text(text, encoding="utf-8")
    result = run("check", path)
    assert result.exit_code == 0 and result.stderr == ""
    result = run("compile", path)
    assert result.exit_code == 0
    assert "warning[W103]" in result.stderr
    assert result.stdout.startswith("<?xml") and "<BehaviorTree" not in result.stdout
    assert run("fmt", "--check", path).exit_code in (0, 1)


# --------------------------------------------------------------------------- nesting


def _nested_braces(depth: int) -> str:
    return "task t {\n" + "sequence { " * depth + "succeed" + " }" * depth + "\n}\n"


def _nested_not(depth: int) -> str:
    return "condition a()\ntask t {\n    check " + "not " * depth + "a()\n}\n"


def _nested_parens(depth: int) -> str:
    return "condition a()\ntask t {\n    check " + "(" * depth + "not a()" + ")" * depth + "\n}\n"


def _nested_not_parens(depth: int) -> str:
    return "condition a()\ntask t {\n    check " + "not (" * depth + "a()" + ")" * depth + "\n}\n"


@pytest.mark.parametrize(
    "make", [_nested_braces, _nested_parens, _nested_not_parens], ids=["braces", "parens", "not-parens"]
)
def test_ten_thousand_levels_are_refused(tmp_path: Path, make: object) -> None:
    assert callable(make)
    path = tmp_path / "deep.skill"
    path.write_text(make(10_000), encoding="utf-8")
    start = time.monotonic()
    assert_refused(path, "E005")
    assert time.monotonic() - start < 10


def test_ten_thousand_nots_are_refused_by_check_and_compile(tmp_path: Path) -> None:
    path = tmp_path / "nots.skill"
    path.write_text(_nested_not(10_000), encoding="utf-8")
    assert_refused(path, "E005", commands=("check", "compile", "lib"))


def test_ten_thousand_nots_fmt(tmp_path: Path) -> None:
    path = tmp_path / "nots.skill"
    path.write_text(_nested_not(10_000), encoding="utf-8")
    assert_refused(path, "E005", commands=("fmt",))


def test_not_chains_count_towards_the_nesting_limit(tmp_path: Path) -> None:
    # Once a bug: 300 `not`s compiled to 300 nested Inverters.  Each `not` is a level.
    path = tmp_path / "nots.skill"
    path.write_text(_nested_not(MAX_NESTING + 100), encoding="utf-8")
    assert_refused(path, "E005")
    stderr = run("check", path).stderr
    # The same diagnostic as for braces: at the first `not` past the limit, with the hint.
    col = len("    check ") + 4 * (MAX_NESTING - 1) + 1
    assert f"nots.skill:3:{col}: error[E005]: nesting is deeper than {MAX_NESTING} levels" in stderr
    assert "^^^" in stderr and "hint: split the skill into smaller skills" in stderr


def test_not_chain_at_the_limit_is_accepted(tmp_path: Path) -> None:
    # The task's braces, the `not`s and the call's parentheses: MAX_NESTING levels in all.
    path = tmp_path / "nots.skill"
    path.write_text(_nested_not(MAX_NESTING - 2), encoding="utf-8")
    for command in COMMANDS:
        assert run(command, path).exit_code == 0, command
    assert run("compile", path).stdout.count("<Inverter>") == MAX_NESTING - 2
    path.write_text(_nested_not(MAX_NESTING - 1), encoding="utf-8")
    assert_refused(path, "E005")


@pytest.mark.parametrize(
    "text",
    [
        "condition a()\ntask t {\n" + "    check not a() and not (not a() or not true)\n" * 500 + "}\n",
        "action go(x: String)\ntask t {\n" + "    set not = \"x\"\n    go(not)\n" * 500 + "}\n",
    ],
    ids=["sibling-nots", "not-as-a-name"],
)
def test_nots_that_do_not_nest_are_not_counted(tmp_path: Path, text: str) -> None:
    path = tmp_path / "nots.skill"
    path.write_text(text, encoding="utf-8")
    assert "error[E005]" not in run("check", path).stderr


def test_nesting_at_the_limit_is_accepted(tmp_path: Path) -> None:
    # The task's own braces count as one level.
    path = tmp_path / "limit.skill"
    path.write_text(_nested_braces(MAX_NESTING - 1), encoding="utf-8")
    assert run("check", path).exit_code == 0
    path.write_text(_nested_braces(MAX_NESTING), encoding="utf-8")
    assert_refused(path, "E005", commands=("check",))


def test_nesting_inside_strings_and_comments_does_not_count(tmp_path: Path) -> None:
    text = 'action say(t: String)\ntask t {\n    say("' + "{(" * 500 + '")  # ' + "{" * 500 + "\n}\n"
    path = tmp_path / "strings.skill"
    path.write_text(text, encoding="utf-8")
    assert run("compile", path).exit_code == 0


# --------------------------------------------------------------------------- size


def test_fifty_megabytes_are_refused_quickly(tmp_path: Path) -> None:
    path = tmp_path / "huge.skill"
    line = b"# " + b"x" * 97 + b"\n"
    with path.open("wb") as handle:
        for _ in range(50 * 2**20 // len(line) + 1):
            handle.write(line)
    assert path.stat().st_size > 50 * 2**20 > MAX_SOURCE_BYTES
    start = time.monotonic()
    assert_refused(path, "E003")
    assert time.monotonic() - start < 5


def test_just_over_the_limit_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "big.skill"
    with path.open("wb") as handle:
        handle.truncate(MAX_SOURCE_BYTES + 1)
    assert_refused(path, "E003", commands=("check",))


def test_huge_imported_file_is_refused_at_the_import(tmp_path: Path) -> None:
    big = tmp_path / "big.skill"
    with big.open("wb") as handle:
        handle.truncate(MAX_SOURCE_BYTES + 1)
    root = tmp_path / "root.skill"
    root.write_text('import "big"\ntask t { succeed }\n', encoding="utf-8")
    result = run("check", root)
    assert result.exit_code == 1 and "error[E003]" in result.stderr
    assert "root.skill:1:1:" in result.stderr


# --------------------------------------------------------------------------- paths


def test_directory_as_file(tmp_path: Path) -> None:
    folder = tmp_path / "folder.skill"
    folder.mkdir()
    assert_refused(folder, "E001")


def test_missing_file(tmp_path: Path) -> None:
    assert_refused(tmp_path / "missing.skill", "E001")
    assert "No such file" in run("check", tmp_path / "missing.skill").stderr


def test_dangling_symlink(tmp_path: Path) -> None:
    link = tmp_path / "link.skill"
    link.symlink_to(tmp_path / "nowhere.skill")
    assert_refused(link, "E001")


def test_import_of_a_directory(tmp_path: Path) -> None:
    (tmp_path / "sub.skill").mkdir()
    root = tmp_path / "root.skill"
    root.write_text('import "sub"\ntask t { succeed }\n', encoding="utf-8")
    result = run("check", root)
    assert result.exit_code == 1 and "error[E00" in result.stderr


def test_decompile_refuses_bad_paths(tmp_path: Path) -> None:
    assert_refused(tmp_path, "E001", commands=("decompile",))
    assert_refused(tmp_path / "missing.xml", "E001", commands=("decompile",))
    garbage = write_bytes(tmp_path, "garbage.xml", bytes(random.Random(7).randrange(256) for _ in range(2048)))
    result = run("decompile", garbage)
    assert result.exit_code == 1 and "error[E0" in result.stderr


# --------------------------------------------------------------------------- the real console script


def _skillc() -> list[str]:
    exe = shutil.which("skillc")
    return [exe] if exe else [sys.executable, "-c", "from skillc.compiler.cli import main; main()"]


@pytest.mark.parametrize(
    ("name", "data", "code"),
    [
        ("garbage.skill", bytes(random.Random(99).randrange(256) for _ in range(1024)), "E002"),
        ("deep.skill", _nested_braces(10_000).encode(), "E005"),
        ("syntax.skill", b"task t { a( }\n", "E004"),
    ],
    ids=["garbage", "deep", "syntax"],
)
def test_console_script_exit_codes(tmp_path: Path, name: str, data: bytes, code: str) -> None:
    path = write_bytes(tmp_path, name, data)
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    proc = subprocess.run(
        [*_skillc(), "compile", str(path)], capture_output=True, text=True, timeout=60, env=env, check=False
    )
    assert proc.returncode == 1
    assert f"error[{code}]" in proc.stderr and "Traceback" not in proc.stderr
    assert proc.stdout == ""


def test_console_script_missing_file_and_directory(tmp_path: Path) -> None:
    proc = subprocess.run(
        [*_skillc(), "check", str(tmp_path / "missing.skill"), str(tmp_path)],
        capture_output=True, text=True, timeout=60, check=False,
    )
    assert proc.returncode == 1
    assert proc.stderr.count("error[E001]") == 2 and "Traceback" not in proc.stderr
