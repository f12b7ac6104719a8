"""Golden-file tests: compiler output and diagnostics, one folder per phase.

* ``golden/compile/NAME.skill``  → ``NAME.xml``   (the compiled XML)
* ``golden/diagnostics/NAME.skill`` → ``NAME.txt`` (exit code and stderr of `skillc check`)
* ``golden/fmt/NAME.skill``      → ``NAME.formatted.skill`` (and formatting is idempotent)
* ``golden/decompile/NAME.xml``  → ``NAME.out`` (stdout and stderr of `skillc decompile`)

``pytest --update-goldens`` rewrites the expected files; review them with ``git diff``.
A case's first line may be ``# main: TASK`` to pass ``--main``.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.cli import cli

GOLDEN = Path(__file__).parent / "golden"


def _cases(phase: str, suffix: str) -> list[Path]:
    return sorted(p for p in (GOLDEN / phase).glob(f"*{suffix}") if not p.name.endswith(".formatted.skill"))


def _run(args: list[str], cwd: Path) -> tuple[int, str, str]:
    runner = CliRunner()
    old = Path.cwd()
    os.chdir(cwd)
    try:
        result = runner.invoke(cli, args, catch_exceptions=False)
    finally:
        os.chdir(old)
    return result.exit_code, result.stdout, result.stderr


def _compare(expected_path: Path, actual: str, update: bool) -> None:
    if update:
        expected_path.write_text(actual, encoding="utf-8")
        return
    assert expected_path.exists(), f"missing golden {expected_path.name}: run pytest --update-goldens"
    assert actual == expected_path.read_text(encoding="utf-8"), f"{expected_path.name} differs"


def _main_option(source: Path) -> list[str]:
    first = source.read_text(encoding="utf-8").split("\n", 1)[0]
    m = re.match(r"#\s*main:\s*(\w+)", first)
    return ["--main", m.group(1)] if m else []


@pytest.mark.parametrize("case", _cases("compile", ".skill"), ids=lambda p: p.stem)
def test_compile(case: Path, update_goldens: bool) -> None:
    code, out, err = _run(["compile", case.name, *_main_option(case)], case.parent)
    assert code == 0, err
    _compare(case.with_suffix(".xml"), out, update_goldens)


@pytest.mark.parametrize("case", _cases("diagnostics", ".skill"), ids=lambda p: p.stem)
def test_diagnostics(case: Path, update_goldens: bool) -> None:
    code, _out, err = _run(["check", case.name], case.parent)
    assert "Traceback" not in err
    _compare(case.with_suffix(".txt"), f"exit {code}\n{err}", update_goldens)


@pytest.mark.parametrize("case", _cases("fmt", ".skill"), ids=lambda p: p.stem)
def test_fmt(case: Path, update_goldens: bool, tmp_path: Path) -> None:
    code, out, err = _run(["fmt", case.name], case.parent)
    assert code == 0, err
    expected = case.with_name(case.stem + ".formatted.skill")
    _compare(expected, out, update_goldens)
    again = tmp_path / case.name
    again.write_text(out, encoding="utf-8")
    code, _out2, err = _run(["fmt", "--check", again.name], tmp_path)
    assert code == 0, f"formatting is not idempotent: {err}"


@pytest.mark.parametrize("case", _cases("decompile", ".xml"), ids=lambda p: p.stem)
def test_decompile(case: Path, update_goldens: bool) -> None:
    code, out, err = _run(["decompile", case.name], case.parent)
    assert "Traceback" not in err
    _compare(case.with_suffix(".out"), f"exit {code}\n{out}{err}", update_goldens)
