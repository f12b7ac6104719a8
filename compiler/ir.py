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

import math
from dataclasses import dataclass, field
from typing import Literal as TypingLiteral

# --------------------------------------------------------------------------- origins


@dataclass(frozen=True, slots=True)
class Origin:
    """Where a node came from.

    ``kind`` is ``source`` for parsed `.skill` text (then line/col are 1-based and
    the end is exclusive), ``xml`` for an imported tree file, ``demo`` for a line
    of a demonstration file, ``dialogue`` for a teaching turn, ``llm`` for a JSON
    pointer into a model's answer (in ``detail``), ``generated`` for nodes that a
    pass or tool made up.
    """

    source: str
    line: int = 0
    col: int = 0
    end_line: int = 0
    end_col: int = 0
    kind: str = "source"
    detail: str = ""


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
class Check:
    """``check c``: succeed when the condition holds, fail otherwise."""

    cond: Cond
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Sequence:
    """``sequence { … }``: an explicit Sequence."""

    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class MemorySequence:
    """``memory sequence { … }``: SequenceWithMemory."""

    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Fallback:
    """``fallback { … }``: try each statement until one succeeds."""

    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class ReactiveSequence:
    """``reactive { … }``: re-check every statement on every tick."""

    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class ReactiveFallback:
    """``reactive fallback { … }``."""

    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Parallel:
    """``parallel(success=N, failure=M) { … }``; None leaves BT.CPP's default."""

    body: Body
    success: int | None = None
    failure: int | None = None
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class If:
    """``if c { … } else { … }`` (IfThenElse; the condition is not re-checked)."""

    cond: Cond
    then: Body
    orelse: Body | None = None
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class While:
    """``while c { … } else { … }`` (WhileDoElse: the condition is re-checked every tick)."""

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
class Retry:
    """``retry(N) { … }``: RetryUntilSuccessful; -1 retries forever."""

    attempts: int
    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Repeat:
    """``repeat(N) { … }``: Repeat; -1 repeats forever."""

    cycles: int
    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Timeout:
    """``timeout(ms) { … }``: fail when the body runs longer than ``ms``."""

    msec: int
    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class Invert:
    """``invert { … }``: Inverter over a statement list."""

    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class ForceSuccess:
    """``force success { … }``."""

    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class ForceFailure:
    """``force failure { … }``."""

    body: Body
    origin: Origin = _origin()


@dataclass(frozen=True, slots=True)
class KeepRunning:
    """``keep running { … }``: KeepRunningUntilFailure."""

    body: Body
    origin: Origin = _origin()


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


@dataclass(frozen=True, slots=True)
class LeafDecl:
    """A leaf a world implements: ``condition at(target: Location)``."""

    kind: LeafKind
    name: str
    params: tuple[Param, ...] = ()
    description: str | None = None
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


def body_of(stmt: Stmt) -> tuple[Body, ...]:
    """The statement lists directly inside a statement (then/else included)."""
    if isinstance(stmt, BLOCK_STATEMENTS):
        return (stmt.body,)
    if isinstance(stmt, If):
        return (stmt.then,) if stmt.orelse is None else (stmt.then, stmt.orelse)
    if isinstance(stmt, While):
        return (stmt.body,) if stmt.orelse is None else (stmt.body, stmt.orelse)
    if isinstance(stmt, Until):
        return (stmt.body,)
    return ()


def conditions_of(stmt: Stmt) -> tuple[Cond, ...]:
    """The condition expressions directly inside a statement."""
    if isinstance(stmt, Check):
        return (stmt.cond,)
    if isinstance(stmt, If | While | Until):
        return (stmt.cond,)
    return ()


def calls_in_cond(cond: Cond) -> list[Call]:
    """Every call inside a condition expression, left to right."""
    if isinstance(cond, Call):
        return [cond]
    if isinstance(cond, Not):
        return calls_in_cond(cond.operand)
    if isinstance(cond, And | Or):
        return [c for op in cond.operands for c in calls_in_cond(op)]
    return []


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
    if isinstance(defn, Primitive):
        calls: list[Call] = []
        for cond in (defn.requires, defn.skip_when):
            if cond is not None:
                calls.extend(calls_in_cond(cond))
        if defn.do is not None:
            calls.append(defn.do)
        return calls
    calls = []
    for stmt in walk_body(defn.body):
        if isinstance(stmt, Call):
            calls.append(stmt)
        for cond in conditions_of(stmt):
            calls.extend(calls_in_cond(cond))
    return calls
