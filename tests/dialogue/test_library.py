"""The library on disk: round trips, merging, and atomic saves (no torn files, ever)."""

from __future__ import annotations

import os
import random
import signal
import time
from pathlib import Path

import pytest
from skillc.compiler import ir
from skillc.compiler.api import check_path
from skillc.compiler.apps.teach import SkillLibrary
from skillc.compiler.apps.teach.library import LibraryError
from skillc.compiler.formatting import format_path
from skillc.runtime import parse_file

from .conftest import TASK1, SessionFactory, run_lines


def _skill(name: str, *body: ir.Stmt, params: tuple[ir.Param, ...] = ()) -> ir.Skill:
    return ir.Skill(name, params, body)


def test_save_and_open_round_trip(tmp_path: Path, make_session: SessionFactory) -> None:
    session = make_session(directory=tmp_path)
    run_lines(session, TASK1)
    source = (tmp_path / "library.skill").read_text()
    xml = (tmp_path / "library.xml").read_text()
    assert source == session.library.source()
    reopened = SkillLibrary.open(tmp_path)
    assert [d.name for d in reopened.decls] == [d.name for d in session.library.decls]
    assert reopened.source() == source
    assert reopened.xml() == xml
    doc = parse_file(tmp_path / "library.xml")
    assert {"transfer", "assemble_front_camera", "MoveTo"} <= set(doc.trees)
    # `skillc fmt --check` accepts the file as written
    original, formatted, _ = format_path(tmp_path / "library.skill")
    assert formatted == original


def test_a_broken_library_is_reported(tmp_path: Path) -> None:
    (tmp_path / "library.skill").write_text('import "assembly"\ntask t { nope() }\n')
    with pytest.raises(LibraryError, match="nope"):
        SkillLibrary.open(tmp_path)


def test_add_rejects_and_keeps_state() -> None:
    lib = SkillLibrary()
    with pytest.raises(LibraryError):
        lib.add(_skill("bad", ir.Call("undefined_thing")))
    assert lib.decls == []


def test_merge_equal_skills_up_to_parameter_names() -> None:
    lib = SkillLibrary()
    a = ir.Param("object", ir.TypeRef("Object"))
    b = ir.Param("part", ir.TypeRef("Object"))
    lib.add(
        _skill(
            "grab",
            ir.Call("MoveTo", (ir.Arg(ir.Name("object")),)),
            ir.Call("OpenPump"),
            params=(a,),
        )
    )
    lib.add(
        _skill(
            "pick", ir.Call("MoveTo", (ir.Arg(ir.Name("part")),)), ir.Call("OpenPump"), params=(b,)
        )
    )
    lib.add(ir.Skill("job", (), (ir.Call("pick", (ir.Arg(ir.Name("ffc")),)),), is_task=True))
    merged = lib.merge_equal_skills()
    assert merged == [("pick", "grab")]
    assert ir.Alias("pick", "grab") in lib.decls
    job = next(d for d in lib.taught() if d.name == "job")
    assert job.body == (ir.Call("grab", (ir.Arg(ir.Name("ffc")),)),)
    assert lib.subtree_count() == 4  # MoveTo, OpenPump, grab, job


def _populate(directory: Path, n: int) -> SkillLibrary:
    lib = SkillLibrary.open(directory)
    for i in range(n):
        lib.add(_skill(f"s{i}", ir.Call("OpenPump")))
    lib.save()
    return lib


@pytest.mark.parametrize("failing", [1, 2])
def test_failure_between_write_and_replace_keeps_the_old_files(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, failing: int
) -> None:
    lib = _populate(tmp_path, 1)
    old_source = (tmp_path / "library.skill").read_bytes()
    old_xml = (tmp_path / "library.xml").read_bytes()
    lib.add(_skill("s_new", ir.Call("ClosePump")))
    real_replace = os.replace
    calls = []

    def replace(src: str, dst: str) -> None:
        calls.append(dst)
        if len(calls) == failing:
            raise OSError(28, "No space left on device")
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(OSError):
        lib.save()
    monkeypatch.undo()
    if failing == 1:  # library.skill's replace failed: both files are the old ones
        assert (tmp_path / "library.skill").read_bytes() == old_source
    else:  # library.xml's replace failed: the source is new, the XML old; both whole
        assert b"s_new" in (tmp_path / "library.skill").read_bytes()
    assert (tmp_path / "library.xml").read_bytes() == old_xml
    assert sorted(p.name for p in tmp_path.iterdir()) == ["library.skill", "library.xml"]
    assert check_path(tmp_path / "library.skill").ok
    parse_file(tmp_path / "library.xml")


def _save_forever(directory: Path) -> None:
    """Child process: keep adding a skill and saving until killed."""
    lib = SkillLibrary.open(directory)
    i = len(lib.decls)
    while True:
        body = tuple(ir.Call("OpenPump") for _ in range(1 + i % 7))
        lib.add(ir.Skill(f"k{i}", (), body, description="x" * (i * 37 % 5000)))
        lib.save()
        i += 1


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs os.fork")
def test_killing_the_process_mid_save_never_leaves_a_broken_file(tmp_path: Path) -> None:
    _populate(tmp_path, 1)  # warm the caches the child inherits
    rng = random.Random(7)
    for round_ in range(12):
        pid = os.fork()
        if pid == 0:  # pragma: no cover - the child never returns
            try:
                _save_forever(tmp_path)
            finally:
                os._exit(1)
        time.sleep(rng.uniform(0.02, 0.15))
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        result = check_path(tmp_path / "library.skill")
        assert result.ok, (round_, result.render())
        assert parse_file(tmp_path / "library.xml").trees
        # the next session opens it (and clears leftover temporary files)
        SkillLibrary.open(tmp_path)
        assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    assert len(SkillLibrary.open(tmp_path).decls) > 2  # the children did save (a loaded CI is slow)
