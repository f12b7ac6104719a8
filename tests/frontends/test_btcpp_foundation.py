"""The BehaviorTree.CPP foundation: the node table and the one safe XML reader."""

from __future__ import annotations

import dataclasses

import pytest
from skillc.compiler import ir
from skillc.compiler.backends.btcpp_xml import STATEMENT_LOWERINGS
from skillc.compiler.btcpp import nodes as bt
from skillc.compiler.btcpp.xml_io import Locator, parse_xml
from skillc.compiler.diagnostics import DiagnosticSink
from skillc.compiler.typecheck import BTCPP_BUILTIN_IDS
from skillc.runtime.nodes import BUILTINS

# --------------------------------------------------------------------------- the node table


def test_every_node_is_well_formed() -> None:
    for node_id, spec in bt.BUILTIN_NODES.items():
        assert node_id == spec.id
        assert spec.max_children is None or spec.min_children <= spec.max_children
        if spec.is_leaf:
            assert spec.max_children == 0
        elif spec.category == "Decorator":
            assert (spec.min_children, spec.max_children) == (1, 1)
        names = [p.name for p in spec.ports]
        assert len(names) == len(set(names)), node_id
        for port in spec.ports:
            assert not (port.required and port.default is not None), (node_id, port.name)


def test_lowerings_name_real_ir_classes_and_fields() -> None:
    for name, spec in bt.LOWERED_FROM.items():
        cls = getattr(ir, name)
        fields = {f.name for f in dataclasses.fields(cls)}
        for port in spec.ports:
            if port.ir_field is not None:
                assert port.ir_field in fields, (name, port.name)
        assert STATEMENT_LOWERINGS[cls] is not None
    for spec in bt.CONDITION_NODES.values():
        assert spec.condition_from in ("And", "Or", "Not", "Const")


def test_the_table_is_the_runtime_registry() -> None:
    assert set(BUILTINS) == set(bt.SUPPORTED_NODES)
    assert all(BUILTINS[node_id].spec is spec for node_id, spec in bt.SUPPORTED_NODES.items())
    assert set(bt.UNSUPPORTED_NODES) | set(bt.SUPPORTED_NODES) == set(bt.BUILTIN_NODES)


def test_reserved_ids_are_the_checkers() -> None:
    assert bt.RESERVED_NODE_IDS == BTCPP_BUILTIN_IDS


def test_the_table_cannot_be_changed() -> None:
    with pytest.raises(TypeError):
        bt.BUILTIN_NODES["Mine"] = bt.NodeSpec("Mine", "Action")  # type: ignore[index]
    with pytest.raises(dataclasses.FrozenInstanceError):
        bt.BUILTIN_NODES["Sequence"].min_children = 0  # type: ignore[misc]


# --------------------------------------------------------------------------- the reader


def parse(text: str, **kwargs: int) -> tuple[object, DiagnosticSink]:
    sink = DiagnosticSink()
    return parse_xml(text.encode(), "t.xml", sink, **kwargs), sink


def test_locator_finds_each_element_and_attribute() -> None:
    text = (
        '<root BTCPP_format="4">\n'
        "<!-- <Sequence> in a comment -->\n"
        '  <BehaviorTree ID="A"><Sequence><a x="1"/><a\n'
        "     y='2>' x=\"{k}\"/></Sequence></BehaviorTree></root>"
    )
    root, sink = parse(text)
    assert root is not None and not sink.diagnostics
    locator = Locator("t.xml", sink.sources["t.xml"])
    elements = list(root.iter())  # type: ignore[attr-defined]
    starts = [(o.line, o.col, o.end_col) for o in map(locator.element, elements)]
    assert starts == [(1, 1, 6), (3, 3, 16), (3, 24, 33), (3, 34, 36), (3, 44, 46)]
    first, second = elements[3], elements[4]
    assert (locator.attribute(first, "x").line, locator.attribute(first, "x").col) == (3, 37)
    assert (locator.attribute(second, "x").line, locator.attribute(second, "x").col) == (4, 13)
    assert locator.attribute(second, "missing") == locator.element(second)


@pytest.mark.parametrize(
    ("text", "code"),
    [
        ('<!DOCTYPE r [<!ENTITY x "y">]><root/>', "E041"),
        ("<root>&x;</root>", "E041"),
        ("", "E040"),
        ("<root><a></root>", "E040"),
        ("<root>" + "<a>" * 300 + "</a>" * 300 + "</root>", "E005"),
    ],
)
def test_bad_input_is_one_diagnostic(text: str, code: str) -> None:
    root, sink = parse(text)
    assert root is None
    assert [d.code.code for d in sink.diagnostics] == [code]


def test_depth_limit_is_reported_at_the_element() -> None:
    root, sink = parse("<root>\n" + "<a>" * 5 + "</a>" * 5 + "</root>", max_depth=4)
    assert root is None
    (diagnostic,) = sink.diagnostics
    assert diagnostic.code.code == "E005"
    assert diagnostic.origin is not None
    assert (diagnostic.origin.line, diagnostic.origin.col) == (2, 10)
