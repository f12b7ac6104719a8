"""The library's own grammar: the plans a library admits, as lark and as JSON Schema.

:func:`plan_grammar` writes a lark grammar whose language is exactly

    import "LIB"*  task plan { STEP{1,8} }      STEP: CALL | retry(N) { CALL{1,3} }

where each ``CALL`` names a skill or primitive of the library with the right
number of arguments and, for each parameter, only the values of its type: the
world's objects (and, for a ``Location``, its locations too), an enum's members,
a number or a string literal.  Everything the grammar admits parses with the
real `.skill` parser and type-checks (a test checks it over sampled plans).

:class:`PrefixChecker` drives a token mask from lark's LALR *interactive*
parser: given the text generated so far, it says whether a continuation keeps
it a prefix of some sentence of the grammar.  :func:`plan_schema` gives
endpoints the same constraint as a JSON Schema (steps with ``skill`` as a
``const`` and ``args`` as enums), and :func:`plan_from_json` turns such an
answer back into plan source (validated again by the parser and checker).
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from lark import Lark, Token
from lark.exceptions import LarkError

from ... import ir
from ...typecheck import Scope, accepts

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_FLOAT_RE = r"/[+-]?(?:[0-9]+\.[0-9]*|\.[0-9]+|[0-9]+)(?:[eE][+-]?[0-9]+)?/"
_INT_RE = r"/[+-]?[0-9]+/"
_STRING_RE = r'/"(?:[^"\\\x00-\x1f\x7f]|\\["\\nt])*"/'
_BOOL = '"true" | "false"'
MAX_RETRIES = 5
"""The most attempts a plan's ``retry(N)`` may ask for (a flaky step such as a flip)."""
MAX_STEPS = 8
"""The most top-level steps of a constrained plan: decoding always ends (``}`` is forced)."""
MAX_RETRY_CALLS = 3
"""The most calls inside one ``retry``."""


@dataclass(frozen=True, slots=True)
class Callable:
    """One skill the plan may call: its name and, per parameter, the values it admits."""

    name: str
    params: tuple[tuple[str, str], ...]
    """``(name, type)`` of each parameter, in order."""
    required: int
    """How many leading parameters have no default."""


def plan_callables(scope: Scope) -> list[Callable]:
    """The skills and primitives a plan may call (not tasks, not raw leaves), sorted by name."""
    out = []
    for defn in scope.definitions.values():
        if isinstance(defn, ir.Skill) and defn.is_task:
            continue
        params = tuple((p.name, p.type.name) for p in defn.params)
        required = sum(1 for p in defn.params if p.default is None)
        out.append(Callable(defn.name, params, required))
    return sorted(out, key=lambda c: c.name)


def values_of_type(scope: Scope, type_name: str) -> list[str] | None:
    """The names admitted where ``type_name`` is expected (None: a literal type)."""
    if type_name in ("Object", "Location"):
        return sorted(
            name
            for name, decl in scope.symbols.items()
            if accepts(type_name, "Object" if decl.kind == "object" else "Location")
        )
    enum = scope.enums.get(type_name)
    if enum is not None:
        return list(enum.members)
    return None


def _literal_rule(type_name: str) -> str:
    return {"Float": _FLOAT_RE, "Int": _INT_RE, "Bool": _BOOL, "String": _STRING_RE}.get(
        type_name, _STRING_RE
    )


def _quote(word: str) -> str:
    return json.dumps(word)


def plan_grammar(scope: Scope, imports: Sequence[str]) -> str:
    """The lark grammar of every plan over ``scope`` (see the module docstring)."""
    rules: list[str] = []
    types: dict[str, str] = {}

    def type_rule(type_name: str) -> str:
        if type_name not in types:
            rule = f"t_{type_name.lower()}"
            values = values_of_type(scope, type_name)
            if values:
                body = " | ".join(_quote(v) for v in values)
            elif values is not None:  # a type with no values: nothing can fill it
                body = '"\\u0000never"'
            else:
                body = _literal_rule(type_name)
            types[type_name] = rule
            rules.append(f"{rule}: {body}")
        return types[type_name]

    alternatives = []
    for i, c in enumerate(plan_callables(scope)):
        args = [type_rule(t) for _, t in c.params]
        required = " \",\" ".join(args[: c.required])
        optional = "".join(f' ("," {a}' for a in args[c.required :])
        optional += ")?" * (len(args) - c.required)
        if not c.required and optional:
            optional = optional.replace(' ("," ', " (", 1)
        inner = (required + optional).strip()
        rules.append(f'c{i}: {_quote(c.name)} "(" {inner} ")"')
        alternatives.append(f"c{i}")
    imp = " | ".join(_quote(f'"{name}"') for name in imports)
    head = [
        f"start: imp* \"task\" \"plan\" \"{{\" step ~ 1..{MAX_STEPS} \"}}\"",
        f'step: call | "retry" "(" RETRIES ")" "{{" call ~ 1..{MAX_RETRY_CALLS} "}}"',
        f"RETRIES: /[1-{MAX_RETRIES}]/",
        f'imp: "import" ({imp})' if imports else 'imp: "import" "\\u0000never"',
        "call: " + (" | ".join(alternatives) if alternatives else '"\\u0000never"'),
    ]
    return "\n".join([*head, *rules, "%ignore /[ \\t\\r\\n]+/", ""])


def plan_parser(scope: Scope, imports: Sequence[str]) -> Lark:
    """An LALR parser for :func:`plan_grammar` (contextual lexer, as the main parser)."""
    return Lark(plan_grammar(scope, imports), parser="lalr", lexer="contextual")


_WORD = re.compile(r"[A-Za-z0-9_.+-]+\Z")


def _fragment(text: str) -> str:
    """The trailing word or open string of ``text`` (what later characters may extend)."""
    quote, i = -1, 0
    while i < len(text):
        ch = text[i]
        if quote >= 0 and ch == "\\":
            i += 2
            continue
        if ch == '"':
            quote = i if quote < 0 else -1
        i += 1
    if quote >= 0:
        return text[quote:]
    match = _WORD.search(text)
    return match.group(0) if match else ""


class PrefixChecker:
    """Whether a text is a prefix of a plan: the token mask of constrained decoding.

    Complete tokens are fed to lark's interactive LALR parser; the trailing
    word (an identifier, number or open string, which the next characters may
    still extend) must be a prefix of one of the terminals the parser accepts
    next.  Stateless between calls, so it can rank any candidate continuation.
    """

    def __init__(self, parser: Lark) -> None:
        self.parser = parser
        self._terminals = {t.name: t for t in parser.terminals}

    def _state(self, text: str) -> tuple[Any, str] | None:
        fragment = _fragment(text)
        done = text[: len(text) - len(fragment)]
        interactive = self.parser.parse_interactive(done)
        try:
            for token in interactive.iter_parse():
                del token
        except LarkError:
            return None
        return interactive, fragment

    def viable(self, text: str) -> bool:
        """True when ``text`` can still be completed to a plan."""
        state = self._state(text)
        if state is None:
            return False
        interactive, fragment = state
        if not fragment:
            return True
        return any(self._prefix_of(name, fragment) for name in interactive.accepts())

    def complete(self, text: str) -> bool:
        """True when ``text`` is a whole plan."""
        try:
            self.parser.parse(text)
        except LarkError:
            return False
        return True

    def _prefix_of(self, terminal: str, fragment: str) -> bool:
        if terminal == "$END":
            return False
        pattern = self._terminals[terminal].pattern
        if pattern.type == "str":
            return str(pattern.value).startswith(fragment)
        regex = pattern.to_regexp()
        if re.fullmatch(regex, fragment):
            return True
        # a regex terminal: accept a fragment that a completed match could start with
        return _regex_prefix(regex, fragment)

    def allowed(self, text: str, candidates: Iterable[str]) -> list[bool]:
        """For each candidate continuation, whether ``text + candidate`` stays viable."""
        return [self.viable(text + c) for c in candidates]


def _regex_prefix(regex: str, fragment: str) -> bool:
    """A cheap prefix test for the literal terminals (numbers, strings)."""
    if fragment.startswith('"'):
        return '"' not in fragment[1:].replace('\\"', "")
    return re.fullmatch(r"[+-]?[0-9]*\.?[0-9]*(?:[eE][+-]?[0-9]*)?", fragment) is not None


def plan_schema(scope: Scope) -> dict[str, Any]:
    """A JSON Schema of plans: ``{"steps": [{"skill": NAME, "args": [...]}, ...]}``.

    A step may add ``"retry": N`` (1 to :data:`MAX_RETRIES`): ``retry(N) { NAME(...) }``.
    """
    variants = []
    for c in plan_callables(scope):
        items: list[dict[str, Any]] = []
        for _, t in c.params:
            values = values_of_type(scope, t)
            if values is not None:
                items.append({"enum": values})
            elif t in ("Float", "Int"):
                items.append({"type": "number" if t == "Float" else "integer"})
            elif t == "Bool":
                items.append({"type": "boolean"})
            else:
                items.append({"type": "string"})
        args: dict[str, Any] = {"type": "array", "prefixItems": items, "items": False,
                                "minItems": c.required, "maxItems": len(items)}
        variants.append({
            "type": "object",
            "properties": {"skill": {"const": c.name}, "args": args,
                           "retry": {"type": "integer", "minimum": 1, "maximum": MAX_RETRIES}},
            "required": ["skill", "args"],
            "additionalProperties": False,
        })
    return {
        "type": "object",
        "properties": {"steps": {"type": "array", "items": {"anyOf": variants}}},
        "required": ["steps"],
        "additionalProperties": False,
    }


class PlanJSONError(ValueError):
    """A structured answer that is not a list of steps."""


def plan_from_json(answer: str, imports: Sequence[str]) -> str:
    """Plan source from a structured (JSON Schema) answer; names must be identifiers.

    The result is parsed and type-checked like any answer; this only refuses
    what could not be written as source (a non-identifier name, a nested value).
    """
    try:
        data = json.loads(answer)
    except (json.JSONDecodeError, RecursionError) as exc:
        raise PlanJSONError(f"the answer is not JSON: {exc}") from None
    steps = data.get("steps") if isinstance(data, dict) else None
    if not isinstance(steps, list):
        raise PlanJSONError('the answer must be an object {"steps": [...]}')
    lines = [f'import "{name}"' for name in imports]
    lines.append("task plan {")
    for i, step in enumerate(steps):
        if not isinstance(step, dict) or not isinstance(step.get("skill"), str):
            raise PlanJSONError(f"step {i}: expected {{\"skill\": NAME, \"args\": [...]}}")
        name, args = step["skill"], step.get("args", [])
        if not _IDENT.match(name) or not isinstance(args, list):
            raise PlanJSONError(f"step {i}: `{name}` is not a skill name")
        call = f"{name}({', '.join(_arg_text(a, i) for a in args)})"
        retry = step.get("retry")
        if retry is None:
            lines.append(f"    {call}")
        elif isinstance(retry, int) and not isinstance(retry, bool) and 1 <= retry <= MAX_RETRIES:
            lines.append(f"    retry({retry}) {{ {call} }}")
        else:
            raise PlanJSONError(f"step {i}: retry must be an integer from 1 to {MAX_RETRIES}")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _arg_text(value: object, step: int) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, str):
        return value if _IDENT.match(value) else json.dumps(value)
    raise PlanJSONError(f"step {step}: argument {value!r} is not a name or a literal")


def token_of(text: str) -> list[Token]:
    """The lark tokens of ``text`` under the main skill lexer (for measurements)."""
    from ..source import parser

    return list(parser().lex(text))
