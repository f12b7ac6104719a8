"""The effects analysis: syntax, contracts, warnings, --strict, and what it must not change."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler import api, ir
from skillc.compiler.apps.cli import cli
from skillc.compiler.backends.skill_source import format_module
from skillc.compiler.effects import contract_text

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted(
    p for p in (ROOT / "examples").rglob("*.skill") if not p.name.startswith("_")
)

PUMP = """\
condition pump_open() "The pump is on."
condition at(place: Location)
location bin, table
action open_pump() ensures pump_open()
action close_pump() requires pump_open() ensures not pump_open()
action move_to(target: Location) ensures at(target) clears at(*)
"""


def run(*args: object) -> tuple[int, str, str]:
    result = CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)
    return result.exit_code, result.stdout, result.stderr


def codes(source: str) -> list[str]:
    result = api.check_text(source)
    return [d.code.code for d in result.sink.diagnostics]


def test_syntax_reaches_the_ir() -> None:
    result = api.check_text(PUMP)
    assert result.ok, result.sink.render()
    assert result.scope is not None
    move = result.scope.leaves["move_to"]
    assert [(e.atom.name, e.value) for e in move.effects] == [("at", True), ("at", None)]
    assert move.effects[1].atom.args[0].value == ir.Name(ir.WILDCARD)
    close = result.scope.leaves["close_pump"]
    assert close.requires == ir.Call("pump_open")
    assert close.effects == (ir.Effect(ir.Call("pump_open"), False),)


def test_formatting_keeps_the_contracts() -> None:
    result = api.check_text(PUMP)
    assert result.program is not None
    text = format_module(result.program.root_module)
    assert "action move_to(target: Location) ensures at(target) clears at(*)" in text
    assert "action close_pump() requires pump_open() ensures not pump_open()" in text
    again = api.check_text(text)
    assert again.program is not None
    assert again.program.root_module.decls == result.program.root_module.decls


def test_effects_do_not_change_the_xml(tmp_path: Path) -> None:
    body = "task t { open_pump() move_to(bin) close_pump() }\n"
    plain = PUMP.replace(" ensures pump_open()", "").replace(
        " requires pump_open() ensures not pump_open()", ""
    ).replace(" ensures at(target) clears at(*)", "")
    with_effects = tmp_path / "a.skill"
    without = tmp_path / "b.skill"
    with_effects.write_text(PUMP + body)
    without.write_text(plain + body)
    assert "ensures" not in plain
    first, second = run("compile", with_effects), run("compile", without)
    assert first[0] == second[0] == 0
    assert first[1] == second[1]


@pytest.mark.parametrize(
    "body, expected",
    [
        ("open_pump() close_pump()", []),
        ("close_pump()", ["W201"]),
        ("open_pump() close_pump() close_pump()", ["W201"]),
        ("open_pump() move_to(bin) close_pump()", []),
        ("fallback { check pump_open() open_pump() } close_pump()", []),
        ("if pump_open() { close_pump() }", []),
        ("if pump_open() { idle() } else { close_pump() }", ["W201"]),
        ("open_pump() retry(2) { close_pump() }", ["W201"]),
        ("retry(2) { open_pump() close_pump() }", []),
        ("open_pump() parallel { close_pump() close_pump() }", ["W201", "W201"]),
        ("check pump_open() reactive { close_pump() }", []),
        ("open_pump() until pump_open() max 2 { idle() } close_pump()", []),
    ],
)
def test_what_the_analysis_knows(body: str, expected: list[str]) -> None:
    assert codes(PUMP + "action idle()\ntask t { " + body + " }\n") == expected


def test_subtree_needs_are_checked_where_it_is_called() -> None:
    source = PUMP + "skill release() { close_pump() }\ntask t { release() }\ntask u { open_pump() release() }\n"
    result = api.check_text(source)
    diagnostics = result.sink.diagnostics
    assert [d.code.code for d in diagnostics] == ["W201"]
    assert diagnostics[0].origin is not None and diagnostics[0].origin.line == 8
    assert "release() requires pump_open()" in diagnostics[0].message
    assert "nothing since the start of task t establishes it" in diagnostics[0].message
    assert result.scope is not None and result.scope.effects is not None
    summary = result.scope.effects.summaries["release"]
    assert contract_text(summary) == "needs: pump_open(), ensures: not pump_open()"


def test_parameters_alias_conservatively() -> None:
    source = PUMP + (
        "action work(place: Location) requires at(place)\n"
        "skill s(x: Location, y: Location) { move_to(x) move_to(y) work(x) }\n"
    )
    assert codes(source) == ["W201"]  # y may be another place than x


def test_untracked_conditions_are_not_proved() -> None:
    # nothing ensures `ready`: it is the world's to check at run time
    assert codes("condition ready()\naction go() requires ready()\ntask t { go() }\n") == []


def test_strict_turns_the_warnings_into_errors(tmp_path: Path) -> None:
    path = tmp_path / "bad.skill"
    path.write_text(PUMP + "task t { close_pump() }\n")
    code, _, err = run("check", path)
    assert code == 0 and "warning[W201]" in err
    code, _, err = run("check", "--strict", path)
    assert code == 1 and "error[W201]" in err and "1 error, 0 warnings" in err
    code, out, err = run("compile", "--strict", path)
    assert code == 1 and out == "" and "error[W201]" in err


def test_a_plan_that_closes_the_pump_twice_is_flagged(tmp_path: Path) -> None:
    path = tmp_path / "plan.skill"
    path.write_text(
        'import "assembly"\ntask plan {\n    MoveTo(sim_card)\n    OpenPump()\n'
        "    MoveTo(platform)\n    ClosePump()\n    ClosePump()\n}\n"
    )
    code, _, err = run("check", "--strict", path)
    assert code == 1 and "plan.skill:7:5: error[W202]: ClosePump() does nothing here" in err


def test_lib_shows_contracts() -> None:
    code, out, _ = run("lib", ROOT / "examples" / "transfer.skill")
    assert code == 0
    assert "needs: nothing, ensures: at(des), not pump_open(), clears at(*)" in out
    assert "needs: pump_open(), ensures: not pump_open()" in out  # close_pump


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: str(p.relative_to(ROOT / "examples")))
def test_every_example_passes_strict(example: Path) -> None:
    code, _, err = run("check", "--strict", example)
    assert code == 0 and err == "", err


def test_a_skip_is_reported_only_when_it_holds_on_every_round() -> None:
    source = PUMP + (
        "primitive OpenPump() { skip when pump_open() do open_pump() }\n"
        "primitive ClosePump() { skip when not pump_open() do close_pump() }\n"
        "task t { OpenPump() repeat(3) { OpenPump() ClosePump() } }\n"
        "task u { OpenPump() OpenPump() }\n"
    )
    result = api.check_text(source)
    found = [(d.code.code, d.origin.line if d.origin else 0) for d in result.sink.diagnostics]
    assert found == [("W202", 10)]
