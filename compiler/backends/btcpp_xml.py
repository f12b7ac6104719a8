"""Back end: checked IR → BehaviorTree.CPP v4 XML (lxml).

Lowering (``docs/btcpp.md`` describes the nodes; ``compiler/btcpp/nodes.py`` says
which statement lowers to which node and which field goes to which port):

* one ``<BehaviorTree ID>`` per skill, primitive and task that the file
  defines or reaches; ``main_tree_to_execute`` names the entry point;
* a call of a leaf is a compact element ``<move_to target="{des}"/>``; a call
  of a primitive, skill or task is ``<SubTree ID=… port="…"/>`` with every
  port remapped explicitly (defaults filled in);
* a parameter used inside a tree is the blackboard reference ``{param}``;
* a primitive is ``Sequence[requires, Fallback[skip when, do]]``;
* ``if c {A}`` / ``while c {A}`` without ``else`` is ``IfThenElse[c, A,
  AlwaysSuccess]`` / ``WhileDoElse[…]``: a missing ``else`` succeeds;
  ``else { fail }`` is BT.CPP's two-child form ``IfThenElse[c, A]``, which fails
  when ``c`` is false; any other ``else`` is the third child;
* ``<TreeNodesModel>`` declares every leaf and subtree with typed ports, so
  Groot2 and BehaviorTree.CPP accept the file without more metadata.

Output is deterministic: trees in program order, models sorted by kind and
ID, two-space indentation.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from lxml import etree

from .. import ir
from ..btcpp.nodes import LOWERED_FROM, NodeSpec
from ..typecheck import Scope, bind_arguments, reachable

PORT_TYPES = {
    "Object": "std::string",
    "Location": "std::string",
    "String": "std::string",
    "Bool": "bool",
    "Int": "int",
    "Float": "double",
}
"""C++ type names BT.CPP's writeTreeNodesModelXML would write for our types (enums are strings)."""


class LoweringError(Exception):
    """The IR contains a node the back end cannot lower (a compiler bug, not user error)."""


_SEQUENCE = LOWERED_FROM["Sequence"].id
_FALLBACK = LOWERED_FROM["Fallback"].id
_SUCCEED = LOWERED_FROM["Succeed"].id
_FAIL = LOWERED_FROM["Fail"].id
_RETRY = LOWERED_FROM["Retry"]
_CONDITION_TAGS = {
    ir.Not: LOWERED_FROM["Invert"].id,
    ir.And: _SEQUENCE,
    ir.Or: _FALLBACK,
}


def port_type(type_name: str) -> str:
    """The BT.CPP type string of a language type."""
    return PORT_TYPES.get(type_name, "std::string")


def port_description(type_name: str, scope: Scope) -> str:
    """The text of a port's model element: its language type, and an enum's members."""
    enum = scope.enums.get(type_name)
    if enum is not None:
        return f"{type_name}: one of {', '.join(enum.members)}"
    return type_name


def value_text(value: ir.Value | None, local_names: frozenset[str] | set[str]) -> str:
    """A port value: ``{name}`` for a parameter or local, else the literal text."""
    if value is None:
        return ""
    if isinstance(value, ir.Name):
        return f"{{{value.id}}}" if value.id in local_names else value.id
    return literal_text(value.value)


def literal_text(value: bool | int | float | str) -> str:
    """A literal as BehaviorTree.CPP's convertFromString reads it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def reachable_definitions(program: ir.Program, scope: Scope) -> list[ir.Primitive | ir.Skill]:
    """The root module's definitions and every definition they reach, in program order."""
    roots = [d.name for d in program.root_module.decls if isinstance(d, ir.Primitive | ir.Skill)]
    seen = reachable(roots, scope)
    return [d for d in scope.definitions.values() if d.name in seen]


Origins = list[tuple[etree._Element, ir.Origin]]
"""Each element and the IR node it was lowered from, for source maps (backends/source_map.py)."""


@dataclass
class _Context:
    scope: Scope
    locals: frozenset[str]
    leaves_used: set[str]
    origins: Origins | None = None


def emit_xml(
    program: ir.Program, scope: Scope, main: str | None, origins: Origins | None = None
) -> bytes:
    """The BehaviorTree.CPP v4 XML document for a checked program.

    ``origins``, when given, receives each element and the IR node it came from.
    """
    definitions = reachable_definitions(program, scope)
    root = etree.Element("root")
    root.set("BTCPP_format", "4")
    if main is not None:
        root.set("main_tree_to_execute", main)
    leaves_used: set[str] = set()
    for defn in definitions:
        root.append(lower_definition(defn, scope, leaves_used, origins))
    root.append(tree_nodes_model(definitions, leaves_used, scope))
    etree.indent(root, space="  ")
    body = etree.tostring(root, encoding="unicode")
    return ('<?xml version="1.0" encoding="UTF-8"?>\n' + body + "\n").encode("utf-8")


def lower_definition(
    defn: ir.Primitive | ir.Skill,
    scope: Scope,
    leaves_used: set[str],
    origins: Origins | None = None,
) -> etree._Element:
    """One ``<BehaviorTree>`` for a primitive, skill or task."""
    tree = etree.Element("BehaviorTree")
    tree.set("ID", defn.name)
    if defn.description:
        # BT.CPP keeps attributes of <BehaviorTree> other than ID as free metadata; Groot2 shows it.
        tree.set("_description", defn.description)
    local_names = {p.name for p in defn.params}
    if isinstance(defn, ir.Skill):
        local_names.update(_set_keys(defn.body))
    ctx = _Context(scope, frozenset(local_names), leaves_used, origins)
    if isinstance(defn, ir.Primitive):
        tree.append(lower_primitive(defn, ctx))
    else:
        tree.append(lower_body(defn.body, ctx))
    if origins is not None:
        origins.append((tree, defn.origin))
    return tree


def _set_keys(body: ir.Body) -> set[str]:
    return {s.key for s in ir.walk_body(body) if isinstance(s, ir.Set)}


def lower_primitive(prim: ir.Primitive, ctx: _Context) -> etree._Element:
    """NL2BT's primitive shape: Sequence[requires, Fallback[skip when, do]]."""
    if prim.do is None:
        raise LoweringError(f"primitive {prim.name} has no action")
    action = lower_call(prim.do, ctx)
    if ctx.origins is not None:
        ctx.origins.append((action, prim.do.origin))
    if prim.skip_when is not None:
        fallback = etree.Element(_FALLBACK)
        fallback.append(lower_cond(prim.skip_when, ctx))
        fallback.append(action)
        action = fallback
    if prim.requires is None:
        return action
    seq = etree.Element(_SEQUENCE)
    seq.append(lower_cond(prim.requires, ctx))
    seq.append(action)
    return seq


def lower_body(body: ir.Body, ctx: _Context) -> etree._Element:
    """A statement list: the statement itself when alone, else a Sequence."""
    if len(body) == 1:
        return lower_stmt(body[0], ctx)
    if not body:
        return etree.Element(_SUCCEED)
    seq = etree.Element(_SEQUENCE)
    for stmt in body:
        seq.append(lower_stmt(stmt, ctx))
    return seq


def lower_call(call: ir.Call, ctx: _Context) -> etree._Element:
    """A leaf element, or a SubTree with every port remapped explicitly."""
    target = ctx.scope.resolve_alias(call.name)
    callee = ctx.scope.callee(target)
    if callee is None:
        raise LoweringError(f"unresolved call {call.name}")
    if isinstance(callee, ir.LeafDecl):
        element = etree.Element(callee.name)
        ctx.leaves_used.add(callee.name)
    else:
        element = etree.Element("SubTree")
        element.set("ID", callee.name)
    for param, value in bind_arguments(call, callee.params):
        if (
            element.tag == "SubTree"
            and param.type.name == "Float"
            and isinstance(value, ir.Literal)
            and type(value.value) is int
        ):
            # BT.CPP stores a SubTree literal "2" as an int, which a double port then rejects.
            value = ir.Literal(float(value.value))
        element.set(param.name, value_text(value, ctx.locals))
    return element


def lower_cond(cond: ir.Cond, ctx: _Context) -> etree._Element:
    """A condition: leaf, Inverter (not), Sequence (and), Fallback (or), constants."""
    element = _lower_cond(cond, ctx)
    if ctx.origins is not None:
        ctx.origins.append((element, cond.origin))
    return element


def _lower_cond(cond: ir.Cond, ctx: _Context) -> etree._Element:
    if isinstance(cond, ir.Call):
        return lower_call(cond, ctx)
    if isinstance(cond, ir.Not | ir.And | ir.Or):
        element = etree.Element(_CONDITION_TAGS[type(cond)])
        operands = (cond.operand,) if isinstance(cond, ir.Not) else cond.operands
        for operand in operands:
            element.append(lower_cond(operand, ctx))
        return element
    if isinstance(cond, ir.Const):
        return etree.Element(_SUCCEED if cond.value else _FAIL)
    raise LoweringError(f"no lowering for condition {type(cond).__name__}")


Lowering = Callable[[ir.Stmt, _Context], etree._Element]
"""How one statement class becomes an element."""


def _with_ports(spec: NodeSpec, stmt: ir.Stmt, ctx: _Context) -> etree._Element:
    """The node's element with every port that carries a field of the statement (None: unset)."""
    element = etree.Element(spec.id)
    for port in spec.ports:
        if port.ir_field is None:
            continue
        value = getattr(stmt, port.ir_field)
        if isinstance(value, ir.Name | ir.Literal):
            element.set(port.name, value_text(value, ctx.locals))
        elif value is not None:
            element.set(port.name, str(value))
    return element


def _children(spec: NodeSpec) -> Lowering:
    def lower(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
        element = _with_ports(spec, stmt, ctx)
        for child in ir.body_of(stmt)[0]:
            element.append(lower_stmt(child, ctx))
        return element

    return lower


def _decorator(spec: NodeSpec) -> Lowering:
    def lower(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
        element = _with_ports(spec, stmt, ctx)
        element.append(lower_body(ir.body_of(stmt)[0], ctx))
        return element

    return lower


def _branching(spec: NodeSpec) -> Lowering:
    def lower(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
        assert isinstance(stmt, ir.If | ir.While)
        element = _with_ports(spec, stmt, ctx)
        element.append(lower_cond(stmt.cond, ctx))
        then = stmt.then if isinstance(stmt, ir.If) else stmt.body
        element.append(lower_body(then, ctx))
        if stmt.orelse is None:
            # No `else`: nothing to do when the condition is false, so the statement succeeds.
            # BT.CPP's two-child form would fail instead.
            element.append(etree.Element(_SUCCEED))
        elif not is_fail_else(stmt.orelse):
            element.append(lower_body(stmt.orelse, ctx))
        # `else { fail }` is BT.CPP's own two-child form: the condition's FAILURE is the result.
        return element

    return lower


def is_fail_else(orelse: ir.Body | None) -> bool:
    """Whether an ``else`` branch is exactly ``else { fail }`` (lowered to the two-child form)."""
    return orelse is not None and len(orelse) == 1 and isinstance(orelse[0], ir.Fail)


def _leaf(spec: NodeSpec) -> Lowering:
    return lambda stmt, ctx: _with_ports(spec, stmt, ctx)


def _lowering(spec: NodeSpec) -> Lowering:
    """The lowering of the statement ``spec.lowers_from`` names, chosen by the node's shape."""
    if spec.is_leaf:
        return _leaf(spec)
    if spec.category == "Decorator":
        return _decorator(spec)
    if spec.min_children == 2 and spec.max_children == 3:
        return _branching(spec)  # IfThenElse, WhileDoElse: condition, then, else
    return _children(spec)


def _lower_until(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
    """``until c max N {B}`` → Fallback[c, RetryUntilSuccessful(N)[Sequence[B…, c]]]."""
    assert isinstance(stmt, ir.Until)
    fallback = etree.Element(_FALLBACK)
    fallback.append(lower_cond(stmt.cond, ctx))
    retry = etree.SubElement(fallback, _RETRY.id)
    retry.set(_RETRY.ports[0].name, str(stmt.max if stmt.max is not None else -1))
    seq = etree.SubElement(retry, _SEQUENCE)
    for child in stmt.body:
        seq.append(lower_stmt(child, ctx))
    seq.append(lower_cond(stmt.cond, ctx))
    return fallback


def _lower_call_stmt(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
    assert isinstance(stmt, ir.Call)
    return lower_call(stmt, ctx)


def _lower_check(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
    assert isinstance(stmt, ir.Check)
    return lower_cond(stmt.cond, ctx)


STATEMENT_LOWERINGS: dict[type, Lowering] = {
    ir.Call: _lower_call_stmt,
    ir.Check: _lower_check,
    ir.Until: _lower_until,
    **{getattr(ir, name): _lowering(spec) for name, spec in LOWERED_FROM.items()},
}
"""One lowering per statement class, from the node table; a test checks that every IR
statement has one."""


def lower_stmt(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
    """Dispatch one statement to its lowering; an unknown node is a compiler bug."""
    lowering = STATEMENT_LOWERINGS.get(type(stmt))
    if lowering is None:
        raise LoweringError(f"no XML lowering for {type(stmt).__name__}")
    element = lowering(stmt, ctx)
    if ctx.origins is not None:
        ctx.origins.append((element, stmt.origin))
    return element


def tree_nodes_model(
    definitions: list[ir.Primitive | ir.Skill], leaves_used: set[str], scope: Scope
) -> etree._Element:
    """``<TreeNodesModel>``: every leaf used and every subtree, typed ports, sorted by kind and ID."""
    model = etree.Element("TreeNodesModel")
    leaves = sorted(
        (scope.leaves[name] for name in leaves_used),
        key=lambda leaf: (0 if leaf.kind == "action" else 1, leaf.name),
    )
    for leaf in leaves:
        entry = etree.SubElement(model, "Action" if leaf.kind == "action" else "Condition")
        entry.set("ID", leaf.name)
        if leaf.description:
            entry.set("_description", leaf.description)
        _ports(entry, leaf.params, scope)
    for defn in sorted(definitions, key=lambda d: d.name):
        entry = etree.SubElement(model, "SubTree")
        entry.set("ID", defn.name)
        _ports(entry, defn.params, scope)
    return model


def _ports(entry: etree._Element, params: tuple[ir.Param, ...], scope: Scope) -> None:
    for param in params:
        port = etree.SubElement(entry, "input_port")
        port.set("name", param.name)
        port.set("type", port_type(param.type.name))
        if param.default is not None:
            port.set("default", value_text(param.default, set()))
        port.text = port_description(param.type.name, scope)
