"""The typed intermediate skill language (IR).

Every front end — `.skill` source, demonstrations, teaching dialogues, LLM
plans, imported BehaviorTree.CPP XML — produces these nodes; every back end
consumes them.  Nodes are frozen slotted dataclasses with tuple children.
Each carries an :class:`Origin` saying where it came from; origins are left
out of equality and hashing, so structurally equal subtrees compare and hash
equal whatever produced them (deduplication becomes a dict lookup).

The canonical textual form of the IR is `.skill` source, printed by
:mod:`skillc.compiler.backends.skill_source`.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any, TypeVar
from typing import Literal as TypingLiteral

from .diagnostics import Origin as Origin  # the position type lives with the diagnostics

# --------------------------------------------------------------------------- origins

GENERATED = Origin("<generated>", kind="generated")


def _origin() -> Origin:
    return field(default=GENERATED, compare=False, hash=False, repr=False, kw_only=True)


# --------------------------------------------------------------------------- types

BUILTIN_TYPES = ("Object", "Location", "Bool", "Int", "Float", "String")


@dataclass(frozen=True, slots=True)
class TypeRef:
    """A type named in source: a built-in type or a declared enum."""

    name: str
    origin: Origin = _origin()


# --------------------------------------------------------------------------- values


@dataclass(frozen=True, slots=True)
class Name:
    """A bare name used as a value: a parameter, a world symbol or an enum member."""

    id: str
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Literal:
    """A literal value: ``true``, ``3``, ``0.02``, ``"text"``.

    Two literals are equal only when their values have the same Python type
    (and, for floats, the same sign): Python's ``1 == True == 1.0`` (and
    ``0.0 == -0.0``) would make ``f(1)``, ``f(true)`` and ``f(1.0)`` equal IR,
    but they are different XML texts, and a ``double`` SubTree port rejects
    the int.  The hash follows the same rule.
    """

    value: bool | int | float | str
    origin: Origin = _origin()

    def _key(self) -> tuple[type, bool | int | float | str, float]:
        value = self.value
        sign = math.copysign(1.0, value) if type(value) is float else 1.0
        return (type(value), value, sign)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Literal) or other.__class__ is not self.__class__:
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())


Value = Name | Literal


@dataclass(frozen=True, slots=True)
class Arg:
    """One argument of a call; ``keyword`` is None for a positional argument."""

    value: Value
    keyword: str | None = None
    origin: Origin = _origin()


# --------------------------------------------------------------------------- conditions


@dataclass(frozen=True, slots=True)
class Call:
    """A call of a leaf, primitive, skill, task or alias: ``MoveTo(des)``.

    As a statement it runs the callee; inside a condition it must name a
    condition leaf.
    """

    name: str
    args: tuple[Arg, ...] = ()
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Not:
    """Logical negation of a condition (lowers to Inverter)."""

    operand: Cond
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class And:
    """Conjunction of two or more conditions (lowers to Sequence)."""

    operands: tuple[Cond, ...]
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Or:
    """Disjunction of two or more conditions (lowers to Fallback)."""

    operands: tuple[Cond, ...]
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Const:
    """The constant condition ``true`` or ``false``."""

    value: bool
    origin: Origin = _origin()


Cond = Call | Not | And | Or | Const

# --------------------------------------------------------------------------- statements

Body = tuple["Stmt", ...]
"""A statement list; it runs as a Sequence."""


@dataclass(frozen=True, slots=True)
class _Block:
    """A statement whose only child is one statement list: a control or a decorator."""

    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Check:
    """``check c``: succeed when the condition holds, fail otherwise."""

    cond: Cond
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Sequence(_Block):
    """``sequence { … }``: an explicit Sequence."""


@dataclass(frozen=True, slots=True)
class MemorySequence(_Block):
    """``memory sequence { … }``: SequenceWithMemory."""


@dataclass(frozen=True, slots=True)
class Fallback(_Block):
    """``fallback { … }``: try each statement until one succeeds."""


@dataclass(frozen=True, slots=True)
class ReactiveSequence(_Block):
    """``reactive { … }``: re-check every statement on every tick."""


@dataclass(frozen=True, slots=True)
class ReactiveFallback(_Block):
    """``reactive fallback { … }``."""


@dataclass(frozen=True, slots=True)
class Parallel:
    """``parallel(success=N, failure=M) { … }``; None leaves BT.CPP's default."""

    body: Body
    success: int | None = None
    failure: int | None = None
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class If:
    """``if c { … } else { … }`` (IfThenElse; the condition is not re-checked).

    ``orelse`` None: no ``else``, the statement succeeds when ``c`` is false.
    """

    cond: Cond
    then: Body
    orelse: Body | None = None
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class While:
    """``while c { … } else { … }`` (WhileDoElse: the condition is re-checked every tick).

    ``orelse`` None: no ``else``, the statement succeeds when ``c`` is false.
    """

    cond: Cond
    body: Body
    orelse: Body | None = None
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Until:
    """``until c [max N] { … }``: run the body while c is false, at most N times."""

    cond: Cond
    body: Body
    max: int | None = None
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class ForceSuccess(_Block):
    """``force success { … }``."""


@dataclass(frozen=True, slots=True)
class Retry:
    """``retry(N) { … }``: RetryUntilSuccessful; -1 retries forever."""

    attempts: int
    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Timeout:
    """``timeout(ms) { … }``: fail when the body runs longer than ``ms``."""

    msec: int
    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Repeat:
    """``repeat(N) { … }``: Repeat; -1 repeats forever."""

    cycles: int
    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Invert(_Block):
    """``invert { … }``: Inverter over a statement list."""


@dataclass(frozen=True, slots=True)
class ForceFailure(_Block):
    """``force failure { … }``."""


@dataclass(frozen=True, slots=True)
class KeepRunning(_Block):
    """``keep running { … }``: KeepRunningUntilFailure."""


@dataclass(frozen=True, slots=True)
class Set:
    """``set key = value``: SetBlackboard; ``key`` becomes a local variable."""

    key: str
    value: Value
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Succeed:
    """``succeed``: AlwaysSuccess."""

    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Fail:
    """``fail``: AlwaysFailure."""

    origin: Origin = _origin()


Stmt = (
    Call
    | Check
    | Sequence
    | MemorySequence
    | Fallback
    | ReactiveSequence
    | ReactiveFallback
    | Parallel
    | If
    | While
    | Until
    | Retry
    | Repeat
    | Timeout
    | Invert
    | ForceSuccess
    | ForceFailure
    | KeepRunning
    | Set
    | Succeed
    | Fail
)

BLOCK_STATEMENTS = (
    Sequence,
    MemorySequence,
    Fallback,
    ReactiveSequence,
    ReactiveFallback,
    Parallel,
    Retry,
    Repeat,
    Timeout,
    Invert,
    ForceSuccess,
    ForceFailure,
    KeepRunning,
)
"""Statements whose only children are one ``body``."""

# --------------------------------------------------------------------------- declarations


@dataclass(frozen=True, slots=True)
class Param:
    """A typed parameter with an optional default."""

    name: str
    type: TypeRef
    default: Value | None = None
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Import:
    """``import "name"``."""

    path: str
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class EnumDecl:
    """``enum Name { a, b }``."""

    name: str
    members: tuple[str, ...]
    origin: Origin = _origin()


SymbolKind = TypingLiteral["object", "location"]


@dataclass(frozen=True, slots=True)
class SymbolDecl:
    """A world symbol: ``object sim_card`` or ``location platform``."""

    kind: SymbolKind
    name: str
    origin: Origin = _origin()


LeafKind = TypingLiteral["condition", "action"]

WILDCARD = "*"
"""The argument of an effect atom that stands for every value: ``clears at(*)``."""


@dataclass(frozen=True, slots=True)
class Effect:
    """One effect of a leaf action (docs/effects.md); compile-time only, never lowered.

    ``value`` True: ``ensures atom``; False: ``ensures not atom``; None: ``clears atom``
    (afterwards nothing is known of it).  Arguments are the action's parameters, world
    symbols, enum members, literals, or :data:`WILDCARD` (a ``Name``).
    """

    atom: Call
    value: bool | None
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class LeafDecl:
    """A leaf a world implements: ``condition at(target: Location)``.

    An action may carry a contract: ``requires`` (what must hold when a plan calls it)
    and ``effects`` (what holds after it succeeds); see docs/effects.md.
    """

    kind: LeafKind
    name: str
    params: tuple[Param, ...] = ()
    description: str | None = None
    requires: Cond | None = None
    effects: tuple[Effect, ...] = ()
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Primitive:
    """NL2BT's primitive skill: execution condition, skip condition, action."""

    name: str
    params: tuple[Param, ...] = ()
    requires: Cond | None = None
    skip_when: Cond | None = None
    do: Call | None = None
    description: str | None = None
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Skill:
    """A skill (reusable, with parameters) or a task (an entry point)."""

    name: str
    params: tuple[Param, ...]
    body: Body
    description: str | None = None
    is_task: bool = False
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Alias:
    """``alias grab = pick``: ``grab`` is another name for ``pick``."""

    name: str
    target: str
    origin: Origin = _origin()


Decl = Import | EnumDecl | SymbolDecl | LeafDecl | Primitive | Skill | Alias
Definition = Primitive | Skill
"""Declarations that lower to a BehaviorTree."""


@dataclass(frozen=True, slots=True)
class Module:
    """The declarations of one file (or one front end's output), in order."""

    path: str
    decls: tuple[Decl, ...]
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Program:
    """A root module and every module it imports, dependencies first."""

    modules: tuple[Module, ...]
    root: str
    origin: Origin = _origin()

    @property
    def root_module(self) -> Module:
        """The module that was compiled (the last one)."""
        for module in self.modules:
            if module.path == self.root:
                return module
        raise KeyError(self.root)

    def decls(self) -> tuple[Decl, ...]:
        """Every declaration of every module, dependencies first."""
        return tuple(d for m in self.modules for d in m.decls)


# --------------------------------------------------------------------------- traversal
#
# Generic, as sqlglot's ``Expression.walk``/``transform``: which fields of a class hold
# nodes is read once from its annotations, so a new IR class needs no traversal code.

Node = TypeRef | Value | Arg | Cond | Stmt | Param | Effect | Decl | Module | Program
"""Any IR node.  An :class:`Origin` is not one: it says where a node came from."""

N = TypeVar("N", bound=Node)

VALUE_HOLDERS = (Call, Param)
"""The nodes below which there are only values (arguments, types, defaults): a traversal
that cares for statements, conditions and calls can leave them ``opaque``."""

_FieldKind = TypingLiteral["body", "cond", "node"]


@dataclass(frozen=True, slots=True)
class _ChildField:
    """A field of an IR class that holds nodes."""

    name: str
    many: bool
    """A tuple of nodes (else one node, or None)."""
    kind: _FieldKind
    """``body``: a statement list; ``cond``: one condition; ``node``: anything else."""


@dataclass(frozen=True, slots=True)
class _Shape:
    """The node-holding fields of one class, in declaration order."""

    children: tuple[_ChildField, ...]
    bodies: tuple[str, ...]
    conds: tuple[str, ...]


def _is_node_class(hint: object) -> bool:
    return (
        isinstance(hint, type)
        and dataclasses.is_dataclass(hint)
        and hint.__module__ == __name__
        and hint is not Origin
    )


def _members(hint: object) -> list[object]:
    """The members of a union annotation (the annotation itself when it is not one)."""
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        return [m for arg in typing.get_args(hint) for m in _members(arg)]
    return [hint]


def _child_field(name: str, hint: object) -> _ChildField | None:
    """What a field annotated ``hint`` holds: None when no node can be in it."""
    single: set[object] = set()
    many: set[object] = set()
    for member in _members(hint):
        args = typing.get_args(member)
        if typing.get_origin(member) is tuple and len(args) == 2 and args[1] is Ellipsis:
            many.update(m for m in _members(args[0]) if _is_node_class(m))
        elif _is_node_class(member):
            single.add(member)
    if single and many:
        raise TypeError(f"IR field `{name}` holds a node or a tuple of nodes: traversal needs one")
    if many:
        return _ChildField(name, True, "body" if many == set(typing.get_args(Stmt)) else "node")
    if single:
        return _ChildField(name, False, "cond" if single == set(typing.get_args(Cond)) else "node")
    return None


def _read_shape(cls: type) -> _Shape:
    """The node-holding fields of ``cls`` (none for a class that is not an IR node)."""
    fields: list[_ChildField] = []
    if _is_node_class(cls):
        hints = typing.get_type_hints(cls)
        for f in dataclasses.fields(cls):
            child = _child_field(f.name, hints[f.name]) if f.compare else None
            if child is not None:
                fields.append(child)
    conds = tuple(f.name for f in fields if f.kind == "cond")
    return _Shape(
        tuple(fields),
        tuple(f.name for f in fields if f.kind == "body"),
        # the operand of `not` is a condition too, but not one that a statement tests
        () if cls in typing.get_args(Cond) else conds,
    )


class _Shapes(dict[type, _Shape]):
    """Shapes by class, each read on first use."""

    def __missing__(self, cls: type) -> _Shape:
        shape = self[cls] = _read_shape(cls)
        return shape


_SHAPES = _Shapes()


def children(node: Node) -> list[Node]:
    """The nodes directly inside ``node``, in field order (tuples item by item)."""
    out: list[Node] = []
    for f in _SHAPES[type(node)].children:
        value = getattr(node, f.name)
        if value is None:
            continue
        if f.many:
            out.extend(value)
        else:
            out.append(value)
    return out


def walk(node: Node, *, opaque: tuple[type, ...] = ()) -> Iterator[Node]:
    """``node`` and every node inside it, depth first, pre-order: statements, conditions, values.

    Nodes of the ``opaque`` classes are visited but not entered (say ``Call``, to
    skip arguments).  Iterative, since bodies may be deep.  A subtree that stands
    in two places (the same object twice) is visited at each place.
    """
    stack: list[Node] = [node]
    while stack:
        current = stack.pop()
        yield current
        if not isinstance(current, opaque):
            inner = children(current)
            inner.reverse()
            stack.extend(inner)


def rebuild(node: N, **changes: object) -> N:
    """``node`` with some fields replaced, or ``node`` itself when nothing changes.

    A change counts when the new value is not the current one by identity; a tuple
    field given the very same items (as a tuple or a list) keeps its tuple, and a list
    becomes a tuple.  Passes rely on this: they detect their fixpoint with ``is``.
    """
    real: dict[str, Any] = {}  # checked by the dataclass's own __init__
    for name, value in changes.items():
        current = getattr(node, name)
        if value is current:
            continue
        if isinstance(value, list):
            value = tuple(value)
        if (
            isinstance(value, tuple)
            and isinstance(current, tuple)
            and len(value) == len(current)
            and all(a is b for a, b in zip(value, current, strict=True))
        ):
            continue
        real[name] = value
    return dataclasses.replace(node, **real) if real else node


def map_children(node: N, fn: Callable[[Node], Node]) -> N:
    """``node`` with ``fn`` applied to each node directly inside it (one level, identity kept)."""
    changes: dict[str, Any] | None = None
    for f in _SHAPES[type(node)].children:
        value = getattr(node, f.name)
        if value is None:
            continue
        if f.many:
            items: list[Node] | None = None
            for i, item in enumerate(value):  # a loop, not a comprehension: one frame less
                new = fn(item)
                if items is not None:
                    items.append(new)
                elif new is not item:
                    items = [*value[:i], new]
            if items is None:
                continue
            value = tuple(items)
        else:
            new = fn(value)
            if new is value:
                continue
            value = new
        if changes is None:
            changes = {}
        changes[f.name] = value
    return node if changes is None else dataclasses.replace(node, **changes)


def transform(
    node: Node, fn: Callable[[Node], Node], *, opaque: tuple[type, ...] = ()
) -> Node:
    """Rebuild ``node`` bottom-up: ``fn`` gets each node with its children already transformed.

    ``fn`` returns the node's replacement (the node itself to keep it).  A subtree in
    which ``fn`` replaced nothing is returned as the very same object, so a caller can
    test ``transform(x, fn) is x`` for a fixpoint.  Nodes of the ``opaque`` classes
    go to ``fn`` as they are, their insides not visited (a pass that rewrites statements
    and conditions passes ``(Call, Param)``: arguments and parameters are most nodes).
    """

    def visit(current: Node) -> Node:
        if isinstance(current, opaque):
            return fn(current)
        return fn(map_children(current, visit))

    return visit(node)


def body_fields(node: Node) -> tuple[str, ...]:
    """Names of the statement-list fields of ``node``'s class (``then``, ``orelse``, ``body``)."""
    return _SHAPES[type(node)].bodies


def body_of(node: Node) -> tuple[Body, ...]:
    """The statement lists directly inside a node (then/else included, absent else left out)."""
    names = _SHAPES[type(node)].bodies
    if not names:
        return ()
    if len(names) == 1:
        body = getattr(node, names[0])
        return () if body is None else (body,)
    return tuple(body for name in names if (body := getattr(node, name)) is not None)


def map_bodies(node: N, fn: Callable[[Body], Body | list[Stmt]]) -> N:
    """``node`` with ``fn`` applied to each statement list directly inside it (identity kept)."""
    names = _SHAPES[type(node)].bodies
    if not names:
        return node
    return rebuild(node, **{n: fn(body) for n in names if (body := getattr(node, n)) is not None})


def conditions_of(node: Node) -> tuple[Cond, ...]:
    """The conditions a statement or primitive tests (``check``, ``if``, ``requires``, …)."""
    names = _SHAPES[type(node)].conds
    return tuple(cond for name in names if (cond := getattr(node, name)) is not None)


def map_conditions(node: N, fn: Callable[[Cond], Cond]) -> N:
    """``node`` with ``fn`` applied to each condition it tests (:func:`conditions_of`)."""
    names = _SHAPES[type(node)].conds
    if not names:
        return node
    return rebuild(node, **{n: fn(cond) for n in names if (cond := getattr(node, n)) is not None})


def calls_in_cond(cond: Cond) -> list[Call]:
    """Every call inside a condition expression, left to right."""
    return [node for node in walk(cond, opaque=(Call,)) if isinstance(node, Call)]


def walk_body(body: Body) -> list[Stmt]:
    """Every statement in a body, depth first, pre-order (iterative: bodies may be deep)."""
    out: list[Stmt] = []
    stack: list[Stmt] = list(reversed(body))
    while stack:
        stmt = stack.pop()
        out.append(stmt)
        for inner in reversed(body_of(stmt)):
            stack.extend(reversed(inner))
    return out


def calls_of(defn: Definition) -> list[Call]:
    """Every call a primitive or skill makes, conditions included, in source order."""
    return [node for node in walk(defn, opaque=VALUE_HOLDERS) if isinstance(node, Call)]
