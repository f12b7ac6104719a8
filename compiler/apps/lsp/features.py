"""The LSP answers computed from an :class:`~.index.Analysis`: diagnostics, hover, symbols,
locations, rename edits, formatting and code actions (no pygls here, only lsprotocol types)."""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from pathlib import Path

from lsprotocol import types as lsp

from ... import ir
from ...diagnostics import DiagnosticSink, Severity
from ...formatting import format_text
from ...frontends.loader import display_path
from ...typecheck import signature
from .index import Analysis, Key, Occurrence, Span, real_path

SOURCE = "skillc"

_SEVERITY = {
    Severity.ERROR: lsp.DiagnosticSeverity.Error,
    Severity.WARNING: lsp.DiagnosticSeverity.Warning,
    Severity.NOTE: lsp.DiagnosticSeverity.Information,
}


def uri_of(path: Path) -> str:
    """The ``file://`` URI of a path."""
    return path.resolve().as_uri()


def span_range(span: Span) -> lsp.Range:
    """An index span as an LSP range."""
    return lsp.Range(lsp.Position(span.line, span.col), lsp.Position(span.line, span.end_col))


def origin_range(origin: ir.Origin | None) -> lsp.Range:
    """A diagnostic origin (1-based, end exclusive) as a range; the file's start when unplaced."""
    if origin is None or origin.line < 1:
        return lsp.Range(lsp.Position(0, 0), lsp.Position(0, 0))
    start = lsp.Position(origin.line - 1, max(origin.col - 1, 0))
    if origin.end_line >= origin.line and (origin.end_line, origin.end_col) > (
        origin.line,
        origin.col,
    ):
        end = lsp.Position(origin.end_line - 1, max(origin.end_col - 1, 0))
    else:
        end = lsp.Position(start.line, start.character + 1)
    return lsp.Range(start, end)


# --------------------------------------------------------------------------- diagnostics


def diagnostics(analysis: Analysis) -> list[lsp.Diagnostic]:
    """The document's diagnostics: ``skillc check``'s codes, positions, hints and notes.

    A diagnostic inside an imported file is shown on the document's first
    line, with the imported file's position in its text and related information.
    """
    shown = display_path(analysis.path)
    out = []
    for diag in analysis.result.sink.sorted():
        here = diag.origin is not None and diag.origin.source == shown
        message = diag.message
        if diag.hint:
            message += f"\nhint: {diag.hint}"
        related = []
        for text, note_origin in diag.notes:
            if note_origin is not None and note_origin.line:
                related.append(
                    lsp.DiagnosticRelatedInformation(
                        lsp.Location(
                            _uri_of_shown(analysis, note_origin.source), origin_range(note_origin)
                        ),
                        text,
                    )
                )
            else:
                message += f"\nnote: {text}"
        if not here and diag.origin is not None:
            o = diag.origin
            where = f"{o.source}:{o.line}:{o.col}" if o.line else o.source
            message = f"{where}: {message}"
            related.append(
                lsp.DiagnosticRelatedInformation(
                    lsp.Location(_uri_of_shown(analysis, o.source), origin_range(o)), diag.message
                )
            )
        out.append(
            lsp.Diagnostic(
                range=origin_range(diag.origin if here else None),
                message=message,
                severity=_SEVERITY[diag.severity],
                code=diag.code.code,
                source=SOURCE,
                related_information=related or None,
                data={"hint": diag.hint} if diag.hint and here else None,
            )
        )
    return out


def _uri_of_shown(analysis: Analysis, shown: str) -> str:
    return uri_of(analysis.paths.get(shown) or real_path(shown))


# --------------------------------------------------------------------------- hover


def hover(analysis: Analysis, occ: Occurrence) -> lsp.Hover:
    """Signature, kind, level, description and contract of what ``occ`` names."""
    decl = analysis.decls.get(occ.key)
    lines: list[str] = []
    kind = occ.key[0]
    if kind == "global" and isinstance(decl, ir.LeafDecl | ir.Primitive | ir.Skill):
        entry = analysis.entries.get(decl.name)
        word = entry.kind if entry else type(decl).__name__.lower()
        lines.append(f"```skill\n{word} {signature(decl)}\n```")
        if decl.description:
            lines.append(decl.description)
        if entry is not None:
            facts = [f"level {entry.level}"]
            if entry.callees:
                facts.append("calls " + ", ".join(f"`{c}`" for c in entry.callees))
            if entry.aliases:
                facts.append("aliases " + ", ".join(f"`{a}`" for a in entry.aliases))
            lines.append(" · ".join(facts))
            lines.extend(_contract(entry))
    elif kind == "global" and isinstance(decl, ir.EnumDecl):
        lines.append(f"```skill\nenum {decl.name} {{ {', '.join(decl.members)} }}\n```")
    elif kind == "global" and isinstance(decl, ir.SymbolDecl):
        lines.append(f"```skill\n{decl.kind} {decl.name}\n```\nworld symbol")
    elif kind == "global" and isinstance(decl, ir.Alias):
        lines.append(f"```skill\nalias {decl.name} = {decl.target}\n```")
        scope = analysis.scope
        callee = scope.callee(decl.name) if scope is not None else None
        if callee is not None:
            lines.append(f"`{signature(callee)}`")
    elif kind == "member":
        lines.append(f"```skill\n{occ.key[2]}.{occ.key[3]}\n```\nmember of enum `{occ.key[2]}`")
    elif kind == "param" and isinstance(decl, ir.Param):
        lines.append(f"```skill\n{decl.name}: {decl.type.name}\n```\nparameter of `{occ.key[2]}`")
    elif kind == "local":
        lines.append(f"```skill\nset {occ.name}\n```\nblackboard key of `{occ.key[2]}`")
    elif kind == "file":
        lines.append(f"`{occ.key[1]}`")
    return lsp.Hover(
        contents=lsp.MarkupContent(kind=lsp.MarkupKind.Markdown, value="\n\n".join(lines)),
        range=span_range(occ.span),
    )


def _contract(entry: object) -> list[str]:
    """The contract (needs/ensures) of a library entry, when the library reports effects."""
    contract = getattr(entry, "contract", None)
    if isinstance(contract, str) and contract:
        return [f"**contract** {contract}"]
    out = []
    for label in ("needs", "ensures"):
        value = getattr(entry, label, None)
        if value:
            shown = value if isinstance(value, str) else ", ".join(str(v) for v in value)
            out.append(f"**{label}** {shown}")
    return out


# --------------------------------------------------------------------------- locations


def definitions(analyses: Iterable[Analysis], key: Key) -> list[lsp.Location]:
    """Where ``key`` is defined (an import: the imported file's start)."""
    if key[0] == "file":
        return [
            lsp.Location(uri_of(Path(key[1])), lsp.Range(lsp.Position(0, 0), lsp.Position(0, 0)))
        ]
    return _locations(occ for occ in _occurrences(analyses, key) if occ.is_def)


def references(
    analyses: Iterable[Analysis], key: Key, include_declaration: bool
) -> list[lsp.Location]:
    """Every use of ``key`` (and its definition when asked) in the given analyses."""
    return _locations(o for o in _occurrences(analyses, key) if include_declaration or not o.is_def)


def _occurrences(analyses: Iterable[Analysis], key: Key) -> list[Occurrence]:
    seen: dict[Span, Occurrence] = {}
    for analysis in analyses:
        for occ in analysis.occurrences:
            if occ.key == key:
                seen.setdefault(occ.span, occ)
    return sorted(seen.values(), key=lambda o: (str(o.span.path), o.span.line, o.span.col))


def _locations(occs: Iterable[Occurrence]) -> list[lsp.Location]:
    return [lsp.Location(uri_of(o.span.path), span_range(o.span)) for o in occs]


def rename_edit(
    analyses: Iterable[Analysis], key: Key, new_name: str, allowed: Iterable[Path]
) -> lsp.WorkspaceEdit | None:
    """Edits renaming every occurrence of ``key``; None when one lies outside ``allowed``."""
    roots = [p.resolve() for p in allowed]
    changes: dict[str, list[lsp.TextEdit]] = {}
    for occ in _occurrences(analyses, key):
        if not any(occ.span.path.is_relative_to(r) for r in roots):
            return None
        changes.setdefault(uri_of(occ.span.path), []).append(
            lsp.TextEdit(span_range(occ.span), new_name)
        )
    return lsp.WorkspaceEdit(changes=changes) if changes else None


# --------------------------------------------------------------------------- symbols, formatting


def document_symbols(analysis: Analysis) -> list[lsp.DocumentSymbol]:
    """The document's declarations; an enum's members and a definition's parameters inside."""
    symbols = []
    children: dict[Key, list[lsp.DocumentSymbol]] = {}
    for occ in analysis.occurrences:
        if occ.is_def and occ.span.path == analysis.path and occ.key[0] in ("member", "param"):
            owner = ("global", occ.key[1], occ.key[2])
            kind = lsp.SymbolKind.EnumMember if occ.key[0] == "member" else lsp.SymbolKind.Variable
            r = span_range(occ.span)
            children.setdefault(owner, []).append(lsp.DocumentSymbol(occ.name, kind, r, r))
    for occ in analysis.occurrences:
        if not (occ.is_def and occ.key[0] == "global" and occ.span.path == analysis.path):
            continue
        decl = analysis.decls.get(occ.key)
        kind, detail = _symbol_kind(decl)
        r = span_range(occ.span)
        symbols.append(
            lsp.DocumentSymbol(occ.name, kind, r, r, detail=detail, children=children.get(occ.key))
        )
    return symbols


def _symbol_kind(decl: object) -> tuple[lsp.SymbolKind, str]:
    if isinstance(decl, ir.EnumDecl):
        return lsp.SymbolKind.Enum, "enum"
    if isinstance(decl, ir.SymbolDecl):
        return lsp.SymbolKind.Constant, decl.kind
    if isinstance(decl, ir.LeafDecl):
        return lsp.SymbolKind.Function, decl.kind
    if isinstance(decl, ir.Primitive):
        return lsp.SymbolKind.Function, "primitive"
    if isinstance(decl, ir.Skill):
        return (lsp.SymbolKind.Event, "task") if decl.is_task else (lsp.SymbolKind.Method, "skill")
    return lsp.SymbolKind.Variable, "alias"


def formatting(path: Path, text: str) -> list[lsp.TextEdit] | None:
    """One edit replacing the document with ``skillc fmt``'s output; None on syntax errors."""
    formatted = format_text(text, display_path(path), DiagnosticSink())
    if formatted is None:
        return None
    if formatted == text:
        return []
    lines = text.split("\n")
    end = lsp.Position(len(lines) - 1, len(lines[-1]))
    return [lsp.TextEdit(lsp.Range(lsp.Position(0, 0), end), formatted)]


# --------------------------------------------------------------------------- code actions

_DID_YOU_MEAN = re.compile(r"did you mean `([^`]+)`\?")
_WRITE_NOT = re.compile(r"write `([^`]*)`, not `([^`]*)`")
_FLOAT_INSTEAD = re.compile(r"write a Float \(e\.g\. `([^`]+)`\)")
_RENAME = re.compile(r"rename it, e\.g\. `([^`]+)`")
_MISSING_BRACE = "a `}` is missing at the end of the file"
_BRACE_AFTER = re.compile(r"a `\}` is probably missing after line (\d+)")
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")

RenameFn = Callable[[Occurrence, str], "lsp.WorkspaceEdit | None"]
"""Makes the edit of renaming what an occurrence names (the server knows the workspace)."""


def code_actions(
    analysis: Analysis,
    text: str,
    diags: Iterable[lsp.Diagnostic],
    rename: RenameFn,
) -> list[lsp.CodeAction]:
    """A quick fix for every diagnostic whose hint names a fix.

    ``rename(occurrence, new_name)`` gives the workspace edit of a rename (for
    "rename it, e.g. `x_`").
    """
    uri = uri_of(analysis.path)
    lines = text.split("\n")
    actions = []
    for diag in diags:
        if diag.source != SOURCE or not isinstance(diag.data, dict):
            continue
        hint = diag.data.get("hint")
        if not isinstance(hint, str):
            continue
        edit: lsp.WorkspaceEdit | None = None
        title = hint
        r = diag.range
        shown = _text_in(lines, r)
        if (m := _DID_YOU_MEAN.search(hint)) is not None:
            replacement = _replacement(shown, m.group(1))
            if replacement is not None:
                title = f"Replace with `{m.group(1)}`"
                edit = _single(uri, r, replacement)
        elif (instead := _write_instead(hint, shown)) is not None:
            title = f"Write `{instead}`"
            edit = _single(uri, r, instead)
        elif (m := _RENAME.search(hint)) is not None:
            occ = analysis.at(analysis.path, r.start.line, r.start.character)
            if occ is not None:
                title = f"Rename `{occ.name}` to `{m.group(1)}`"
                edit = rename(occ, m.group(1))
        elif (m := _BRACE_AFTER.search(hint)) is not None:
            after = int(m.group(1))  # 1-based: the `}` goes on a new line below it
            title = f"Add the missing `}}` after line {after}"
            if after <= len(lines):
                opener = lines[r.start.line] if r.start.line < len(lines) else ""
                indent = opener[: len(opener) - len(opener.lstrip())]
                at = lsp.Position(after, 0) if after < len(lines) else None
                if at is None:
                    end = lsp.Position(len(lines) - 1, len(lines[-1]))
                    edit = _single(uri, lsp.Range(end, end), f"\n{indent}}}\n")
                else:
                    edit = _single(uri, lsp.Range(at, at), f"{indent}}}\n")
        elif hint == _MISSING_BRACE:
            end = lsp.Position(len(lines) - 1, len(lines[-1]))
            title = "Add the missing `}`"
            edit = _single(uri, lsp.Range(end, end), "}\n" if lines[-1] == "" else "\n}\n")
        if edit is not None:
            actions.append(
                lsp.CodeAction(
                    title,
                    kind=lsp.CodeActionKind.QuickFix,
                    diagnostics=[diag],
                    edit=edit,
                    is_preferred=True,
                )
            )
    return actions


def _write_instead(hint: str, shown: str) -> str | None:
    """The text a hint says to write instead of the diagnostic's range ("write `x`, not `"x"`")."""
    if (m := _WRITE_NOT.search(hint)) is not None and shown == m.group(2):
        return m.group(1)
    if (m := _FLOAT_INSTEAD.search(hint)) is not None:
        return m.group(1)
    return None


def _replacement(shown: str, name: str) -> str | None:
    """The text replacing a diagnostic's range for "did you mean `name`?"."""
    if _IDENT.fullmatch(shown):
        return name
    if (m := re.match(r"([A-Za-z_][A-Za-z0-9_]*)(\s*=.*)", shown, re.S)) is not None:
        return name + m.group(2)  # a keyword argument: `kw=value` → the keyword is misspelt
    if (m := re.match(r'(import\s+)"[^"]*"', shown)) is not None:
        return f'{m.group(1)}"{name}"'
    return None


def _text_in(lines: list[str], r: lsp.Range) -> str:
    if r.start.line >= len(lines):
        return ""
    if r.start.line == r.end.line:
        return lines[r.start.line][r.start.character : r.end.character]
    parts = [lines[r.start.line][r.start.character :]]
    parts += lines[r.start.line + 1 : r.end.line]
    parts.append(lines[min(r.end.line, len(lines) - 1)][: r.end.character])
    return "\n".join(parts)


def _single(uri: str, r: lsp.Range, new_text: str) -> lsp.WorkspaceEdit:
    return lsp.WorkspaceEdit(changes={uri: [lsp.TextEdit(r, new_text)]})
