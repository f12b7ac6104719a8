"""Sweep files: parsing, validation and the positions of their errors (no Ray here)."""

from __future__ import annotations

from pathlib import Path

import pytest
from skillc.compiler.apps.eval.sweep import SweepError, load_sweep, parse_seeds, parse_sweep

ROOT = Path(__file__).resolve().parents[2]
SWEEPS = ROOT / "examples" / "sweeps"


def _problems(tmp_path: Path, text: str) -> list[str]:
    path = tmp_path / "s.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SweepError) as info:
        load_sweep(path)
    return info.value.problems


def test_shipped_sweeps_parse() -> None:
    sizes = {p.stem: load_sweep(p).size() for p in sorted(SWEEPS.glob("*.toml"))}
    assert sizes == {"learned": 600, "metaworld": 500, "nl2bt": 300, "optlevels": 2100,
                     "quick": 32}
    for name in ("nl2bt", "metaworld", "learned", "optlevels"):  # they back the README's claims
        sweep = load_sweep(SWEEPS / f"{name}.toml")
        assert all(p.seeds == tuple(range(100)) for p in sweep.programs)


def test_defaults_and_option_values(tmp_path: Path) -> None:
    (tmp_path / "t.skill").write_text("")
    sweep = parse_sweep('[[program]]\nfile = "t.skill"\nworld = "assembly"\nseeds = "3,5-6"\n'
                        'options = { sim_card_face_down = "none", flip_slips = 2 }\n',
                        tmp_path / "x.toml")
    (program,) = sweep.programs
    assert (sweep.name, program.name, program.seeds, program.goals) == ("x", "t", (3, 5, 6), ())
    assert program.options == {"sim_card_face_down": None, "flip_slips": 2}  # as --option reads it
    assert [v.name for v in sweep.variants] == ["default"]


def test_invalid_toml_has_its_position(tmp_path: Path) -> None:
    (problem,) = _problems(tmp_path, '[sweep]\nseeds = "0-9"\nname = \n')
    assert problem.startswith(f"{tmp_path / 's.toml'}:3:")
    assert "error: invalid TOML" in problem


def test_every_problem_is_reported_at_its_key(tmp_path: Path) -> None:
    (tmp_path / "a.skill").write_text("")
    (tmp_path / "b.xml").write_text("<root/>")
    text = "\n".join([
        "[sweep]",                              # 1
        'seeds = "9-0"',                        # 2
        "",                                     # 3
        "[[program]]",                          # 4
        'file = "a.skill"',                     # 5
        'wrold = "assembly"',                   # 6
        "",                                     # 7
        "[[program]]",                          # 8
        'file = "missing.skill"',               # 9
        'world = "assembli"',                   # 10
        'seeds = [1, 1]',                       # 11
        "",                                     # 12
        "[[program]]",                          # 13
        'file = "b.xml"',                       # 14
        'world = "metaworld:drawer-close"',     # 15
        'seeds = "0-2"',                        # 16
        "",                                     # 17
        "[[variant]]",                          # 18
        "level = 3",                            # 19
        "[[variant]]",                          # 20
        "name = \"O2\"",                        # 21
        "level = 2",                            # 22
    ]) + "\n"
    problems = "\n".join(_problems(tmp_path, text))
    where = f"{tmp_path / 's.toml'}"
    assert f"{where}:2:1: error: sweep.seeds: the range `9-0` is empty" in problems
    assert f"{where}:6:1: error: program[0].wrold: unknown key; did you mean `world`?" in problems
    assert f"{where}:4:1: error: program[0]: a program needs `world`" in problems
    assert f"{where}:9:1: error: program[1].file: no such file `missing.skill`" in problems
    assert f"{where}:10:1: error: program[1].world: `assembli`: unknown world" in problems
    assert "program[2].world: `metaworld:drawer-close`: unknown MetaWorld task" in problems
    assert f"{where}:11:1: error: program[1].seeds: a seed is listed twice" in problems
    assert f"{where}:19:1: error: variant[0].level: expected 0, 1 or 2" in problems
    assert f"{where}:14:1: error: program[2].file: variant `O2` optimises (-O2)" in problems


def test_table_and_type_errors(tmp_path: Path) -> None:
    (tmp_path / "a.skill").write_text("")
    problems = "\n".join(_problems(tmp_path, "[sweeps]\nname = 1\n"))
    assert "sweeps: unknown table; did you mean `[sweep]`?" in problems
    assert "a sweep needs at least one [[program]] table" in problems
    problems = "\n".join(_problems(tmp_path, '[sweep]\nname = 1\ntimeout = -2\n[[program]]\n'
                                             'file = "a.skill"\nworld = "scripted"\n'
                                             'seeds = "0"\noptions = { seed = 3 }\n'
                                             'outcomes = "none.txt"\n'))
    assert "s.toml:2:1: error: sweep.name: expected a string, got an integer" in problems
    assert "sweep.timeout: expected a positive number of seconds" in problems
    assert "program[0].options: `seed` is not a world option here" in problems
    assert "s.toml:9:1: error: program[0].outcomes: no such file `none.txt`" in problems


def test_duplicate_names(tmp_path: Path) -> None:
    (tmp_path / "a.skill").write_text("")
    problems = _problems(tmp_path, '[sweep]\nseeds = "0"\n' + '[[program]]\nfile = "a.skill"\n'
                         'world = "assembly"\n' * 2)
    assert any("program[1]" in p and "already the name of program[0]" in p for p in problems)


@pytest.mark.parametrize(("text", "seeds"), [("0-3", (0, 1, 2, 3)), ("7", (7,)),
                                             ("1, 4,7-8", (1, 4, 7, 8))])
def test_seed_ranges(text: str, seeds: tuple[int, ...]) -> None:
    assert parse_seeds(text) == seeds
    assert parse_seeds(list(seeds)) == seeds


@pytest.mark.parametrize("bad", ["", "a-b", "3-1", [], [1.5], "0-99999999", 5])
def test_bad_seeds(bad: object) -> None:
    with pytest.raises(ValueError):
        parse_seeds(bad)
