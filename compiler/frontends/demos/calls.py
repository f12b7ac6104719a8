"""The call syntax of demonstrations: ``name(arg, key=value)`` → :class:`~skillc.compiler.ir.Call`.

A state key (``"at(sim_card)"``) and an action (``"MoveTo(sim_card)"``) are
calls written as in a ``.skill`` file; :func:`parse_call` reads one, and
:class:`CallSyntaxError` says where it goes wrong (the reader turns that into
an ``E05x`` diagnostic with a caret).
"""

from __future__ import annotations

import re

from ... import ir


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
