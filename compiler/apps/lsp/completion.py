"""Completion: what may be written at the cursor, read from the text before it.

The text before the cursor is usually not a whole program (the user is
typing), so the context comes from its tokens: open parentheses (a call's
argument or a declaration's parameter list), open braces (a body or the top
level) and the keyword before the cursor (``check``, ``do``, …).  The names
come from the last scope the checker built for the document.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from lsprotocol import types as lsp

from ... import ir
from ...frontends.loader import stdlib_dir
from ...keywords import DECLARATION_KEYWORDS, KEYWORDS, statement_keywords
from ...typecheck import Scope, accepts, signature
from .index import Analysis, Token, tokenize

_DECLARES_PARAMS = {"condition", "action", "primitive", "skill", "task"}
_BEFORE_CONDITION = {"check", "if", "while", "until", "requires", "not", "and", "or", "when"}
_IMPORT = re.compile(r'^\s*import\s+"([^"]*)$')


@dataclass
class _Open:
    """An open parenthesis before the cursor: what precedes it and the arguments so far."""

    name: str
    before: str
    commas: int = 0
    keywords: tuple[str, ...] = ()


def complete(analysis: Analysis | None, text: str, line: int, col: int) -> list[lsp.CompletionItem]:
    """The completion items at a 0-based position of ``text``."""
    lines = text.split("\n")
    current = lines[line][:col] if line < len(lines) else ""
    imported = _IMPORT.match(current)
    if imported is not None and analysis is not None:
        return _imports(analysis)
    prefix = "\n".join([*lines[:line], current])
    tokens = tokenize(prefix)
    if tokens and tokens[-1].kind == "name" and prefix.endswith(tokens[-1].text):
        tokens = tokens[:-1]  # the word being typed: the client filters by it
    scope = analysis.scope if analysis is not None else None
    opened, depth = _structure(tokens)
    prev = tokens[-1].text if tokens else ""
    if opened:
        return _in_parentheses(opened[-1], tokens, scope, analysis, line)
    if depth == 0:
        return [_keyword(k) for k in DECLARATION_KEYWORDS]
    if scope is None:
        return [_keyword(k) for k in sorted(statement_keywords())]
    if prev in _BEFORE_CONDITION:
        items = [_callable(leaf) for leaf in scope.leaves.values() if leaf.kind == "condition"]
        return items + [_keyword(k) for k in ("not", "true", "false")]
    if prev == "do":
        return [_callable(leaf) for leaf in scope.leaves.values() if leaf.kind == "action"]
    if prev == "set":
        return []
    items = [_callable(c) for c in (*scope.leaves.values(), *scope.definitions.values())]
    items += [
        lsp.CompletionItem(
            a.name, kind=lsp.CompletionItemKind.Reference, detail=f"alias of {a.target}"
        )
        for a in scope.aliases.values()
    ]
    return items + [_keyword(k) for k in sorted(statement_keywords())]


def _structure(tokens: list[Token]) -> tuple[list[_Open], int]:
    """The parentheses still open at the end of ``tokens``, and the brace depth."""
    opened: list[_Open] = []
    depth = 0
    for i, token in enumerate(tokens):
        if token.text == "{":
            depth += 1
            opened.clear()  # a block starts: no call is open across it
        elif token.text == "}":
            depth = max(0, depth - 1)
            opened.clear()
        elif token.text == "(":
            name = tokens[i - 1].text if i >= 1 else ""
            before = tokens[i - 2].text if i >= 2 else ""
            opened.append(_Open(name, before))
        elif token.text == ")" and opened:
            opened.pop()
        elif token.text == "," and opened:
            opened[-1].commas += 1
        elif token.text == "=" and opened and i >= 1 and tokens[i - 1].kind == "name":
            opened[-1].keywords += (tokens[i - 1].text,)
    return opened, depth


def _in_parentheses(
    open_: _Open,
    tokens: list[Token],
    scope: Scope | None,
    analysis: Analysis | None,
    line: int,
) -> list[lsp.CompletionItem]:
    prev = tokens[-1].text if tokens else ""
    if open_.before in _DECLARES_PARAMS:
        if prev == ":":
            enums = list(scope.enums) if scope is not None else []
            return [
                lsp.CompletionItem(t, kind=lsp.CompletionItemKind.TypeParameter)
                for t in (*ir.BUILTIN_TYPES, *enums)
            ]
        return []
    if open_.name == "parallel":
        return [
            lsp.CompletionItem(f"{k}=", kind=lsp.CompletionItemKind.Property)
            for k in ("success", "failure")
        ]
    if scope is None:
        return []
    callee = scope.callee(open_.name)
    if callee is None:
        return []
    local_types = {}
    if analysis is not None and (ctx := analysis.context_at(line)) is not None:
        local_types = ctx.locals
    if prev == "=" and len(tokens) >= 2:
        param = next((p for p in callee.params if p.name == tokens[-2].text), None)
        return _values(param, scope, local_types) if param is not None else []
    if prev not in ("(", ","):
        return []
    items: list[lsp.CompletionItem] = []
    if not open_.keywords and open_.commas < len(callee.params):
        items += _values(callee.params[open_.commas], scope, local_types)
    bound = {p.name for p in callee.params[: open_.commas - len(open_.keywords)]}
    for param in callee.params:
        if param.name not in bound and param.name not in open_.keywords:
            items.append(
                lsp.CompletionItem(
                    f"{param.name}=",
                    kind=lsp.CompletionItemKind.Property,
                    detail=f"{param.name}: {param.type.name}",
                    sort_text=f"1{param.name}",
                )
            )
    return items


def _values(param: ir.Param, scope: Scope, local_types: dict[str, str]) -> list[lsp.CompletionItem]:
    """The values that fit a parameter: members, symbols, locals of its type, true/false."""
    expected = param.type.name
    items: list[lsp.CompletionItem] = []
    enum = scope.enums.get(expected)
    if enum is not None:
        items += [
            lsp.CompletionItem(
                m, kind=lsp.CompletionItemKind.EnumMember, detail=f"{enum.name} member"
            )
            for m in enum.members
        ]
    for symbol in scope.symbols.values():
        symbol_type = "Object" if symbol.kind == "object" else "Location"
        if accepts(expected, symbol_type):
            items.append(
                lsp.CompletionItem(
                    symbol.name,
                    kind=lsp.CompletionItemKind.Constant,
                    detail=f"{symbol.kind} {symbol.name}",
                )
            )
    if expected == "Bool":
        items += [_keyword("true"), _keyword("false")]
    for name, local_type in local_types.items():
        if local_type == "?" or accepts(expected, local_type):
            items.append(
                lsp.CompletionItem(
                    name,
                    kind=lsp.CompletionItemKind.Variable,
                    detail=f"{name}: {local_type}",
                    sort_text=f"0{name}",
                )
            )
    return items


def _imports(analysis: Analysis) -> list[lsp.CompletionItem]:
    """The files an ``import`` can name: next to the document, then the standard library."""
    names: dict[str, str] = {}
    for folder, where in (
        (analysis.path.parent, "next to this file"),
        (stdlib_dir(), "standard library"),
    ):
        for file in sorted(folder.glob("*.skill")):
            if file != analysis.path:
                names.setdefault(file.stem, where)
    return [
        lsp.CompletionItem(n, kind=lsp.CompletionItemKind.File, detail=w) for n, w in names.items()
    ]


def _callable(callee: ir.LeafDecl | ir.Primitive | ir.Skill) -> lsp.CompletionItem:
    word: str
    if isinstance(callee, ir.LeafDecl):
        kind, word = lsp.CompletionItemKind.Function, callee.kind
    elif isinstance(callee, ir.Primitive):
        kind, word = lsp.CompletionItemKind.Method, "primitive"
    else:
        kind, word = lsp.CompletionItemKind.Method, "task" if callee.is_task else "skill"
    return lsp.CompletionItem(
        callee.name,
        kind=kind,
        detail=f"{word} {signature(callee)}",
        documentation=callee.description,
        insert_text=callee.name,
    )


def _keyword(word: str) -> lsp.CompletionItem:
    kind = lsp.CompletionItemKind.Keyword if word in KEYWORDS else lsp.CompletionItemKind.Value
    return lsp.CompletionItem(word, kind=kind, sort_text=f"9{word}")
