"""The XML loader: safe parsing, every load error (with line numbers), both leaf forms."""

from __future__ import annotations

from pathlib import Path

import pytest
from rt_support import document
from skillc.runtime.errors import LoadError
from skillc.runtime.loader import build_tree, load_tree, parse_file, parse_string
from skillc.runtime.nodes.controls import Sequence
from skillc.runtime.nodes.leaves import ActionLeaf, ConditionLeaf
from skillc.runtime.worlds.scripted import ScriptedWorld

LEAVES = {"move_to": "Action", "at": "Condition", "open_pump": "Action"}
PORTS = {
    "move_to": '<input_port name="target" type="std::string"/>',
    "at": '<input_port name="target" type="std::string"/>',
}


def world(leaves: dict[str, str] | None = None) -> ScriptedWorld:
    """A scripted world implementing ``leaves`` (default LEAVES)."""
    return ScriptedWorld(LEAVES if leaves is None else leaves)


def errors_of(xml: str, leaves: dict[str, str] | None = None, main: str | None = None) -> list:
    """The LoadError messages of loading ``xml``."""
    with pytest.raises(LoadError) as info:
        build_tree(parse_string(xml, source="t.xml"), world(leaves), main=main)
    return info.value.messages


def one_error(xml: str, **kwargs: object) -> tuple[int, str]:
    """The single error of ``xml``: (line, message)."""
    messages = errors_of(xml, **kwargs)  # type: ignore[arg-type]
    assert len(messages) == 1, [m.render() for m in messages]
    return messages[0].line, messages[0].message


def doc(body: str, extra: str = "") -> str:
    """A file with ``body`` as the main tree and the standard model."""
    return document(body, LEAVES, extra_trees=extra, ports=PORTS)


# --------------------------------------------------------------------------- success


def test_compact_and_explicit_forms() -> None:
    xml = doc('<Sequence><move_to target="a"/><Action ID="move_to" target="b"/>'
              '<Condition ID="at" target="c"/></Sequence>')
    tree = load_tree(xml, world())
    assert isinstance(tree.root, Sequence)
    kinds = [type(c) for c in tree.root.children]
    assert kinds == [ActionLeaf, ActionLeaf, ConditionLeaf]
    assert [dict(c.inputs()) for c in tree.root.children] == [
        {"target": "a"}, {"target": "b"}, {"target": "c"}]


def test_paths_follow_btcpp() -> None:
    xml = doc('<Sequence name="root"><SubTree ID="T" name="call"/><open_pump/></Sequence>',
              '<BehaviorTree ID="T"><move_to target="x"/></BehaviorTree>')
    tree = load_tree(xml, world())
    assert [n.path for n in tree.nodes()] == [
        "root", "call", "call/move_to::3", "open_pump::4"]


def test_main_tree_selection() -> None:
    xml = ('<root BTCPP_format="4"><BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>'
           '<BehaviorTree ID="B"><AlwaysFailure/></BehaviorTree></root>')
    assert load_tree(xml, world(), main="B").main == "B"
    line, message = one_error(xml)
    assert line == 1 and "main_tree_to_execute" in message and "A, B" in message
    _, message = one_error(xml, main="C")
    assert "no BehaviorTree with ID 'C'" in message


def test_single_tree_needs_no_main() -> None:
    xml = '<root BTCPP_format="4"><BehaviorTree><AlwaysSuccess/></BehaviorTree></root>'
    assert load_tree(xml, world()).root.ID == "AlwaysSuccess"


def test_main_tree_to_execute_must_exist() -> None:
    xml = ('<root BTCPP_format="4" main_tree_to_execute="Nope">'
           '<BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree></root>')
    assert "no BehaviorTree with ID 'Nope'" in one_error(xml)[1]


def test_include(tmp_path: Path) -> None:
    (tmp_path / "sub.xml").write_text(
        '<root BTCPP_format="4"><BehaviorTree ID="Sub"><open_pump/></BehaviorTree></root>')
    main = tmp_path / "main.xml"
    main.write_text(doc('<SubTree ID="Sub"/>').replace(
        '<root BTCPP_format="4" main_tree_to_execute="Main">',
        '<root BTCPP_format="4" main_tree_to_execute="Main"><include path="sub.xml"/>'))
    tree = build_tree(parse_file(main), world())
    assert [n.path for n in tree.nodes()][-1] == "Sub::1/open_pump::2"


# --------------------------------------------------------------------------- safety


def test_malformed_xml_has_a_line() -> None:
    with pytest.raises(LoadError) as info:
        parse_string('<root BTCPP_format="4">\n<BehaviorTree ID="A">\n<Sequence>\n'
                     '</BehaviorTree></root>', source="bad.xml")
    (message,) = info.value.messages
    assert message.line == 4 and "malformed XML" in message.message
    assert message.render().startswith("bad.xml:4: error: malformed XML")


def test_doctype_and_entities_are_rejected() -> None:
    bomb = ('<?xml version="1.0"?>\n<!DOCTYPE lolz [<!ENTITY lol "lol">'
            '<!ENTITY lol2 "&lol;&lol;&lol;">]>\n<root><BehaviorTree ID="A">'
            '<Action ID="&lol2;"/></BehaviorTree></root>')
    with pytest.raises(LoadError) as info:
        parse_string(bomb)
    assert info.value.messages[0].line == 2
    assert "DOCTYPE" in info.value.messages[0].message


def test_external_entity_is_not_read(tmp_path: Path) -> None:
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP SECRET")
    xxe = (f'<!DOCTYPE r [<!ENTITY x SYSTEM "file://{secret}">]>'
           '<root><BehaviorTree ID="A"><AlwaysSuccess name="&x;"/></BehaviorTree></root>')
    with pytest.raises(LoadError) as info:
        parse_string(xxe)
    assert "TOP SECRET" not in info.value.render()


def test_root_must_be_called_root() -> None:
    with pytest.raises(LoadError) as info:
        parse_string("<tree/>")
    assert "root node called <root>" in info.value.render()


# --------------------------------------------------------------------------- load errors


def test_unknown_ids_are_all_listed_in_one_error() -> None:
    xml = doc('<Sequence>\n<fly/>\n<Action ID="swim"/>\n<fly/>\n<open_pump/>\n</Sequence>')
    line, message = one_error(xml)
    assert line == 4  # the first unknown one (after the two header lines)
    assert "fly (lines 4, 6)" in message and "swim (line 5)" in message
    assert "move_to" in message  # what the world does implement


def test_world_must_implement_the_leaf() -> None:
    xml = doc("<open_pump/>")
    assert "open_pump" in one_error(xml, leaves={"move_to": "Action"})[1]


def test_builtin_missing_required_port() -> None:
    line, message = one_error(doc("<Repeat>\n<open_pump/></Repeat>"))
    assert line == 3 and "[num_cycles]" in message


def test_leaf_missing_model_port() -> None:
    assert "missing its input port [target]" in one_error(doc("<move_to/>"))[1]


def test_leaf_port_default_from_model() -> None:
    xml = document("<move_to/>", {"move_to": "Action"},
                   ports={"move_to": '<input_port name="target" default="home"/>'})
    tree = load_tree(xml, world({"move_to": "Action"}))
    assert dict(tree.root.inputs()) == {"target": "home"}  # type: ignore[attr-defined]


def test_wrong_literal_types() -> None:
    line, message = one_error(doc('<Repeat num_cycles="three"><open_pump/></Repeat>'))
    assert line == 3
    assert message == 'The port with name "num_cycles" and value "three" can not be converted to int'
    xml = document('<move distance="abc"/>', {"move": "Action"},
                   ports={"move": '<input_port name="distance" type="double"/>'})
    assert "can not be converted to double" in one_error(xml, leaves={"move": "Action"})[1]


def test_bad_model_default() -> None:
    xml = document("<move/>", {"move": "Action"},
                   ports={"move": '<input_port name="d" type="double" default="x"/>'})
    with pytest.raises(LoadError) as info:
        parse_string(xml)
    assert "default of port" in info.value.render()


def test_unknown_port_on_builtin_and_on_leaf() -> None:
    assert "[cycles]" in one_error(doc('<Repeat num_cycles="1" cycles="2"><open_pump/></Repeat>'))[1]
    assert "[speed]" in one_error(doc('<move_to target="a" speed="3"/>'))[1]


def test_recursive_subtrees() -> None:
    direct = doc('<SubTree ID="Main"/>')
    assert "Recursive behavior tree cycle detected: Main -> Main" in one_error(direct)[1]
    indirect = doc('<SubTree ID="A"/>', '<BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree>'
                   '<BehaviorTree ID="B"><Sequence><SubTree ID="A"/></Sequence></BehaviorTree>')
    assert "A -> B -> A" in one_error(indirect)[1]


def test_child_counts() -> None:
    assert "exactly 1 child, not 2" in one_error(doc("<Inverter><open_pump/><open_pump/></Inverter>"))[1]
    assert "exactly 1 child, not 0" in one_error(doc("<Inverter/>"))[1]
    assert "at least 1 child" in one_error(doc("<Sequence/>"))[1]
    assert "must have no children" in one_error(doc("<open_pump><open_pump/></open_pump>"))[1]
    assert "at least 2 children" in one_error(doc("<IfThenElse><open_pump/></IfThenElse>"))[1]
    two = doc("<open_pump/><open_pump/>")
    assert "exactly 1 child, not 2" in one_error(two)[1]


def test_subtree_errors() -> None:
    assert "no BehaviorTree with that ID" in one_error(doc('<SubTree ID="Nope"/>'))[1]
    model = '<SubTree ID="T"><input_port name="des"/></SubTree>'
    xml = doc('<SubTree ID="T"/>', '<BehaviorTree ID="T"><open_pump/></BehaviorTree>')
    xml = xml.replace("</TreeNodesModel>", model + "</TreeNodesModel>")
    assert "mandatory port called [des]" in one_error(xml)[1]
    auto = xml.replace('<SubTree ID="T"/>', '<SubTree ID="T" _autoremap="true"/>')
    load_tree(auto, world())
    call_tree = doc("<T/>", '<BehaviorTree ID="T"><open_pump/></BehaviorTree>')
    assert 'call it with <SubTree ID="T"/>' in one_error(call_tree)[1]


def test_explicit_tag_under_reactive_sequence_is_rejected() -> None:
    """Quirk Q1: BT.CPP >= 4.7 rejects <Action ID=...> directly under a ReactiveSequence."""
    xml = doc('<ReactiveSequence><Condition ID="at" target="a"/><open_pump/></ReactiveSequence>')
    assert "Unknown node type: Condition" in one_error(xml)[1]
    ok = doc('<ReactiveFallback><Condition ID="at" target="a"/><open_pump/></ReactiveFallback>')
    load_tree(ok, world())


def test_two_async_sequences_under_reactive_sequence() -> None:
    body = ("<ReactiveSequence><AsyncSequence><open_pump/></AsyncSequence>"
            "<AsyncSequence><open_pump/></AsyncSequence></ReactiveSequence>")
    assert "more than one async child" in one_error(doc(body))[1]


def test_compact_form_with_id_attribute() -> None:
    assert "Attribute [ID] is not allowed" in one_error(doc('<open_pump ID="x"/>'))[1]


def test_scripts_are_rejected_clearly() -> None:
    assert "not supported" in one_error(doc('<open_pump _skipIf="x==1"/>'))[1]
    assert "scripting is not supported" in one_error(doc('<Script code="a:=1"/>'))[1]


def test_parallel_threshold_above_child_count() -> None:
    xml = doc('<Parallel success_count="3"><open_pump/><open_pump/></Parallel>')
    assert "larger than the number of children" in one_error(xml)[1]


def test_blackboard_type_conflict() -> None:
    leaves = {"a": "Action", "b": "Action"}
    xml = document('<Sequence><a x="{k}"/><b y="{k}"/></Sequence>', leaves,
                   ports={"a": '<input_port name="x" type="int"/>',
                          "b": '<input_port name="y" type="double"/>'})
    assert "initially created with type [int]" in one_error(xml, leaves=leaves)[1]


def test_subtree_numeric_literal_is_typed_like_btcpp() -> None:
    """BT.CPP 4.10 stores ``distance="2"`` as an int: a double port reading it fails the load."""
    leaves = {"move": "Action"}
    ports = {"move": '<input_port name="distance" type="double"/>'}
    sub = '<BehaviorTree ID="T"><move distance="{distance}"/></BehaviorTree>'
    bad = document('<SubTree ID="T" distance="2"/>', leaves, extra_trees=sub, ports=ports)
    assert "initially created with type [int]" in one_error(bad, leaves=leaves)[1]
    good = document('<SubTree ID="T" distance="2.0"/>', leaves, extra_trees=sub, ports=ports)
    tree = load_tree(good, world(leaves))
    assert dict(tree.leaves[0].inputs()) == {"distance": 2.0}


def test_all_errors_are_collected() -> None:
    xml = doc('<Sequence>\n<Repeat><open_pump/></Repeat>\n<Inverter/>\n<fly/>\n</Sequence>')
    messages = errors_of(xml)
    assert [m.line for m in messages] == [4, 5, 6]


def test_unreadable_file(tmp_path: Path) -> None:
    with pytest.raises(LoadError) as info:
        parse_file(tmp_path / "missing.xml")
    assert "cannot read file" in info.value.render()
