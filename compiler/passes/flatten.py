"""Pass ``flatten`` (-O1): splice nested blocks into a parent of the same kind.

BehaviorTree.CPP's ``Sequence`` resumes at its RUNNING child and, when it
completes, halts and resets all its children; an inner ``Sequence`` does the
same for its own children, so ``Sequence[a, Sequence[b, c], d]`` ticks,
resumes, halts and resets exactly the leaves ``Sequence[a, b, c, d]`` does,
in the same order.  The same holds for ``Fallback`` in ``Fallback``, and for
``ReactiveSequence`` in ``ReactiveSequence`` (and the reactive fallback):
both re-tick every child from the first each tick, and a RUNNING child halts
every other one, at whatever depth it sits.  Rules:

* in a sequence context (a body, ``sequence { … }``, decorator and branch
  bodies, ``until``): ``sequence { … }`` statements are spliced in, and
  ``check a and b`` becomes ``check a; check b`` when the list has other
  statements (one Sequence node fewer);
* in ``reactive { … }``: nested ``reactive`` blocks are spliced, and so are
  ``sequence`` blocks of checks (they complete in the tick they start);
  ``check a and b`` is split;
* in ``fallback { … }``: nested ``fallback`` blocks are spliced and
  ``check a or b`` is split; ``reactive fallback`` likewise;
* in conditions: ``and`` in ``and``, ``or`` in ``or``.

Nothing is spliced across ``memory sequence`` (it yields a tick after each
success, so nesting changes when ticks end) or ``parallel`` (thresholds
count children).
"""

from __future__ import annotations

import dataclasses

from .. import ir
from .rewrite import (
    Context,
    body_context,
    map_cond_operands,
    map_definitions,
    same_body,
    with_bodies,
    with_cond,
    with_skill_body,
)

_SPLICE: dict[Context, tuple[type, ...]] = {
    Context.SEQUENCE: (ir.Sequence,),
    Context.REACTIVE: (ir.ReactiveSequence,),
    Context.FALLBACK: (ir.Fallback,),
    Context.REACTIVE_FALLBACK: (ir.ReactiveFallback,),
}
"""Blocks spliced into a statement list of each context."""

_INSTANT_SPLICE: dict[Context, type] = {
    Context.REACTIVE: ir.Sequence,
    Context.REACTIVE_FALLBACK: ir.Fallback,
}
"""Plain blocks that a reactive list takes in when all their statements are instant."""

_SPLIT: dict[Context, type] = {
    Context.SEQUENCE: ir.And,
    Context.REACTIVE: ir.And,
    Context.FALLBACK: ir.Or,
    Context.REACTIVE_FALLBACK: ir.Or,
}
"""The connective of a ``check`` that a list of each context splits into several checks."""


def flatten(program: ir.Program) -> ir.Program:
    """Splice nested sequences, fallbacks and reactive blocks, and nested and/or."""
    return map_definitions(program, _definition)


def flatten_cond(cond: ir.Cond) -> ir.Cond:
    """``a and (b and c)`` → ``a and b and c`` (likewise ``or``); the same node if flat."""
    if isinstance(cond, ir.Not):
        operand = flatten_cond(cond.operand)
        return cond if operand is cond.operand else dataclasses.replace(cond, operand=operand)
    if isinstance(cond, ir.And | ir.Or):
        inner = map_cond_operands(cond, flatten_cond)
        assert isinstance(inner, ir.And | ir.Or)
        if not any(type(op) is type(cond) for op in inner.operands):
            return inner
        operands: list[ir.Cond] = []
        for op in inner.operands:
            if type(op) is type(cond):
                assert isinstance(op, ir.And | ir.Or)
                operands.extend(op.operands)
            else:
                operands.append(op)
        return dataclasses.replace(inner, operands=tuple(operands))
    return cond


def _definition(defn: ir.Primitive | ir.Skill) -> ir.Primitive | ir.Skill:
    if isinstance(defn, ir.Skill):
        return with_skill_body(defn, _body(defn.body, Context.SEQUENCE), "flatten")
    requires = flatten_cond(defn.requires) if defn.requires is not None else None
    skip = flatten_cond(defn.skip_when) if defn.skip_when is not None else None
    if requires is defn.requires and skip is defn.skip_when:
        return defn
    return dataclasses.replace(defn, requires=requires, skip_when=skip)


def is_instant(stmt: ir.Stmt) -> bool:
    """Syntactically sure to complete in the tick it starts, touching no action."""
    if isinstance(stmt, ir.Check | ir.Succeed | ir.Fail):
        return True
    if isinstance(stmt, ir.Sequence | ir.Fallback | ir.Invert | ir.ForceSuccess | ir.ForceFailure):
        return all(is_instant(s) for s in ir.body_of(stmt)[0])
    return False


def _body(body: ir.Body, context: Context) -> ir.Body:
    stmts = [_stmt(s) for s in body]
    splice = _SPLICE.get(context)
    if splice is None:
        return same_body(body, stmts)
    instant_kind = _INSTANT_SPLICE.get(context)
    spliced: list[ir.Stmt] = []
    for stmt in stmts:
        if isinstance(stmt, splice) or (
            instant_kind is not None and type(stmt) is instant_kind and is_instant(stmt)
        ):
            spliced.extend(ir.body_of(stmt)[0])
        else:
            spliced.append(stmt)
    connective = _SPLIT[context]
    if len(spliced) > 1 and any(
        isinstance(s, ir.Check) and type(s.cond) is connective for s in spliced
    ):
        split: list[ir.Stmt] = []
        for stmt in spliced:
            if isinstance(stmt, ir.Check) and type(stmt.cond) is connective:
                assert isinstance(stmt.cond, ir.And | ir.Or)
                split.extend(ir.Check(op, origin=stmt.origin) for op in stmt.cond.operands)
            else:
                split.append(stmt)
        spliced = split
    return same_body(body, spliced)


def _stmt(stmt: ir.Stmt) -> ir.Stmt:
    bodies = ir.body_of(stmt)
    if bodies:
        context = body_context(stmt)
        stmt = with_bodies(stmt, tuple(_body(b, context) for b in bodies))
    if isinstance(stmt, ir.Check | ir.If | ir.While | ir.Until):
        stmt = with_cond(stmt, flatten_cond(stmt.cond))
    return stmt
