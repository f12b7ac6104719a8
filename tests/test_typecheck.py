"""Unit tests of the checker (``compiler/typecheck.py``) for its trickier rules."""

from __future__ import annotations

from pathlib import Path

import pytest
from skillc.compiler import api
from skillc.compiler.typecheck import BTCPP_BUILTIN_IDS, accepts, literal_type, signature

PRELUDE = """
object cup, plate
location table, shelf
enum Direction { up, down, left, right }
enum Colour { red, green }
action pick(item: Object)
action place(where: Location)
action move(direction: Direction, distance: Float = 0.02)
action wait(ticks: Int)
action say(text: String)
action paint(colour: Colour)
condition at(where: Location)
condition holding(item: Object)
"""


def check(body: str, prelude: str = PRELUDE) -> api.Result:
    return api.check_text(prelude + body)


def codes(body: str, prelude: str = PRELUDE) -> list[str]:
    """The codes of every diagnostic, in position order."""
    return [d.code.code for d in check(body, prelude).sink.sorted()]


def errors(body: str, prelude: str = PRELUDE) -> list[str]:
    return [d.code.code for d in check(body, prelude).sink.sorted() if d.is_error]


# --------------------------------------------------------------------------- accepts / literals


@pytest.mark.parametrize(
    ("expected", "actual", "ok"),
    [
        ("Location", "Object", True),
        ("Object", "Location", False),
        ("Float", "Int", True),
        ("Int", "Float", False),
        ("String", "Object", False),
        ("Bool", "Int", False),
        ("Direction", "Direction", True),
        ("Direction", "String", False),
        ("String", "Direction", False),
    ],
)
def test_accepts(expected: str, actual: str, ok: bool) -> None:
    assert accepts(expected, actual) is ok


def test_literal_types() -> None:
    assert [literal_type(v) for v in (True, 1, 1.0, "x")] == ["Bool", "Int", "Float", "String"]


# --------------------------------------------------------------------------- Object / Location


def test_object_where_location_expected_is_ok() -> None:
    assert codes(
        """
skill go(target: Location) { place(target) }
task t {
    place(cup)
    check at(plate)
    go(cup)
}
"""
    ) == []


def test_object_parameter_where_location_expected_is_ok() -> None:
    assert codes("skill s(thing: Object) { place(thing) }\n") == []


def test_location_where_object_expected_is_an_error() -> None:
    result = check("task t { pick(table) }\n")
    (diag,) = result.sink.sorted()
    assert diag.code.code == "E024"
    assert "`item` expects an Object, but `table` is a Location" in diag.message
    assert diag.hint is not None and "object" in diag.hint
    assert diag.origin is not None and (diag.origin.col, diag.origin.end_col) == (15, 20)


def test_location_parameter_where_object_expected_is_an_error() -> None:
    assert errors("skill s(where: Location) { pick(where) }\n") == ["E024"]


def test_string_for_a_symbol_gets_a_hint() -> None:
    (diag,) = check('task t { place("table") }\n').sink.sorted()
    assert diag.code.code == "E024" and diag.hint is not None and "bare names" in diag.hint


# --------------------------------------------------------------------------- numbers


def test_int_where_float_expected_is_ok() -> None:
    assert codes("task t { move(up, 1) }\nskill s(n: Int) { move(up, n) }\n") == []


def test_float_where_int_expected_is_an_error() -> None:
    assert errors("task t { wait(1.5) }\n") == ["E024"]


def test_bool_is_not_a_number() -> None:
    assert errors("task t { wait(true) }\n") == ["E024"]


# --------------------------------------------------------------------------- enums


def test_enum_members_are_accepted() -> None:
    assert codes("task t { move(left) paint(red) move(direction=right, distance=0.5) }\n") == []


def test_member_of_another_enum_is_an_error() -> None:
    (diag,) = check("task t { move(red) }\n").sink.sorted()
    assert diag.code.code == "E025"
    assert "`red` is not a member of `Direction`" in diag.message
    assert diag.hint is not None and "up, down, left, right" in diag.hint


def test_misspelt_member_gets_a_suggestion() -> None:
    (diag,) = check("task t { move(lfet) }\n").sink.sorted()
    assert diag.code.code == "E025" and diag.hint == "did you mean `left`?"


def test_enum_member_where_string_expected_is_an_error() -> None:
    assert errors("task t { say(up) }\n") == ["E024"]


def test_member_shared_by_two_enums_resolves_by_expected_type() -> None:
    prelude = "enum A { on, off }\nenum B { on, idle }\naction a(x: A)\naction b(x: B)\n"
    assert codes("task t { a(on) b(on) a(off) b(idle) }\n", prelude) == []
    assert errors("task t { a(idle) }\n", prelude) == ["E025"]


SHARED = "enum A { on, off }\nenum B { on, idle }\naction say(text: String)\naction wait(ticks: Int)\naction a(x: A)\n"
"""Two enums that share the member `on`."""


def test_ambiguous_member_where_string_expected_is_an_error() -> None:
    # Once a bug: a member shared by two enums passed as a String was silently accepted.
    (diag,) = check("task t { say(on) }\n", SHARED).sink.sorted()
    assert diag.code.code == "E024"
    assert diag.message == "`text` expects a String, but `on` is a member of the enums `A` and `B`"
    assert diag.hint == 'strings are quoted: write `"on"`, not `on`'
    assert diag.origin is not None and (diag.origin.col, diag.origin.end_col) == (14, 16)


def test_ambiguous_member_where_int_or_symbol_expected_is_an_error() -> None:
    assert errors("task t { wait(on) }\n", SHARED) == ["E024"]
    assert errors("task t { wait(ticks=on) }\n", SHARED) == ["E024"]
    assert errors("action go(w: Location)\ntask t { go(on) }\n", SHARED) == ["E024"]
    assert errors("action s2(text: String = on)\n", SHARED) == ["E024"]


def test_member_of_one_enum_where_string_expected_gets_a_hint() -> None:
    (diag,) = check("task t { say(up) }\n").sink.sorted()
    assert diag.message == "`text` expects a String, but `up` is a `Direction`"
    assert diag.hint == 'strings are quoted: write `"up"`, not `up`'


def test_shared_member_resolves_where_an_enum_is_expected() -> None:
    # As an argument, a default, or a `set` of a key whose type is known.
    assert codes("skill s(q: A = on) {\n    a(q)\n    a(on)\n    set q = on\n}\n", SHARED) == []


def test_shared_member_of_another_enum_is_not_a_member() -> None:
    assert errors("enum C { x }\naction c(m: C)\ntask t { c(on) }\n", SHARED) == ["E025"]


def test_set_of_a_shared_member_is_ambiguous() -> None:
    (diag,) = check("task t {\n    set v = on\n    a(v)\n}\n", SHARED).sink.sorted()
    assert diag.code.code == "E024"
    assert diag.message == "`on` is a member of the enums `A` and `B`: the type of `v` is ambiguous"
    assert diag.hint is not None and "pass `on` directly" in diag.hint


def test_a_symbol_or_local_named_like_a_shared_member_is_not_ambiguous() -> None:
    assert codes("object on\naction pick(i: Object)\ntask t { pick(on) }\n", SHARED) == []
    assert codes("skill s(on: String) { say(on) }\n", SHARED) == []
    assert codes('task t {\n    set on = "x"\n    say(on)\n}\n', SHARED) == []


def test_enum_parameter_passed_on() -> None:
    assert codes("skill s(d: Direction) { move(d) }\n") == []
    assert errors("skill s(c: Colour) { move(c) }\n") == ["E024"]


def test_enum_member_as_set_value_has_the_enum_type() -> None:
    assert codes("skill s() {\n    set d = left\n    move(d)\n}\n") == []
    assert errors("skill s() {\n    set c = red\n    move(c)\n}\n") == ["E024"]


def test_enum_named_like_a_builtin_type_is_rejected() -> None:
    assert errors("enum Float { a, b }\naction go(x: Float)\ntask t { go(a) }\n", prelude="") != []


# --------------------------------------------------------------------------- shadowing and locals


def test_parameter_shadows_a_symbol() -> None:
    # `cup` is the parameter (an Int) inside `s`, not the object.
    assert codes("skill s(cup: Int) { wait(cup) }\n") == []
    (diag,) = check("skill s(cup: Int) { pick(cup) }\n").sink.sorted()
    assert diag.code.code == "E024" and "`cup` is an Int" in diag.message


def test_parameter_shadows_an_enum_member() -> None:
    assert codes("skill s(up: Location) { place(up) }\n") == []
    assert errors("skill s(up: Location) { move(up) }\n") == ["E024"]


def test_set_introduces_a_typed_local() -> None:
    assert codes("skill s() {\n    set k = cup\n    pick(k)\n}\n") == []
    assert errors("skill s() {\n    set k = 3\n    place(k)\n}\n") == ["E024"]


def test_locals_do_not_leak_between_definitions() -> None:
    assert errors("skill a(x: Object) { pick(x) }\nskill b() { pick(x) }\n") == ["E010"]


def test_undefined_name_suggests_parameters_and_symbols() -> None:
    diags = check("skill s(thing: Object) { pick(thnig) }\n").sink.sorted()
    (diag,) = [d for d in diags if d.is_error]
    assert diag.code.code == "E010" and diag.hint == "did you mean `thing`?"


# --------------------------------------------------------------------------- recursion


def test_recursion_cycle_reported_once_with_its_path() -> None:
    result = check("skill a() { b() }\nskill b() { c() }\nskill c() { a() }\ntask t { a() }\n")
    recursion = [d for d in result.sink.diagnostics if d.code.code == "E013"]
    assert len(recursion) == 1
    assert "a → b → c → a" in recursion[0].message


def test_two_cycles_two_diagnostics() -> None:
    result = check("skill a() { b() }\nskill b() { a() }\nskill c() { c() }\nskill d() { a() c() }\n")
    messages = sorted(d.message for d in result.sink.diagnostics if d.code.code == "E013")
    assert len(messages) == 2
    assert "a → b → a" in messages[0] and "c → c" in messages[1]


def test_recursion_through_an_alias_and_a_primitive() -> None:
    result = check("primitive P() { do again() }\nskill s() { P() }\nalias again = s\n")
    (diag,) = [d for d in result.sink.diagnostics if d.code.code == "E013"]
    assert "P → s → P" in diag.message


def test_recursion_inside_nested_blocks_and_conditions_is_found() -> None:
    assert "E013" in errors("skill s() {\n    fallback {\n        until at(table) { retry(2) { s() } }\n    }\n}\n")


def test_no_recursion_for_a_diamond() -> None:
    assert codes("skill a() { b() c() }\nskill b() { d() }\nskill c() { d() }\nskill d() { wait(1) }\n") == []


# --------------------------------------------------------------------------- defaults


def test_defaults_are_type_checked() -> None:
    assert errors('action a(x: Int = "one")\n') == ["E024"]
    assert errors("action a(x: Object = table)\n") == ["E024"]
    assert errors("action a(x: Direction = red)\n") == ["E025"]
    assert errors("action a(x: Location = nowhere)\n") == ["E010"]


def test_valid_defaults() -> None:
    assert codes("action a(x: Float = 1, y: Location = cup, d: Direction = up, s: String = \"\")\n") == []


def test_default_after_non_default_and_missing_default() -> None:
    assert errors("action a(x: Int = 1, y: Int)\n") == ["E028"]
    assert codes("action a(x: Int, y: Int = 1)\ntask t { a(1) }\n") == []


def test_defaults_fill_missing_arguments() -> None:
    assert codes("task t { move(up) }\n") == []
    (diag,) = check("task t { move(distance=1.0) }\n").sink.sorted()
    assert diag.code.code == "E020" and "`direction`" in diag.message


# --------------------------------------------------------------------------- aliases


def test_alias_resolves_for_statements_and_conditions() -> None:
    body = """
alias grab = pick
alias grasp = grab
alias there = at
task t {
    grasp(cup)
    check there(table)
}
"""
    assert codes(body) == []


def test_alias_calls_check_the_target_signature() -> None:
    (diag,) = check("alias grab = pick\ntask t { grab(cup, plate) }\n").sink.sorted()
    assert diag.code.code == "E020"
    assert diag.hint == "the signature is `pick(item: Object)`"


def test_alias_to_action_is_not_a_condition() -> None:
    assert errors("alias grab = pick\ntask t { check grab(cup) }\n") == ["E015"]


def test_alias_to_undefined_name() -> None:
    (diag,) = check("alias grab = pcik\n").sink.sorted()
    assert diag.code.code == "E010"
    assert "`pcik`" in diag.message and diag.hint == "did you mean `pick`?"


def test_alias_cycle_is_reported() -> None:
    result = check("alias a = b\nalias b = a\n")
    assert [d.code.code for d in result.sink.diagnostics] == ["E010", "E010"]


def test_alias_to_a_symbol_says_what_it_is() -> None:
    (diag,) = check("alias x = cup\n").sink.sorted()
    assert "not defined" not in diag.message


# --------------------------------------------------------------------------- names and misc


def test_names_reserved_by_btcpp() -> None:
    for name in ("Sequence", "Parallel", "SubTree", "Root"):
        assert name in BTCPP_BUILTIN_IDS
        assert errors(f"skill {name}() {{ wait(1) }}\n") == ["E012"]


def test_duplicate_across_an_import_points_at_both(tmp_path: Path) -> None:
    (tmp_path / "lib.skill").write_text("action pick(item: Object)\nobject cup\n", encoding="utf-8")
    result = api.check_text('import "lib"\naction pick(item: Object)\n', base_dir=tmp_path)
    (diag,) = result.sink.diagnostics
    assert diag.code.code == "E011"
    assert diag.notes and diag.notes[0][1] is not None and diag.notes[0][1].source.endswith("lib.skill")


def test_unused_parameters_warn_but_leaf_parameters_do_not() -> None:
    result = check("action a(unused: Int)\nskill s(x: Int, y: Int) { wait(y) }\n", prelude="action wait(ticks: Int)\n")
    assert result.ok
    assert [d.code.code for d in result.sink.diagnostics] == ["W101"]
    assert "`x`" in result.sink.diagnostics[0].message


def test_parameters_used_only_in_conditions_count_as_used() -> None:
    assert codes("skill s(w: Location) { check at(w) }\nprimitive P(w: Location) { requires at(w) do wait(1) }\n") == []


def test_arguments_of_an_undefined_callee_are_still_checked() -> None:
    assert errors("task t { pikc(cpu) }\n") == ["E010", "E010"]


def test_every_error_is_reported_in_one_run() -> None:
    body = """
task t {
    pick(table)
    wait(1.5)
    move(sideways)
    nothing()
    retry(0) { wait(1) }
    check pick(cup)
}
"""
    assert errors(body) == ["E024", "E024", "E025", "E010", "E027", "E015"]


def test_signature_text() -> None:
    scope = check("").scope
    assert scope is not None
    assert signature(scope.leaves["move"]) == "move(direction: Direction, distance: Float = 0.02)"


def test_check_returns_the_scope() -> None:
    result = check("skill s() { wait(1) }\ntask t { s() }\n")
    assert result.ok and result.scope is not None
    assert set(result.scope.definitions) == {"s", "t"}
    assert {"cup", "table"} <= set(result.scope.symbols)


def test_keyword_named_definition_is_rejected() -> None:
    assert errors("skill fail() { wait(1) }\n") != []
