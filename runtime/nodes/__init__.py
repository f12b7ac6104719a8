"""The node library: BehaviorTree.CPP v4 builtin nodes and the registry the loader uses.

``BUILTINS`` maps every supported builtin ID to a :class:`BuiltinSpec`: its
kind, its ports (type, default, whether required) and the number of children
it takes, plus a ``build`` function that makes the node from the loader's
already-resolved arguments.  ``UNSUPPORTED`` lists BT.CPP builtins that this
executor does not implement (scripting nodes, loops over queues), so that a
file using them gets a clear message.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..blackboard import Blackboard, Entry
from . import controls, decorators, leaves
from .base import Context, Node, Param

REQUIRED: Any = object()
"""Marker: the port has no default and must be set."""


@dataclass(frozen=True, slots=True)
class PortSpec:
    """A builtin node's port."""

    type: str | None  # BT.CPP type string; None = AnyTypeAllowed
    default: Any = REQUIRED  # a literal string, None (optional, no default) or REQUIRED
    direction: str = "input"


@dataclass(slots=True)
class BuildArgs:
    """What the loader hands a builtin's ``build`` function."""

    name: str
    path: str
    line: int
    children: list[Node]
    params: dict[str, Param]
    ctx: Context
    blackboard: Blackboard
    raw: dict[str, str] = field(default_factory=dict)  # the port attributes as written
    entries: dict[str, Entry] = field(default_factory=dict)  # {key} ports resolved


@dataclass(frozen=True, slots=True)
class BuiltinSpec:
    """A builtin node type."""

    id: str
    kind: str  # Control, Decorator, Action, Condition
    build: Callable[[BuildArgs], Node]
    ports: dict[str, PortSpec] = field(default_factory=dict)
    min_children: int = 0
    max_children: int | None = 0


def _control(cls: type[Any]) -> Callable[[BuildArgs], Node]:
    def build(a: BuildArgs) -> Node:
        node: Node = cls(a.name, a.path, a.children, a.line)
        return node

    return build


def _decorator(cls: type[Any]) -> Callable[[BuildArgs], Node]:
    def build(a: BuildArgs) -> Node:
        node: Node = cls(a.name, a.path, a.children[0], a.line)
        return node

    return build


def _leaf(cls: type[Any]) -> Callable[[BuildArgs], Node]:
    def build(a: BuildArgs) -> Node:
        node: Node = cls(a.name, a.path, a.line)
        return node

    return build


def _build_set_blackboard(a: BuildArgs) -> Node:
    raw = a.raw["value"]
    value_entry = a.entries.get("value")
    return leaves.SetBlackboard(
        a.name, a.path, a.blackboard, a.params["output_key"],
        None if value_entry is not None else raw, value_entry, a.line,
    )


def _build_switch(n: int) -> Callable[[BuildArgs], Node]:
    def build(a: BuildArgs) -> Node:
        cases = [a.params[f"case_{i}"] for i in range(1, n + 1)]
        return controls.Switch(a.name, a.path, a.children, a.params["variable"], cases, a.line)

    return build


_C = "Control"
_D = "Decorator"
_A = "Action"
_MANY = None

_SPECS: list[BuiltinSpec] = [
    BuiltinSpec("Sequence", _C, _control(controls.Sequence), min_children=1, max_children=_MANY),
    BuiltinSpec("AsyncSequence", _C, _control(controls.AsyncSequence), min_children=1,
                max_children=_MANY),
    BuiltinSpec("SequenceWithMemory", _C, _control(controls.SequenceWithMemory), min_children=1,
                max_children=_MANY),
    BuiltinSpec("Fallback", _C, _control(controls.Fallback), min_children=1, max_children=_MANY),
    BuiltinSpec("AsyncFallback", _C, _control(controls.AsyncFallback), min_children=1,
                max_children=_MANY),
    BuiltinSpec("ReactiveSequence", _C, _control(controls.ReactiveSequence), min_children=1,
                max_children=_MANY),
    BuiltinSpec("ReactiveFallback", _C, _control(controls.ReactiveFallback), min_children=1,
                max_children=_MANY),
    BuiltinSpec(
        "Parallel", _C,
        lambda a: controls.Parallel(a.name, a.path, a.children, a.params["success_count"],
                                    a.params["failure_count"], a.line),
        ports={"success_count": PortSpec("int", "-1"), "failure_count": PortSpec("int", "1")},
        min_children=1, max_children=_MANY,
    ),
    BuiltinSpec(
        "ParallelAll", _C,
        lambda a: controls.ParallelAll(a.name, a.path, a.children, a.params["max_failures"],
                                       a.line),
        ports={"max_failures": PortSpec("int", "1")}, min_children=1, max_children=_MANY,
    ),
    BuiltinSpec("IfThenElse", _C, _control(controls.IfThenElse), min_children=2, max_children=3),
    BuiltinSpec("WhileDoElse", _C, _control(controls.WhileDoElse), min_children=2,
                max_children=3),
    BuiltinSpec("Inverter", _D, _decorator(decorators.Inverter), min_children=1, max_children=1),
    BuiltinSpec("ForceSuccess", _D, _decorator(decorators.ForceSuccess), min_children=1,
                max_children=1),
    BuiltinSpec("ForceFailure", _D, _decorator(decorators.ForceFailure), min_children=1,
                max_children=1),
    BuiltinSpec("KeepRunningUntilFailure", _D, _decorator(decorators.KeepRunningUntilFailure),
                min_children=1, max_children=1),
    BuiltinSpec(
        "Repeat", _D,
        lambda a: decorators.Repeat(a.name, a.path, a.children[0], a.params["num_cycles"], a.line),
        ports={"num_cycles": PortSpec("int")}, min_children=1, max_children=1,
    ),
    BuiltinSpec(
        "RetryUntilSuccessful", _D,
        lambda a: decorators.RetryUntilSuccessful(a.name, a.path, a.children[0],
                                                  a.params["num_attempts"], a.line),
        ports={"num_attempts": PortSpec("int")}, min_children=1, max_children=1,
    ),
    BuiltinSpec(
        "Timeout", _D,
        lambda a: decorators.Timeout(a.name, a.path, a.children[0], a.params["msec"], a.ctx,
                                     a.line),
        ports={"msec": PortSpec("unsigned")}, min_children=1, max_children=1,
    ),
    BuiltinSpec(
        "Delay", _D,
        lambda a: decorators.Delay(a.name, a.path, a.children[0], a.params["delay_msec"], a.ctx,
                                   a.line),
        ports={"delay_msec": PortSpec("unsigned")}, min_children=1, max_children=1,
    ),
    BuiltinSpec(
        "RunOnce", _D,
        lambda a: decorators.RunOnce(a.name, a.path, a.children[0], a.params["then_skip"],
                                     a.line),
        ports={"then_skip": PortSpec("bool", "true")}, min_children=1, max_children=1,
    ),
    BuiltinSpec("AlwaysSuccess", _A, _leaf(leaves.AlwaysSuccess)),
    BuiltinSpec("AlwaysFailure", _A, _leaf(leaves.AlwaysFailure)),
    BuiltinSpec(
        "SetBlackboard", _A, _build_set_blackboard,
        ports={"value": PortSpec(None), "output_key": PortSpec(None, direction="inout")},
    ),
    BuiltinSpec(
        "UnsetBlackboard", _A,
        lambda a: leaves.UnsetBlackboard(a.name, a.path, a.blackboard, a.params["key"], a.line),
        ports={"key": PortSpec("std::string")},
    ),
    BuiltinSpec(
        "Sleep", _A,
        lambda a: leaves.Sleep(a.name, a.path, a.params["msec"], a.ctx, a.line),
        ports={"msec": PortSpec("unsigned")},
    ),
]
for _n in range(2, 7):
    _ports = {"variable": PortSpec("std::string", None)}
    _ports.update({f"case_{i}": PortSpec("std::string", None) for i in range(1, _n + 1)})
    _SPECS.append(BuiltinSpec(f"Switch{_n}", _C, _build_switch(_n), ports=_ports,
                              min_children=_n + 1, max_children=_n + 1))

BUILTINS: dict[str, BuiltinSpec] = {spec.id: spec for spec in _SPECS}
"""Every builtin node this executor implements, by BT.CPP registration ID."""

UNSUPPORTED: dict[str, str] = {
    "Script": "scripting is not supported",
    "ScriptCondition": "scripting is not supported",
    "Precondition": "scripting is not supported",
    "TryCatch": "not implemented",
    "LoopInt": "queue loops are not implemented",
    "LoopBool": "queue loops are not implemented",
    "LoopDouble": "queue loops are not implemented",
    "LoopString": "queue loops are not implemented",
    "SkipUnlessUpdated": "entry-update nodes are not implemented",
    "WaitValueUpdate": "entry-update nodes are not implemented",
    "WasEntryUpdated": "entry-update nodes are not implemented",
}
"""BT.CPP 4.10 builtins this executor rejects, with the reason."""

__all__ = ["BUILTINS", "REQUIRED", "UNSUPPORTED", "BuildArgs", "BuiltinSpec", "PortSpec"]
