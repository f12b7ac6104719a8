"""IR equality: structural, origins left out, and literals typed (``1``, ``true``, ``1.0`` differ)."""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import given
from hypothesis import strategies as st
from skillc.compiler import ir
from skillc.compiler.backends.btcpp_xml import literal_text

values = st.one_of(
    st.booleans(),
    st.integers(min_value=-3, max_value=3),
    st.sampled_from([0.0, -0.0, 1.0, -1.0, 2.0, 0.5]),
    st.floats(allow_nan=False, allow_infinity=False),
    st.sampled_from(["", "1", "true", "1.0", "a"]),
)


def test_literals_of_different_types_are_different() -> None:
    one, true, one_float = ir.Literal(1), ir.Literal(True), ir.Literal(1.0)
    assert one != true and one != one_float and true != one_float
    assert ir.Literal(0) != ir.Literal(False) != ir.Literal(0.0)
    assert len({one, true, one_float}) == 3
    assert len({ir.Literal(0.0), ir.Literal(-0.0)}) == 2  # "0.0" and "-0.0" in the XML
    assert ir.Literal(1) == ir.Literal(1) and ir.Literal(True) == ir.Literal(True)
    assert ir.Literal(1) != 1  # not equal to a bare value either


def test_equality_reaches_literals_inside_nodes() -> None:
    def call(value: bool | int | float) -> ir.Call:
        return ir.Call("f", (ir.Arg(ir.Literal(value)),))

    assert call(1) != call(True) and call(1) != call(1.0)
    assert ir.Check(ir.And((call(1), call(2)))) == ir.Check(ir.And((call(1), call(2))))
    assert ir.Param("d", ir.TypeRef("Float"), ir.Literal(2)) != ir.Param(
        "d", ir.TypeRef("Float"), ir.Literal(2.0)
    )
    assert {call(1): "int"}.get(call(True)) is None


@given(values, values)
def test_literal_equality_means_the_same_xml_text(a: bool | int | float | str,
                                                  b: bool | int | float | str) -> None:
    la, lb = ir.Literal(a), ir.Literal(b)
    assert (la == lb) == (type(a) is type(b) and literal_text(a) == literal_text(b))
    if la == lb:
        assert hash(la) == hash(lb)


@given(values)
def test_origins_are_left_out_of_equality(value: bool | int | float | str) -> None:
    here = ir.Literal(value, origin=ir.Origin("a.skill", 3, 4, 3, 5))
    there = ir.Literal(value, origin=ir.Origin("b.skill", 9, 1, kind="xml"))
    assert here == there and hash(here) == hash(there)
    assert ir.Arg(here, "k") == ir.Arg(there, "k")


def test_literals_stay_frozen() -> None:
    literal = ir.Literal(1)
    with pytest.raises(dataclasses.FrozenInstanceError):
        literal.value = 2  # type: ignore[misc]
    assert dataclasses.replace(literal, value=2.0) == ir.Literal(2.0)
    assert not hasattr(literal, "__dict__")  # still slotted
