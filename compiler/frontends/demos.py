"""Front end for demonstrations: JSON Lines of (state, action) steps → checked data.

One line is one step of one episode (``docs/demonstrations.md``,
``docs/demo.schema.json``)::

    {"episode": 0, "state": {"at(sim_card)": false, "pump_open()": false}, "action": "MoveTo(sim_card)"}

* ``episode`` — an integer (or string) naming the episode; the lines of an
  episode are its steps in file order (episodes may interleave);
* ``state`` — the features seen before acting: condition calls of the
  language mapped to ``true``/``false`` (numbers are allowed too);
* ``action`` — the call the teacher chose, e.g. ``"MoveTo(sim_card)"``; ``null``
  marks an episode's final state (the task is done; nothing more to do);
* ``library`` — optional: the skill library the calls belong to
  (``"assembly"``), imported by the learned file instead of redeclaring.

Other keys are kept (:attr:`Step.extra`).  Every call is parsed and put in
canonical form (required parameters positional, parameters with defaults as
keywords when they differ from the default), so ``"move(forward, 0.02)"`` and
``"move(forward)"`` name the same feature.  Calls the library declares are
checked against their declarations; other calls get declarations inferred
from their arguments (:attr:`Demonstrations.declarations`).  Problems are
diagnostics ``file:line:col: error[E05x]`` — all of them, not just the first.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import ir
from ..backends.skill_source import format_call
from ..diagnostics import (
    E_DEMO_CALL,
    E_DEMO_DECLARATION,
    E_DEMO_EMPTY,
    E_DEMO_FEATURES,
    E_DEMO_FIELD,
    E_DEMO_JSON,
    E_DEMO_ORDER,
    E_DEMO_RESERVED,
    E_DEMO_SHAPE,
    E_ENCODING,
    E_READ,
    DiagnosticSink,
    suggest,
)
from ..typecheck import RESERVED_PORTS, Scope

Value = bool | int | float
"""A feature value: a boolean predicate, or a number."""

HISTORY_CONDITION = "last_action_is"
"""The condition leaf that reads the action history (``last_action_is(k, action)``)."""
HISTORY_ACTION = "note_action"
"""The action leaf that appends to the action history (``note_action(action)``)."""
RESERVED_LEAVES = (HISTORY_CONDITION, HISTORY_ACTION)

MAX_DEMO_BYTES = 1 << 30
"""Demonstration files larger than this are refused."""


# --------------------------------------------------------------------------- calls


class CallSyntaxError(ValueError):
    """A call's text does not parse; ``offset`` is the 0-based character of the problem."""

    def __init__(self, message: str, offset: int) -> None:
        super().__init__(message)
        self.offset = offset


_TOKEN = re.compile(
    r"""\s*(?:
        (?P<name>[A-Za-z_][A-Za-z0-9_]*)
      | (?P<string>"(?:[^"\\\n]|\\["\\nt])*")
      | (?P<number>[+-]?(?:[0-9]+\.[0-9]*|\.[0-9]+|[0-9]+)(?:[eE][+-]?[0-9]+)?)
      | (?P<punct>[(),=])
    )""",
    re.VERBOSE,
)
_UNESCAPE = {"\\n": "\n", "\\t": "\t", '\\"': '"', "\\\\": "\\"}


def _tokens(text: str) -> list[tuple[str, str, int]]:
    out = []
    pos = 0
    while pos < len(text):
        if text[pos:].strip() == "":
            break
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            start = pos + (len(text[pos:]) - len(text[pos:].lstrip()))
            raise CallSyntaxError(f"unexpected character {text[start]!r}", start)
        kind = m.lastgroup or "punct"
        out.append((kind, m.group(kind), m.start(kind)))
        pos = m.end()
    return out


def parse_call(text: str) -> ir.Call:
    """Parse ``name(arg, key=value)`` (the language's call syntax) into an IR call.

    Values are names, strings, numbers, ``true`` and ``false``.  Raises
    :class:`CallSyntaxError` for anything else.
    """
    toks = _tokens(text)
    if not toks:
        raise CallSyntaxError("expected a call such as `at(sim_card)`, found nothing", 0)
    i = 0

    def peek(k: int = 0) -> tuple[str, str, int] | None:
        return toks[i + k] if i + k < len(toks) else None

    def where() -> int:
        tok = peek()
        return tok[2] if tok else len(text)

    kind, name, _ = toks[0]
    if kind != "name":
        raise CallSyntaxError("a call starts with a name", toks[0][2])
    i = 1
    tok = peek()
    if tok is None or tok[1] != "(":
        raise CallSyntaxError(f"expected `(` after `{name}` (write `{name}()` for no arguments)", where())
    i += 1
    args: list[ir.Arg] = []
    seen_keyword = False
    while True:
        tok = peek()
        if tok is None:
            raise CallSyntaxError("expected `)`", len(text))
        if tok[1] == ")" and tok[0] == "punct":
            i += 1
            break
        keyword = None
        nxt = peek(1)
        if tok[0] == "name" and nxt is not None and nxt[1] == "=" and nxt[0] == "punct":
            keyword = tok[1]
            i += 2
            tok = peek()
            if tok is None:
                raise CallSyntaxError("expected a value", len(text))
            seen_keyword = True
        elif seen_keyword:
            raise CallSyntaxError("a positional argument follows a keyword argument", tok[2])
        args.append(ir.Arg(_value(tok), keyword))
        i += 1
        tok = peek()
        if tok is None:
            raise CallSyntaxError("expected `,` or `)`", len(text))
        if tok[1] == "," and tok[0] == "punct":
            i += 1
        elif not (tok[1] == ")" and tok[0] == "punct"):
            raise CallSyntaxError(f"expected `,` or `)`, found `{tok[1]}`", tok[2])
    if i < len(toks):
        raise CallSyntaxError(f"unexpected `{toks[i][1]}` after the call", toks[i][2])
    return ir.Call(name, tuple(args))


def _value(tok: tuple[str, str, int]) -> ir.Value:
    kind, text, offset = tok
    if kind == "name":
        if text in ("true", "false"):
            return ir.Literal(text == "true")
        return ir.Name(text)
    if kind == "string":
        body = re.sub(r"\\[\\\"nt]", lambda m: _UNESCAPE[m.group()], text[1:-1])
        return ir.Literal(body)
    if kind == "number":
        if re.fullmatch(r"[+-]?[0-9]+", text):
            return ir.Literal(int(text))
        return ir.Literal(float(text))
    raise CallSyntaxError(f"expected a value, found `{text}`", offset)


# --------------------------------------------------------------------------- data


@dataclass(frozen=True, slots=True)
class Step:
    """One line: the state before acting and the action (None: the episode's final state)."""

    episode: int | str
    index: int
    """Position of the step in its episode, from 0."""
    state: dict[str, Value]
    """Canonical condition call text → value."""
    action: str | None
    """Canonical call text of the action, or None for a final state."""
    line: int
    extra: dict[str, Any] = field(default_factory=dict)
    """The line's other keys, as read."""


@dataclass(frozen=True, slots=True)
class Feature:
    """A state feature: a condition call, boolean or numeric."""

    text: str
    call: ir.Call
    numeric: bool


@dataclass
class Demonstrations:
    """A checked demonstration file."""

    path: str
    steps: list[Step]
    episodes: dict[int | str, list[Step]]
    features: dict[str, Feature]
    """Canonical text → feature, sorted by text."""
    actions: dict[str, ir.Call]
    """Canonical text → call, in order of first use."""
    imports: tuple[str, ...]
    """Libraries the calls come from (``--import`` or the ``library`` key)."""
    declarations: tuple[ir.Decl, ...]
    """Inferred declarations of the calls no library declares (symbols, then leaves)."""
    scope: Scope | None
    """The imported libraries' scope (None without imports)."""
    param_types: dict[str, tuple[ir.Param, ...]] = field(default_factory=dict)
    """Parameters of every leaf or definition a call names (library or inferred)."""

    @property
    def has_final_states(self) -> bool:
        """Whether some episode ends with an ``"action": null`` step."""
        return any(s.action is None for s in self.steps)


# --------------------------------------------------------------------------- reading


@dataclass
class _RawCall:
    call: ir.Call
    role: str  # "condition" or "action"
    origin: ir.Origin


def _col(raw: str, needle: Any) -> int:
    text = json.dumps(needle, ensure_ascii=False)
    found = raw.find(text)
    if found < 0:
        found = raw.find(json.dumps(needle))
    return found + 1 if found >= 0 else 1


def read_demos(
    path: Path, sink: DiagnosticSink, imports: Sequence[str] = (), shown: str | None = None
) -> Demonstrations | None:
    """Read and check a demonstration file; None after reporting errors to ``sink``."""
    shown = shown or str(path)
    try:
        size = path.stat().st_size
        if size > MAX_DEMO_BYTES:
            sink.add(E_READ, f"`{shown}` is larger than {MAX_DEMO_BYTES >> 20} MiB", ir.Origin(shown))
            return None
        data = path.read_bytes()
    except IsADirectoryError:
        sink.add(E_READ, f"`{shown}` is a directory, not a demonstration file", ir.Origin(shown))
        return None
    except OSError as err:
        sink.add(E_READ, f"cannot read `{shown}`: {err.strerror or err}", ir.Origin(shown))
        return None
    try:
        text = data.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError as err:
        line = data.count(b"\n", 0, err.start) + 1
        col = err.start - (data.rfind(b"\n", 0, err.start) + 1) + 1
        sink.add(
            E_ENCODING,
            f"byte 0x{data[err.start]:02x} at offset {err.start} is not valid UTF-8",
            ir.Origin(shown, line, col, line, col + 1, kind="demo"),
        )
        return None
    return read_demos_text(text, shown, sink, imports, base_dir=path.parent)


def read_demos_text(
    text: str,
    shown: str,
    sink: DiagnosticSink,
    imports: Sequence[str] = (),
    base_dir: Path | None = None,
) -> Demonstrations | None:
    """Check demonstration text (see :func:`read_demos`); imports resolve from ``base_dir``."""
    sink.sources[shown] = text
    errors_before = sum(1 for d in sink.diagnostics if d.is_error)
    rows: list[tuple[int, str, dict[str, Any]]] = []
    libraries: dict[str, ir.Origin] = {}
    for number, raw in enumerate(text.splitlines(), start=1):
        if not raw.strip():
            continue
        here = ir.Origin(shown, number, 1, number, 2, kind="demo")
        try:
            obj = json.loads(raw)
        except json.JSONDecodeError as err:
            sink.add(
                E_DEMO_JSON,
                f"not valid JSON: {err.msg}",
                ir.Origin(shown, number, err.colno, number, err.colno + 1, kind="demo"),
                hint='one step per line: {"episode": 0, "state": {...}, "action": "Call(args)"}',
            )
            continue
        if not isinstance(obj, dict):
            sink.add(E_DEMO_SHAPE, f"a step is a JSON object, not {type(obj).__name__}", here)
            continue
        missing = [k for k in ("episode", "state", "action") if k not in obj]
        if missing:
            sink.add(
                E_DEMO_SHAPE,
                f"the step lacks {', '.join(f'`{k}`' for k in missing)}",
                here,
                hint='a step is {"episode": N, "state": {"cond()": true, ...}, "action": "Call()"}',
            )
            continue
        lib = obj.get("library")
        if lib is not None:
            names = [lib] if isinstance(lib, str) else lib
            if not isinstance(names, list) or not all(isinstance(n, str) and n for n in names):
                sink.add(
                    E_DEMO_FIELD,
                    "`library` is a library name or a list of names",
                    _at(shown, number, raw, "library"),
                )
                continue
            for name in names:
                libraries.setdefault(name, _at(shown, number, raw, "library"))
        rows.append((number, raw, obj))
    chosen = tuple(imports) if imports else tuple(libraries)
    scope = _library_scope(chosen, shown, sink, base_dir, libraries)
    if scope is None and chosen:
        return None
    reader = _Reader(shown, sink, scope)
    steps = reader.steps(rows)
    if not rows and sum(1 for d in sink.diagnostics if d.is_error) == errors_before:
        sink.add(E_DEMO_EMPTY, "the file holds no demonstration steps", ir.Origin(shown))
        return None
    if sum(1 for d in sink.diagnostics if d.is_error) > errors_before:
        return None
    demos = reader.finish(steps, chosen)
    if sum(1 for d in sink.diagnostics if d.is_error) > errors_before:
        return None
    return demos


def _at(shown: str, number: int, raw: str, key: str) -> ir.Origin:
    col = _col(raw, key)
    return ir.Origin(shown, number, col, number, col + len(key) + 2, kind="demo")


def _library_scope(
    names: Sequence[str],
    shown: str,
    sink: DiagnosticSink,
    base_dir: Path | None,
    origins: dict[str, ir.Origin],
) -> Scope | None:
    if not names:
        return None
    from ..api import check_text

    source = "".join(f'import "{n}"\n' for n in names)
    result = check_text(source, shown=f"<imports of {shown}>", base_dir=base_dir)
    if not result.ok or result.scope is None:
        for d in result.sink.diagnostics:
            origin = d.origin
            if origin is not None and origin.source.startswith("<imports of"):
                name = names[origin.line - 1] if 0 < origin.line <= len(names) else ""
                origin = origins.get(name, ir.Origin(shown))
            sink.add(d.code, d.message, origin, d.hint, d.notes)
        for src, txt in result.sink.sources.items():
            sink.sources.setdefault(src, txt)
        return None
    return result.scope


class _Reader:
    """Per-line checks, then whole-file checks and declaration inference."""

    def __init__(self, shown: str, sink: DiagnosticSink, scope: Scope | None) -> None:
        self.shown = shown
        self.sink = sink
        self.scope = scope
        self.raw_calls: dict[str, list[_RawCall]] = {}
        """Name → its distinct calls (first use of each text), for declaration inference."""
        self.parsed: dict[tuple[str, str], ir.Call | None] = {}
        """(text, role) → the parsed call, or None when it was reported bad (once)."""
        self.canonical: dict[tuple[str, str], tuple[str, ir.Call] | None] = {}
        """(text, role) → (canonical text, canonical call)."""
        self.inferred: set[str] = set()
        """Names whose declarations were inferred (no library declares them)."""

    def origin(self, number: int, raw: str, needle: Any, extra: int = 0, width: int = 0) -> ir.Origin:
        col = _col(raw, needle) + extra
        end = col + (width or len(json.dumps(needle, ensure_ascii=False)))
        return ir.Origin(self.shown, number, col, number, end, kind="demo")

    def call(self, text: str, number: int, raw: str, role: str) -> ir.Call | None:
        key = (text, role)
        if key in self.parsed:
            return self.parsed[key]
        self.parsed[key] = None
        try:
            call = parse_call(text)
        except CallSyntaxError as err:
            self.sink.add(
                E_DEMO_CALL,
                f"`{text}` is not a call: {err}",
                self.origin(number, raw, text, extra=1 + err.offset, width=1),
                hint="write calls as in a .skill file: `at(sim_card)`, `Move(forward)`, `open_door()`",
            )
            return None
        if call.name in RESERVED_LEAVES:
            self.sink.add(
                E_DEMO_RESERVED,
                f"`{call.name}` is reserved for the action-history features that `skillc learn` adds",
                self.origin(number, raw, text),
                hint="leave history out of the state: the learner derives it from the actions",
            )
            return None
        origin = self.origin(number, raw, text)
        call = ir.Call(call.name, call.args, origin=origin)
        self.raw_calls.setdefault(call.name, []).append(_RawCall(call, role, origin))
        self.parsed[key] = call
        return call

    def steps(self, rows: list[tuple[int, str, dict[str, Any]]]) -> list[tuple[Step, dict[str, ir.Call], ir.Call | None]]:
        out = []
        index: dict[int | str, int] = {}
        finished: dict[int | str, int] = {}
        feature_kinds: dict[str, tuple[bool, int]] = {}
        first_keys: tuple[frozenset[str], int] | None = None
        for number, raw, obj in rows:
            episode = obj["episode"]
            if isinstance(episode, bool) or not isinstance(episode, int | str):
                self.sink.add(
                    E_DEMO_FIELD,
                    f"`episode` is an integer (or a string), not {json.dumps(episode)}",
                    self.origin(number, raw, "episode"),
                )
                continue
            state = obj["state"]
            if not isinstance(state, dict):
                self.sink.add(
                    E_DEMO_FIELD,
                    "`state` is an object mapping condition calls to true/false (or numbers)",
                    self.origin(number, raw, "state"),
                )
                continue
            action = obj["action"]
            if action is not None and not isinstance(action, str):
                self.sink.add(
                    E_DEMO_FIELD,
                    f"`action` is a call written as a string (or null at the end), not {json.dumps(action)}",
                    self.origin(number, raw, "action"),
                )
                continue
            ok = True
            calls: dict[str, ir.Call] = {}
            values: dict[str, Value] = {}
            for key, value in state.items():
                if isinstance(value, bool):
                    numeric = False
                elif isinstance(value, int | float) and math.isfinite(value):
                    numeric = True
                else:
                    self.sink.add(
                        E_DEMO_FIELD,
                        f"the value of `{key}` must be true, false or a finite number, not {json.dumps(value)}",
                        self.origin(number, raw, key),
                    )
                    ok = False
                    continue
                call = self.call(key, number, raw, "condition")
                if call is None:
                    ok = False
                    continue
                calls[key] = call
                values[key] = value
                seen = feature_kinds.get(key)
                if seen is None:
                    feature_kinds[key] = (numeric, number)
                elif seen[0] != numeric:
                    self.sink.add(
                        E_DEMO_FIELD,
                        f"`{key}` is {'a number' if numeric else 'a boolean'} here but "
                        f"{'a number' if seen[0] else 'a boolean'} on line {seen[1]}",
                        self.origin(number, raw, key),
                    )
                    ok = False
            keys = frozenset(state)
            if first_keys is None:
                first_keys = (keys, number)
            elif keys != first_keys[0]:
                lacking = sorted(first_keys[0] - keys)
                extra = sorted(keys - first_keys[0])
                parts = []
                if lacking:
                    parts.append("lacks " + ", ".join(f"`{k}`" for k in lacking[:5]))
                if extra:
                    parts.append("adds " + ", ".join(f"`{k}`" for k in extra[:5]))
                self.sink.add(
                    E_DEMO_FEATURES,
                    f"this state {' and '.join(parts)} compared with line {first_keys[1]}",
                    self.origin(number, raw, "state"),
                    hint="every step records the same features",
                )
                ok = False
            action_call = None
            if action is not None:
                action_call = self.call(action, number, raw, "action")
                ok = ok and action_call is not None
            if episode in finished:
                self.sink.add(
                    E_DEMO_ORDER,
                    f"episode {json.dumps(episode)} already ended on line {finished[episode]} (`\"action\": null`)",
                    self.origin(number, raw, "episode"),
                    hint="the final state (action null) is the last step of its episode",
                )
                ok = False
            if not ok:
                continue
            if action is None:
                finished[episode] = number
            extra_keys = {k: v for k, v in obj.items() if k not in ("episode", "state", "action")}
            step = Step(episode, index.get(episode, 0), values, action, number, extra_keys)
            index[episode] = index.get(episode, 0) + 1
            out.append((step, calls, action_call))
        return out

    # ---- whole file

    def finish(
        self, rows: list[tuple[Step, dict[str, ir.Call], ir.Call | None]], imports: tuple[str, ...]
    ) -> Demonstrations:
        params, decls = self.declare()
        features: dict[str, Feature] = {}
        actions: dict[str, ir.Call] = {}
        steps: list[Step] = []
        numeric = {}
        for step, calls, _action in rows:
            for key in calls:
                numeric[key] = not isinstance(step.state[key], bool)
        for step, calls, action_call in rows:
            state: dict[str, Value] = {}
            for key, call in calls.items():
                done = self.canonical_of(key, "condition", call, params)
                if done is None:
                    continue
                text, canon = done
                if text not in features:
                    features[text] = Feature(text, canon, numeric[key])
                state[text] = step.state[key]
            action = None
            if action_call is not None:
                assert step.action is not None
                done = self.canonical_of(step.action, "action", action_call, params)
                if done is None:
                    continue
                action, canon = done
                actions.setdefault(action, canon)
            steps.append(Step(step.episode, step.index, state, action, step.line, step.extra))
        episodes: dict[int | str, list[Step]] = {}
        for step in steps:
            episodes.setdefault(step.episode, []).append(step)
        return Demonstrations(
            path=self.shown,
            steps=steps,
            episodes=episodes,
            features=dict(sorted(features.items())),
            actions=actions,
            imports=imports,
            declarations=decls,
            scope=self.scope,
            param_types=params,
        )

    def declare(self) -> tuple[dict[str, tuple[ir.Param, ...]], tuple[ir.Decl, ...]]:
        """Parameters of every called name; inferred declarations for the unknown ones."""
        scope = self.scope
        params: dict[str, tuple[ir.Param, ...]] = {}
        symbols: dict[str, None] = {}
        leaves: list[ir.Decl] = []
        for name, uses in self.raw_calls.items():
            callee = scope.callee(name) if scope is not None else None
            roles = {u.role for u in uses}
            if callee is not None:
                is_condition = isinstance(callee, ir.LeafDecl) and callee.kind == "condition"
                for use in uses:
                    if (use.role == "condition") != is_condition:
                        what = "a condition" if is_condition else "an action"
                        self.sink.add(
                            E_DEMO_DECLARATION,
                            f"`{name}` is {what} of the library, so it cannot be "
                            + ("a state feature" if use.role == "condition" else "an action"),
                            use.origin,
                        )
                        break
                params[name] = callee.params
                continue
            if len(roles) > 1:
                self.sink.add(
                    E_DEMO_DECLARATION,
                    f"`{name}` is used both as a state feature and as an action",
                    uses[0].origin,
                )
                continue
            inferred = self.infer(name, uses, symbols)
            if inferred is None:
                continue
            params[name] = inferred
            self.inferred.add(name)
            kind: ir.LeafKind = "condition" if "condition" in roles else "action"
            leaves.append(
                ir.LeafDecl(kind, name, inferred, origin=ir.Origin(self.shown, kind="demo"))
            )
        decls: list[ir.Decl] = [ir.SymbolDecl("object", s) for s in sorted(symbols)]
        decls.extend(sorted(leaves, key=lambda d: (0 if d.kind == "condition" else 1, d.name)))  # type: ignore[union-attr]
        return params, tuple(decls)

    def infer(self, name: str, uses: list[_RawCall], symbols: dict[str, None]) -> tuple[ir.Param, ...] | None:
        first = uses[0]
        shape = [a.keyword for a in first.call.args]
        for use in uses[1:]:
            if [a.keyword for a in use.call.args] != shape:
                self.sink.add(
                    E_DEMO_DECLARATION,
                    f"`{format_call(use.call)}` passes other arguments than `{format_call(first.call)}`",
                    use.origin,
                    hint="every call of an undeclared leaf must pass the same arguments",
                )
                return None
        out = []
        for position, keyword in enumerate(shape):
            values = [use.call.args[position].value for use in uses]
            type_name = self.type_of(name, values, uses, symbols)
            if type_name is None:
                return None
            out.append(ir.Param(_param_name(keyword, position), ir.TypeRef(type_name)))
        return tuple(out)

    def type_of(
        self, name: str, values: list[ir.Value], uses: list[_RawCall], symbols: dict[str, None]
    ) -> str | None:
        kinds = set()
        for v in values:
            if isinstance(v, ir.Name):
                kinds.add(self.name_type(v.id))
            elif isinstance(v.value, bool):
                kinds.add("Bool")
            elif isinstance(v.value, int):
                kinds.add("Int")
            elif isinstance(v.value, float):
                kinds.add("Float")
            else:
                kinds.add("String")
        if kinds == {"Int", "Float"}:
            return "Float"
        if kinds <= {"Object", "Location"} and kinds:
            for v in values:
                if isinstance(v, ir.Name) and self.name_type(v.id) == "Object" and (
                    self.scope is None or v.id not in self.scope.symbols
                ):
                    symbols[v.id] = None
            return "Location" if "Location" in kinds else "Object"
        if len(kinds) == 1:
            return kinds.pop()
        self.sink.add(
            E_DEMO_DECLARATION,
            f"the arguments of `{name}` mix {', '.join(sorted(kinds))} at one position",
            uses[0].origin,
        )
        return None

    def name_type(self, ident: str) -> str:
        scope = self.scope
        if scope is not None:
            sym = scope.symbols.get(ident)
            if sym is not None:
                return "Location" if sym.kind == "location" else "Object"
            owners = [e.name for e in scope.enums.values() if ident in e.members]
            if len(owners) == 1:
                return owners[0]
        return "Object"

    def canonical_of(
        self, text: str, role: str, call: ir.Call, params: dict[str, tuple[ir.Param, ...]]
    ) -> tuple[str, ir.Call] | None:
        """The canonical (text, call) of a call's text, computed once per distinct text."""
        key = (text, role)
        if key not in self.canonical:
            canon = self.canonicalise(call, params)
            self.canonical[key] = None if canon is None else (format_call(canon), canon)
        return self.canonical[key]

    def canonicalise(self, call: ir.Call, params: dict[str, tuple[ir.Param, ...]]) -> ir.Call | None:
        """The call with required arguments positional and non-default optional ones by keyword."""
        decl_params = params.get(call.name)
        if decl_params is None:
            return None  # already reported while declaring
        bound: dict[str, ir.Value] = {}
        positional = [a for a in call.args if a.keyword is None]
        if len(positional) > len(decl_params):
            self.report(call, f"`{call.name}` takes {len(decl_params)} argument(s), {len(positional)} given")
            return None
        for param, arg in zip(decl_params, positional, strict=False):
            bound[param.name] = arg.value
        names = [p.name for p in decl_params]
        for arg in call.args:
            if arg.keyword is None:
                continue
            keyword = arg.keyword
            if keyword not in names and call.name in self.inferred:
                keyword = _param_name(keyword, 0)
            if keyword not in names:
                self.report(
                    call,
                    f"`{call.name}` has no parameter `{arg.keyword}`",
                    suggest(arg.keyword, names),
                )
                return None
            if keyword in bound:
                self.report(call, f"`{call.name}` gets `{arg.keyword}` twice")
                return None
            bound[keyword] = arg.value
        out_args: list[ir.Arg] = []
        for param in decl_params:
            value = bound.get(param.name)
            if value is None:
                if param.default is None:
                    self.report(call, f"`{call.name}` needs the argument `{param.name}`")
                    return None
                continue
            value = self.coerce(call, param, value)
            if value is None:
                return None
            if param.default is not None:
                default = self.coerce(call, param, param.default)
                if default is not None and _same(default, value):
                    continue
                out_args.append(ir.Arg(value, param.name))
            else:
                out_args.append(ir.Arg(value))
        return ir.Call(call.name, tuple(out_args), origin=call.origin)

    def coerce(self, call: ir.Call, param: ir.Param, value: ir.Value) -> ir.Value | None:
        t = param.type.name
        scope = self.scope
        if isinstance(value, ir.Name):
            if t in ("Object", "Location") or (scope is not None and t in scope.enums):
                if scope is not None and call.name in scope.callable_names():
                    known = set(scope.symbols) | {m for e in scope.enums.values() for m in e.members}
                    if value.id not in known:
                        self.report(
                            call,
                            f"`{value.id}` is not a symbol of the library",
                            suggest(value.id, known),
                        )
                        return None
                    if t in scope.enums and value.id not in scope.enums[t].members:
                        self.report(call, f"`{value.id}` is not a member of `{t}`")
                        return None
                return value
            self.report(call, f"`{param.name}` of `{call.name}` is {t}, not a name")
            return None
        v = value.value
        if t == "Float" and isinstance(v, int | float) and not isinstance(v, bool):
            return ir.Literal(float(v))
        if t == "Int" and isinstance(v, int) and not isinstance(v, bool):
            return value
        if t == "Bool" and isinstance(v, bool):
            return value
        if t == "String" and isinstance(v, str):
            return value
        self.report(call, f"`{param.name}` of `{call.name}` is {t}, not {json.dumps(v)}")
        return None

    def report(self, call: ir.Call, message: str, hint: str | None = None) -> None:
        self.sink.add(E_DEMO_DECLARATION, message, call.origin, hint)


def _param_name(keyword: str | None, position: int) -> str:
    """A parameter name for an inferred leaf: the keyword, unless BehaviorTree.CPP reserves it."""
    if keyword is None:
        return f"arg{position + 1}"
    if keyword in RESERVED_PORTS or keyword.startswith("_"):
        return f"{keyword.lstrip('_') or 'arg'}_value"
    return keyword


def _same(a: ir.Value, b: ir.Value) -> bool:
    if isinstance(a, ir.Name) or isinstance(b, ir.Name):
        return isinstance(a, ir.Name) and isinstance(b, ir.Name) and a.id == b.id
    return type(a.value) is type(b.value) and a.value == b.value


def canonical_text(name: str, params: Iterable[ir.Param], values: dict[str, ir.Value]) -> str:
    """The canonical call text for bound values (defaults left out, see :func:`read_demos`)."""
    args: list[ir.Arg] = []
    for param in params:
        value = values.get(param.name)
        if value is None:
            continue
        if param.default is not None:
            default = param.default
            if param.type.name == "Float" and isinstance(default, ir.Literal):
                default = ir.Literal(float(default.value))
            if _same(default, value):
                continue
            args.append(ir.Arg(value, param.name))
        else:
            args.append(ir.Arg(value))
    return format_call(ir.Call(name, tuple(args)))
