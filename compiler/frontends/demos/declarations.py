"""Naming and typing the calls of a demonstration file.

The reader collects every distinct call (:class:`CallUse`); :class:`Declarer`
then

* finds each called name's parameters: from the imported library's
  declaration, or inferred from the arguments when no library declares it
  (symbols are ``Object``/``Location``, enum members their enum, literals
  ``Bool``/``Int``/``Float``/``String``; every call of such a leaf must pass
  the same arguments);
* puts each call in canonical form — required parameters positional,
  parameters with defaults as keywords only when they differ from the
  default — so that ``move(forward, 0.02)`` and ``move(forward)`` are one
  feature when 0.02 is the default (:func:`canonical_text` does the same for
  bound values).

Problems are ``E_DEMO_DECLARATION`` diagnostics.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import dataclass

from ... import ir
from ...backends.skill_source import format_call
from ...diagnostics import E_DEMO_DECLARATION, DiagnosticSink, suggest
from ...typecheck import RESERVED_PORTS, Scope


@dataclass
class CallUse:
    """One distinct call of a demonstration file, where it is first written."""

    call: ir.Call
    role: str
    """``"condition"`` (a state key) or ``"action"``."""
    origin: ir.Origin


class Declarer:
    """Parameters and inferred declarations of the called names; canonical calls."""

    def __init__(
        self, shown: str, sink: DiagnosticSink, scope: Scope | None, uses: dict[str, list[CallUse]]
    ) -> None:
        self.shown = shown
        self.sink = sink
        self.scope = scope
        self.uses = uses
        """Name → its distinct calls (first use of each text)."""
        self.canonical: dict[tuple[str, str], tuple[str, ir.Call] | None] = {}
        """(text, role) → (canonical text, canonical call)."""
        self.inferred: set[str] = set()
        """Names whose declarations were inferred (no library declares them)."""

    def declare(self) -> tuple[dict[str, tuple[ir.Param, ...]], tuple[ir.Decl, ...]]:
        """Parameters of every called name; inferred declarations for the unknown ones."""
        scope = self.scope
        params: dict[str, tuple[ir.Param, ...]] = {}
        symbols: dict[str, None] = {}
        leaves: list[ir.Decl] = []
        for name, uses in self.uses.items():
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

    def infer(self, name: str, uses: list[CallUse], symbols: dict[str, None]) -> tuple[ir.Param, ...] | None:
        """The parameters of an undeclared leaf from its calls; new symbols go into ``symbols``."""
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
        self, name: str, values: list[ir.Value], uses: list[CallUse], symbols: dict[str, None]
    ) -> str | None:
        """The one type of the values passed at a position (Int and Float give Float), or None."""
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
        """``Location``, ``Object`` or the enum a name belongs to (``Object`` when unknown)."""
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
        """``value`` as the parameter's type (an Int given for a Float becomes a Float), or None."""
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
        """An ``E_DEMO_DECLARATION`` error at the call."""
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
