"""`write_atomically` (``-o``, ``fmt -w``, the teaching library): file modes like ``open()``'s."""

from __future__ import annotations

import os
import stat
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler import fileio
from skillc.compiler.apps import cli as cli_module

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX file modes")


@contextmanager
def umask(mask: int) -> Iterator[None]:
    old = os.umask(mask)
    try:
        yield
    finally:
        os.umask(old)


def mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


@pytest.mark.parametrize(("mask", "expected"), [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600)],
                         ids=["umask022", "umask002", "umask077"])
def test_a_new_file_gets_the_mode_open_would_give(tmp_path: Path, mask: int, expected: int) -> None:
    target = tmp_path / "new.xml"
    with umask(mask):
        fileio.write_atomically(target, b"data")
        with open(tmp_path / "plain.xml", "wb") as handle:
            handle.write(b"data")
    assert mode(target) == expected == mode(tmp_path / "plain.xml")
    assert target.read_bytes() == b"data"
    assert sorted(os.listdir(tmp_path)) == ["new.xml", "plain.xml"]


@pytest.mark.parametrize("existing", [0o640, 0o755, 0o600, 0o444], ids=oct)
def test_a_replaced_file_keeps_its_mode(tmp_path: Path, existing: int) -> None:
    target = tmp_path / "old.xml"
    target.write_bytes(b"old")
    target.chmod(existing)
    with umask(0o022):
        fileio.write_atomically(target, b"new")
    assert target.read_bytes() == b"new"
    assert mode(target) == existing
    assert os.listdir(tmp_path) == ["old.xml"]


def test_a_symlink_is_followed_and_the_target_keeps_its_mode(tmp_path: Path) -> None:
    real = tmp_path / "real.xml"
    real.write_bytes(b"old")
    real.chmod(0o640)
    (tmp_path / "link.xml").symlink_to(real)
    fileio.write_atomically(tmp_path / "link.xml", b"new")
    assert (tmp_path / "link.xml").is_symlink()
    assert real.read_bytes() == b"new" and mode(real) == 0o640


def test_compile_output_is_world_readable_under_the_usual_umask(tmp_path: Path) -> None:
    (tmp_path / "t.skill").write_text("action x()\ntask t { x() }\n", encoding="utf-8")
    with umask(0o022):
        result = CliRunner().invoke(
            cli_module.cli, ["compile", str(tmp_path / "t.skill"), "-o", str(tmp_path / "t.xml")]
        )
    assert result.exit_code == 0, result.output
    assert mode(tmp_path / "t.xml") == 0o644
