"""Reading demonstrations: calls, canonical forms, inferred declarations, line-numbered errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from skillc.compiler import ir
from skillc.compiler.backends.skill_source import format_call
from skillc.compiler.diagnostics import DiagnosticSink
from skillc.compiler.frontends.demos import CallSyntaxError, parse_call, read_demos_text


def read(lines: list[object] | str, imports: tuple[str, ...] = ()) -> tuple[object, str]:
    text = lines if isinstance(lines, str) else "".join(
        (line if isinstance(line, str) else json.dumps(line)) + "\n" for line in lines
    )
    sink = DiagnosticSink()
    demos = read_demos_text(text, "demos.jsonl", sink, imports)
    return demos, sink.render()


def step(episode: int, state: dict[str, object], action: str | None, **extra: object) -> dict[str, object]:
    return {"episode": episode, "state": state, "action": action, **extra}


# --------------------------------------------------------------------------- calls


def test_parse_call_forms() -> None:
    call = parse_call('pull(door, side=right, force=2.5, n=3, ok=true, text="a \\"b\\"")')
    assert call.name == "pull"
    assert [a.keyword for a in call.args] == [None, "side", "force", "n", "ok", "text"]
    assert call.args[0].value == ir.Name("door")
    assert call.args[2].value == ir.Literal(2.5)
    assert call.args[3].value == ir.Literal(3)
    assert call.args[4].value == ir.Literal(True)
    assert call.args[5].value == ir.Literal('a "b"')
    assert format_call(parse_call("  open_door(  )  ")) == "open_door()"


@pytest.mark.parametrize(
    ("text", "offset"),
    [("x", 1), ("x(", 2), ("x(a b)", 4), ("x(a=1, b)", 7), ("x(a))", 4), ("(a)", 0), ("x(a,,)", 4), ("x(@)", 2)],
)
def test_parse_call_errors(text: str, offset: int) -> None:
    with pytest.raises(CallSyntaxError) as info:
        parse_call(text)
    assert info.value.offset == offset


names = st.from_regex(r"[a-z][a-z0-9_]{0,6}", fullmatch=True).filter(lambda s: s not in ("true", "false"))
values = st.one_of(
    names.map(ir.Name),
    st.integers(-1000, 1000).map(ir.Literal),
    st.floats(-1e3, 1e3, allow_nan=False).map(ir.Literal),
    st.booleans().map(ir.Literal),
    st.text(st.characters(codec="ascii", exclude_categories=("Cc",)), max_size=8).map(ir.Literal),
)


@settings(max_examples=200, deadline=None)
@given(names, st.lists(values, max_size=4))
def test_format_then_parse_round_trips(name: str, args: list[ir.Value]) -> None:
    call = ir.Call(name, tuple(ir.Arg(v) for v in args))
    assert parse_call(format_call(call)) == call


# --------------------------------------------------------------------------- files


def test_minimal_line_and_extra_keys_are_kept() -> None:
    demos, out = read([
        step(0, {"at(sim_card)": False, "pump_open()": False}, "MoveTo(sim_card)", note="first"),
        step(0, {"at(sim_card)": True, "pump_open()": False}, None),
    ], ("assembly",))
    assert out == ""
    assert demos.steps[0].extra == {"note": "first"}
    assert list(demos.features) == ["at(sim_card)", "pump_open()"]
    assert list(demos.actions) == ["MoveTo(sim_card)"]
    assert demos.has_final_states and demos.imports == ("assembly",)


def test_library_key_and_canonical_forms() -> None:
    demos, out = read([
        step(0, {"at( sim_card )": False}, "move(forward, 0.02)", library="assembly"),
        step(0, {"at( sim_card )": True}, "move(forward, distance=0.05)"),
        step(1, {"at( sim_card )": True}, "move(direction=up)"),
    ])
    assert out == ""
    assert demos.imports == ("assembly",)
    assert list(demos.features) == ["at(sim_card)"]
    # the default distance is left out; a different one is a keyword
    assert list(demos.actions) == ["move(forward)", "move(forward, distance=0.05)", "move(up)"]
    assert demos.declarations == ()


def test_unknown_calls_get_declarations() -> None:
    demos, out = read([
        step(0, {"door_open()": False, "near(door)": False, "dist(door)": 2}, "go_to(door)"),
        step(0, {"door_open()": False, "near(door)": True, "dist(door)": 0.5}, "open_door(side=left, force=2)"),
        step(1, {"door_open()": False, "near(door)": True, "dist(door)": 0.4}, "open_door(side=right, force=2.5)"),
        step(1, {"door_open()": True, "near(door)": True, "dist(door)": 0.4}, 'say("done")'),
    ])
    assert out == ""
    by_name = {d.name: d for d in demos.declarations}
    assert [s for s, d in by_name.items() if isinstance(d, ir.SymbolDecl)] == ["door", "left", "right"]
    open_door = by_name["open_door"]
    assert isinstance(open_door, ir.LeafDecl) and open_door.kind == "action"
    assert [(p.name, p.type.name) for p in open_door.params] == [("side", "Object"), ("force", "Float")]
    assert by_name["say"].params[0].type.name == "String"  # type: ignore[union-attr]
    assert by_name["dist"].kind == "condition"  # type: ignore[union-attr]
    assert demos.features["dist(door)"].numeric
    assert "open_door(left, 2.0)" in demos.actions


def test_reserved_port_names_are_renamed() -> None:
    demos, out = read([step(0, {"x()": True}, 'say(name="Ada", _id=3)'), step(0, {"x()": False}, None)])
    assert out == ""
    say = next(d for d in demos.declarations if getattr(d, "name", "") == "say")
    assert [p.name for p in say.params] == ["name_value", "id_value"]  # type: ignore[union-attr]
    assert list(demos.actions) == ['say("Ada", 3)']


def test_names_of_the_library_keep_their_kind() -> None:
    demos, out = read([
        step(0, {"face_up(sim_card)": False, "dusty(platform)": True}, "wipe(platform)", library="assembly"),
    ])
    assert out == ""
    wipe = next(d for d in demos.declarations if getattr(d, "name", "") == "wipe")
    assert wipe.params[0].type.name == "Location"  # type: ignore[union-attr]
    assert not any(isinstance(d, ir.SymbolDecl) for d in demos.declarations)


ERRORS = [
    ('{"episode": 0, "state": {}, "action": "a()"', "demos.jsonl:1:44: error[E050]"),
    ("[1, 2]", "demos.jsonl:1:1: error[E051]: a step is a JSON object"),
    ('{"episode": 0, "state": {}}', "error[E051]: the step lacks `action`"),
    ('{"episode": true, "state": {}, "action": "a()"}', "demos.jsonl:1:2: error[E052]: `episode` is an integer"),
    ('{"episode": 0, "state": [], "action": "a()"}', "demos.jsonl:1:16: error[E052]: `state` is an object"),
    ('{"episode": 0, "state": {"x()": "yes"}, "action": "a()"}', "demos.jsonl:1:26: error[E052]: the value of `x()`"),
    ('{"episode": 0, "state": {"x()": true}, "action": 3}', "demos.jsonl:1:40: error[E052]: `action` is a call"),
    ('{"episode": 0, "state": {"x": true}, "action": "a()"}', "demos.jsonl:1:28: error[E053]: `x` is not a call"),
    ('{"episode": 0, "state": {"x()": true}, "action": "a(b c)"}', "demos.jsonl:1:55: error[E053]"),
    ('{"episode": 0, "state": {"last_action_is(1, \\"a()\\")": true}, "action": "a()"}', "error[E058]"),
    ('{"episode": 0, "state": {"MoveTo(sim_card)": true}, "action": "a()", "library": "assembly"}', "error[E054]: `MoveTo` is an action of the library"),
    ('{"episode": 0, "state": {"x()": true}, "action": "MoveTo(sim_crd)", "library": "assembly"}', "hint: did you mean `sim_card`?"),
    ('{"episode": 0, "state": {"x()": true}, "action": "move(forward, speed=2)", "library": "assembly"}', "`move` has no parameter `speed`"),
    ('{"episode": 0, "state": {"x()": true}, "action": "MoveTo()", "library": "assembly"}', "`MoveTo` needs the argument `des`"),
    ('{"episode": 0, "state": {"x()": true}, "action": "y(1)"}\n{"episode": 0, "state": {"x()": true}, "action": "y(a, 2)"}', "demos.jsonl:2:"),
    ('{"episode": 0, "state": {"x()": true}, "action": null}\n{"episode": 0, "state": {"x()": true}, "action": "y()"}', "demos.jsonl:2:2: error[E055]"),
    ('{"episode": 0, "state": {"x()": true}, "action": "y()"}\n{"episode": 0, "state": {"z()": true}, "action": "y()"}', "demos.jsonl:2:16: error[E056]: this state lacks `x()` and adds `z()`"),
    ('{"episode": 0, "state": {"x()": true}, "action": "y()"}\n{"episode": 0, "state": {"x()": 1}, "action": "y()"}', "error[E052]: `x()` is a number here but a boolean on line 1"),
    ("\n\n", "error[E057]"),
    ('{"episode": 0, "state": {"x()": true}, "action": "y()", "library": "nowhere"}', "error[E006]"),
]


@pytest.mark.parametrize(("text", "expected"), ERRORS, ids=[e[1][:40] for e in ERRORS])
def test_errors_are_positioned(text: str, expected: str) -> None:
    demos, out = read(text)
    assert demos is None
    assert expected in out, out


def test_all_errors_are_reported() -> None:
    demos, out = read([
        '{"episode": 0, "state": {"x()": true}, "action": "y()"',
        '{"episode": 0, "state": {"x()": true}, "action": "y("}',
        '{"episode": 0, "state": {"x()": true}, "action": 7}',
    ])
    assert demos is None
    assert "3 errors" in out
    assert out.count("^") >= 3  # each quotes its line with a caret


def test_read_demos_file(tmp_path: Path) -> None:
    from skillc.compiler.frontends.demos import read_demos

    path = tmp_path / "d.jsonl"
    path.write_bytes(b'{"episode": 0, "state": {"x()": true}, "action": "y()"}\n\xff\n')
    sink = DiagnosticSink()
    assert read_demos(path, sink) is None
    assert "E002" in sink.render()
    sink = DiagnosticSink()
    assert read_demos(tmp_path / "missing.jsonl", sink) is None
    assert "E001" in sink.render()
