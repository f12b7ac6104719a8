"""Recording demonstrations: a teacher picks primitives, the world runs them, lines are written.

One episode: make the world with the episode's seed; until the teacher says
it is done, read the state (every ground condition of the library, or the
features the teacher names), ask the teacher for the next call, write the
step, run the call to completion in the world (it is compiled against the
library and ticked by the executor, exactly as a learned skill would run
it); at the end write the final state with ``"action": null``.

The library's declarations come from the compiler (imported lazily: the
runtime itself never needs the IR).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import IO, Any, Protocol

from skillc.runtime.executor import run
from skillc.runtime.loader import Document, build_tree, parse_string
from skillc.runtime.status import Status
from skillc.runtime.worlds import make_world
from skillc.runtime.worlds.base import LeafSpec, World

DEFAULT_ACTION_TICKS = 5000
"""A primitive that is still running after this many ticks counts as failed."""


@dataclass(frozen=True, slots=True)
class GroundCall:
    """A call with every argument fixed: what a leaf needs to evaluate it."""

    text: str
    leaf: str
    ports: Mapping[str, str]
    """Port → BT.CPP type (for the leaf spec)."""
    inputs: Mapping[str, Any]
    """Port → value, defaults filled in."""


class Library:
    """A skill library's ground conditions and primitives (``assembly``, ``metaworld``)."""

    def __init__(self, name: str) -> None:
        from ....api import check_text

        self.name = name
        result = check_text(f'import "{name}"\n', shown=f"<library {name}>")
        if not result.ok or result.scope is None:
            raise ValueError(f"cannot load the library `{name}`:\n{result.render()}")
        self.scope = result.scope
        self._docs: dict[str, Document] = {}

    # ---- grounding
    def _values(self, type_name: str) -> list[str] | None:
        scope = self.scope
        if type_name == "Location":
            return sorted(scope.symbols)
        if type_name == "Object":
            return sorted(s for s, d in scope.symbols.items() if d.kind == "object")
        enum = scope.enums.get(type_name)
        if enum is not None:
            return list(enum.members)
        return None

    def _ground(self, names: Iterable[str], want: Callable[[Any], bool]) -> list[str]:
        import itertools

        out: list[str] = []
        for name in names:
            decl = self.scope.callee(name)
            if decl is None or not want(decl):
                continue
            choices: list[list[str]] = []
            ok = True
            for param in decl.params:
                if param.default is not None:
                    break
                values = self._values(param.type.name)
                if values is None:
                    ok = False
                    break
                choices.append(values)
            if not ok:
                continue
            for combo in itertools.product(*choices):
                out.append(f"{decl.name}({', '.join(combo)})")
        return out

    def conditions(self) -> list[str]:
        """Every condition leaf applied to every fitting symbol (e.g. ``at(sim_card)``), in order."""
        return self._ground(
            self.scope.leaves, lambda d: getattr(d, "kind", None) == "condition"
        )

    def primitives(self) -> list[str]:
        """Every primitive applied to every fitting symbol or enum member (e.g. ``Move(up)``)."""
        from .... import ir

        return self._ground(
            [n for n, d in self.scope.definitions.items() if isinstance(d, ir.Primitive)],
            lambda d: True,
        )

    def ground(self, text: str) -> GroundCall:
        """A condition or action call of the library with its inputs bound (defaults filled in)."""
        from .... import ir
        from ....backends.btcpp_xml import port_type
        from ....frontends.demos import parse_call

        call = parse_call(text)
        decl = self.scope.callee(call.name)
        if decl is None:
            raise ValueError(f"`{call.name}` is not declared by the library `{self.name}`")
        values: dict[str, ir.Value] = {}
        positional = [a for a in call.args if a.keyword is None]
        for param, arg in zip(decl.params, positional, strict=False):
            values[param.name] = arg.value
        for arg in call.args:
            if arg.keyword is not None:
                values[arg.keyword] = arg.value
        inputs: dict[str, Any] = {}
        ports: dict[str, str] = {}
        for param in decl.params:
            value = values.get(param.name, param.default)
            if value is None:
                raise ValueError(f"`{text}` lacks the argument `{param.name}`")
            inputs[param.name] = value.id if isinstance(value, ir.Name) else value.value
            if param.type.name == "Float":
                inputs[param.name] = float(inputs[param.name])
            ports[param.name] = port_type(param.type.name)
        return GroundCall(text, decl.name, ports, inputs)

    # ---- running
    def document(self, call: str) -> Document:
        """The compiled one-call task ``teach_step { call }`` (cached)."""
        doc = self._docs.get(call)
        if doc is None:
            from ....api import compile_text

            source = f'import "{self.name}"\n\ntask teach_step {{\n    {call}\n}}\n'
            result = compile_text(source, shown=f"<step {call}>")
            if not result.ok or result.xml is None:
                raise ValueError(f"`{call}` does not compile against `{self.name}`:\n{result.render()}")
            doc = parse_string(result.xml, source=f"<step {call}>")
            self._docs[call] = doc
        return doc

    def run(self, world: World, call: str, max_ticks: int = DEFAULT_ACTION_TICKS) -> Status:
        """Run one call in ``world`` until it completes; its final status (RUNNING: gave up)."""
        tree = build_tree(self.document(call), world)
        return run(tree, world, max_ticks).status


class StateProbe:
    """Evaluates a fixed list of condition calls on a world, through the world's own leaves."""

    def __init__(self, world: World, calls: Sequence[GroundCall]) -> None:
        self.calls = list(calls)
        self.leaves = [
            world.make_leaf(LeafSpec(c.leaf, "Condition", c.ports, f"probe/{c.text}")) for c in self.calls
        ]

    def state(self) -> dict[str, bool]:
        """Condition text → value now."""
        return {
            c.text: leaf.on_start(c.inputs) is Status.SUCCESS
            for c, leaf in zip(self.calls, self.leaves, strict=True)
        }


class Teacher(Protocol):
    """Chooses the next call of an episode from what it sees."""

    def reset(self, world: World, seed: int) -> None:
        """A new episode starts in ``world``."""

    def next_action(self, state: Mapping[str, bool], history: Sequence[tuple[str, Status]]) -> str | None:
        """The next call, or None when the task is done; ``history`` holds (call, result) so far."""


class Quit(Exception):
    """The teacher stops recording (the current episode is dropped)."""


@dataclass
class EpisodeRecord:
    """One recorded episode: its lines, and whether the goal held at the end."""

    episode: int
    seed: int
    lines: list[dict[str, Any]] = field(default_factory=list)
    goal: bool | None = None
    detail: str = ""


def record_episode(
    world: World,
    teacher: Teacher,
    library: Library,
    features: Sequence[str],
    *,
    episode: int,
    seed: int,
    meta: Mapping[str, Any],
    max_steps: int = 60,
    goal: str | None = None,
) -> EpisodeRecord:
    """Record one episode in a fresh ``world`` (see the module docstring)."""
    probe = StateProbe(world, [library.ground(f) for f in features])
    teacher.reset(world, seed)
    record = EpisodeRecord(episode, seed)
    history: list[tuple[str, Status]] = []
    step = 0
    while step <= max_steps:
        state = probe.state()
        action = teacher.next_action(state, history) if step < max_steps else None
        if action is not None:
            try:
                library.document(action)
            except ValueError as exc:
                say = getattr(teacher, "say", None)
                if say is None:
                    raise
                say(f"cannot run `{action}`: {exc}")
                continue
        line: dict[str, Any] = {"episode": episode, "step": step, "state": state, "action": action}
        line.update(meta)
        line["seed"] = seed
        if action is None:
            record.lines.append(line)
            break
        status = library.run(world, action)
        line["result"] = status.value
        record.lines.append(line)
        history.append((action, status))
        step += 1
    if goal is not None:
        report = world.check_goal(goal)
        record.goal, record.detail = report.success, report.detail
    return record


def write_lines(records: Iterable[EpisodeRecord], out: IO[str]) -> int:
    """Write the episodes' lines as JSON Lines; returns the number of lines."""
    n = 0
    for record in records:
        for line in record.lines:
            out.write(json.dumps(line, separators=(", ", ": ")) + "\n")
            n += 1
    return n


def make(world_name: str, seed: int, options: Mapping[str, Any]) -> World:
    """A fresh world (``make_world`` with options)."""
    return make_world(world_name, seed=seed, **dict(options))
