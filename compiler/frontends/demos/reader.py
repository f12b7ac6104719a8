"""Reading and checking a demonstration file: JSON Lines of (state, action) steps.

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

Other keys are kept (:attr:`Step.extra`).  Every call is parsed
(:mod:`.calls`) and put in canonical form (:mod:`.declarations`: required
parameters positional, parameters with defaults as keywords when they differ
from the default), so ``"move(forward, 0.02)"`` and ``"move(forward)"`` name
the same feature.  Calls the library declares are checked against their
declarations; other calls get declarations inferred from their arguments
(:attr:`Demonstrations.declarations`).  Problems are diagnostics
``file:line:col: error[E05x]`` — all of them, not just the first.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ... import ir
from ...diagnostics import (
    E_DEMO_CALL,
    E_DEMO_EMPTY,
    E_DEMO_FEATURES,
    E_DEMO_FIELD,
    E_DEMO_JSON,
    E_DEMO_ORDER,
    E_DEMO_RESERVED,
    E_DEMO_SHAPE,
    E_READ,
    DiagnosticSink,
    decode_utf8,
)
from ...typecheck import Scope
from .calls import CallSyntaxError, parse_call
from .data import RESERVED_LEAVES, Demonstrations, Feature, Step, Value
from .declarations import CallUse, Declarer

MAX_DEMO_BYTES = 1 << 30
"""Demonstration files larger than this are refused."""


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
    text = decode_utf8(data, shown, sink, kind="demo")
    if text is None:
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
    from ...api import check_text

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
    """Per-line checks, then whole-file checks (with :class:`~.declarations.Declarer`)."""

    def __init__(self, shown: str, sink: DiagnosticSink, scope: Scope | None) -> None:
        self.shown = shown
        self.sink = sink
        self.scope = scope
        self.uses: dict[str, list[CallUse]] = {}
        """Name → its distinct calls (first use of each text), for declaration inference."""
        self.parsed: dict[tuple[str, str], ir.Call | None] = {}
        """(text, role) → the parsed call, or None when it was reported bad (once)."""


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
        self.uses.setdefault(call.name, []).append(CallUse(call, role, origin))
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
        declarer = Declarer(self.shown, self.sink, self.scope, self.uses)
        params, decls = declarer.declare()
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
                done = declarer.canonical_of(key, "condition", call, params)
                if done is None:
                    continue
                text, canon = done
                if text not in features:
                    features[text] = Feature(text, canon, numeric[key])
                state[text] = step.state[key]
            action = None
            if action_call is not None:
                assert step.action is not None
                done = declarer.canonical_of(step.action, "action", action_call, params)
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
