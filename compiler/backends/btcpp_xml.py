"""Back end: checked IR → BehaviorTree.CPP v4 XML (lxml).

Lowering, as DESIGN.md "Lowering to XML" fixes it:

* one ``<BehaviorTree ID>`` per skill, primitive and task that the file
  defines or reaches; ``main_tree_to_execute`` names the entry point;
* a call of a leaf is a compact element ``<move_to target="{des}"/>``; a call
  of a primitive, skill or task is ``<SubTree ID=… port="…"/>`` with every
  port remapped explicitly (defaults filled in);
* a parameter used inside a tree is the blackboard reference ``{param}``;
* a primitive is ``Sequence[requires, Fallback[skip when, do]]``;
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
from ..typecheck import Scope, reachable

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


@dataclass
class _Context:
    scope: Scope
    locals: frozenset[str]
    leaves_used: set[str]


def emit_xml(program: ir.Program, scope: Scope, main: str | None) -> bytes:
    """The BehaviorTree.CPP v4 XML document for a checked program."""
    definitions = reachable_definitions(program, scope)
    root = etree.Element("root")
    root.set("BTCPP_format", "4")
    if main is not None:
        root.set("main_tree_to_execute", main)
    leaves_used: set[str] = set()
    for defn in definitions:
        root.append(lower_definition(defn, scope, leaves_used))
    root.append(tree_nodes_model(definitions, leaves_used, scope))
    etree.indent(root, space="  ")
    body = etree.tostring(root, encoding="unicode")
    return ('<?xml version="1.0" encoding="UTF-8"?>\n' + body + "\n").encode("utf-8")


def lower_definition(
    defn: ir.Primitive | ir.Skill, scope: Scope, leaves_used: set[str]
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
    ctx = _Context(scope, frozenset(local_names), leaves_used)
    if isinstance(defn, ir.Primitive):
        tree.append(lower_primitive(defn, ctx))
    else:
        tree.append(lower_body(defn.body, ctx))
    return tree


def _set_keys(body: ir.Body) -> set[str]:
    return {s.key for s in ir.walk_body(body) if isinstance(s, ir.Set)}


def lower_primitive(prim: ir.Primitive, ctx: _Context) -> etree._Element:
    """NL2BT's primitive shape: Sequence[requires, Fallback[skip when, do]]."""
    if prim.do is None:
        raise LoweringError(f"primitive {prim.name} has no action")
    action = lower_call(prim.do, ctx)
    if prim.skip_when is not None:
        fallback = etree.Element("Fallback")
        fallback.append(lower_cond(prim.skip_when, ctx))
        fallback.append(action)
        action = fallback
    if prim.requires is None:
        return action
    seq = etree.Element("Sequence")
    seq.append(lower_cond(prim.requires, ctx))
    seq.append(action)
    return seq


def lower_body(body: ir.Body, ctx: _Context) -> etree._Element:
    """A statement list: the statement itself when alone, else a Sequence."""
    if len(body) == 1:
        return lower_stmt(body[0], ctx)
    seq = etree.Element("Sequence")
    if not body:
        seq.tag = "AlwaysSuccess"
        return seq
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


def bind_arguments(
    call: ir.Call, params: tuple[ir.Param, ...]
) -> list[tuple[ir.Param, ir.Value | None]]:
    """(parameter, value) pairs in parameter order, defaults filled in."""
    given: dict[str, ir.Value] = {}
    positional = [a for a in call.args if a.keyword is None]
    for param, arg in zip(params, positional, strict=False):
        given[param.name] = arg.value
    for arg in call.args:
        if arg.keyword is not None:
            given[arg.keyword] = arg.value
    return [(p, given.get(p.name, p.default)) for p in params]


def lower_cond(cond: ir.Cond, ctx: _Context) -> etree._Element:
    """A condition: leaf, Inverter (not), Sequence (and), Fallback (or), constants."""
    if isinstance(cond, ir.Call):
        return lower_call(cond, ctx)
    if isinstance(cond, ir.Not):
        element = etree.Element("Inverter")
        element.append(lower_cond(cond.operand, ctx))
        return element
    if isinstance(cond, ir.And | ir.Or):
        element = etree.Element("Sequence" if isinstance(cond, ir.And) else "Fallback")
        for operand in cond.operands:
            element.append(lower_cond(operand, ctx))
        return element
    if isinstance(cond, ir.Const):
        return etree.Element("AlwaysSuccess" if cond.value else "AlwaysFailure")
    raise LoweringError(f"no lowering for condition {type(cond).__name__}")


def _children(tag: str) -> Callable[[ir.Stmt, _Context], etree._Element]:
    def lower(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
        element = etree.Element(tag)
        for child in ir.body_of(stmt)[0]:
            element.append(lower_stmt(child, ctx))
        return element

    return lower


def _decorator(
    tag: str, port: str | None = None, attr: str = ""
) -> Callable[[ir.Stmt, _Context], etree._Element]:
    def lower(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
        element = etree.Element(tag)
        if port is not None:
            element.set(port, str(getattr(stmt, attr)))
        element.append(lower_body(ir.body_of(stmt)[0], ctx))
        return element

    return lower


def _lower_parallel(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
    assert isinstance(stmt, ir.Parallel)
    element = _children("Parallel")(stmt, ctx)
    if stmt.success is not None:
        element.set("success_count", str(stmt.success))
    if stmt.failure is not None:
        element.set("failure_count", str(stmt.failure))
    return element


def _lower_branching(tag: str) -> Callable[[ir.Stmt, _Context], etree._Element]:
    def lower(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
        assert isinstance(stmt, ir.If | ir.While)
        element = etree.Element(tag)
        element.append(lower_cond(stmt.cond, ctx))
        then = stmt.then if isinstance(stmt, ir.If) else stmt.body
        element.append(lower_body(then, ctx))
        if stmt.orelse is not None:
            element.append(lower_body(stmt.orelse, ctx))
        return element

    return lower


def _lower_until(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
    """``until c max N {B}`` → Fallback[c, RetryUntilSuccessful(N)[Sequence[B…, c]]]."""
    assert isinstance(stmt, ir.Until)
    fallback = etree.Element("Fallback")
    fallback.append(lower_cond(stmt.cond, ctx))
    retry = etree.SubElement(fallback, "RetryUntilSuccessful")
    retry.set("num_attempts", str(stmt.max if stmt.max is not None else -1))
    seq = etree.SubElement(retry, "Sequence")
    for child in stmt.body:
        seq.append(lower_stmt(child, ctx))
    seq.append(lower_cond(stmt.cond, ctx))
    return fallback


def _lower_set(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
    assert isinstance(stmt, ir.Set)
    element = etree.Element("SetBlackboard")
    element.set("output_key", stmt.key)
    element.set("value", value_text(stmt.value, ctx.locals))
    return element


def _lower_call_stmt(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
    assert isinstance(stmt, ir.Call)
    return lower_call(stmt, ctx)


def _lower_check(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
    assert isinstance(stmt, ir.Check)
    return lower_cond(stmt.cond, ctx)


def _constant(tag: str) -> Callable[[ir.Stmt, _Context], etree._Element]:
    return lambda stmt, ctx: etree.Element(tag)


STATEMENT_LOWERINGS: dict[type, Callable[[ir.Stmt, _Context], etree._Element]] = {
    ir.Call: _lower_call_stmt,
    ir.Check: _lower_check,
    ir.Sequence: _children("Sequence"),
    ir.MemorySequence: _children("SequenceWithMemory"),
    ir.Fallback: _children("Fallback"),
    ir.ReactiveSequence: _children("ReactiveSequence"),
    ir.ReactiveFallback: _children("ReactiveFallback"),
    ir.Parallel: _lower_parallel,
    ir.If: _lower_branching("IfThenElse"),
    ir.While: _lower_branching("WhileDoElse"),
    ir.Until: _lower_until,
    ir.Retry: _decorator("RetryUntilSuccessful", "num_attempts", "attempts"),
    ir.Repeat: _decorator("Repeat", "num_cycles", "cycles"),
    ir.Timeout: _decorator("Timeout", "msec", "msec"),
    ir.Invert: _decorator("Inverter"),
    ir.ForceSuccess: _decorator("ForceSuccess"),
    ir.ForceFailure: _decorator("ForceFailure"),
    ir.KeepRunning: _decorator("KeepRunningUntilFailure"),
    ir.Set: _lower_set,
    ir.Succeed: _constant("AlwaysSuccess"),
    ir.Fail: _constant("AlwaysFailure"),
}
"""One lowering per statement class; a test checks that every IR statement has one."""


def lower_stmt(stmt: ir.Stmt, ctx: _Context) -> etree._Element:
    """Dispatch one statement to its lowering; an unknown node is a compiler bug."""
    lowering = STATEMENT_LOWERINGS.get(type(stmt))
    if lowering is None:
        raise LoweringError(f"no XML lowering for {type(stmt).__name__}")
    return lowering(stmt, ctx)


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
