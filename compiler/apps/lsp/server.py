"""The pygls language server: document state and the LSP methods it answers.

Every change re-checks the document (the compiler is fast on files of this
size) and publishes its diagnostics.  The last analysis that parsed is kept
for hover, definition and completion while the text does not parse (the user
is typing).  References and rename also read the workspace's other `.skill`
files, so that a skill renamed in a library is renamed where it is used.
"""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path

import attrs
from lsprotocol import types as lsp
from pygls.lsp.server import LanguageServer
from pygls.uris import to_fs_path

from ...keywords import KEYWORDS
from . import features
from .completion import complete
from .index import Analysis, Occurrence, analyse
from .positions import Positions

_IMPORT = re.compile(r'\s*import\s+"[^"]*"\s*(#.*)?$')
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
"""The grammar's NAME: what a rename may produce."""

MAX_WORKSPACE_FILES = 500
"""References and rename read at most this many workspace files (a large tree is not searched)."""


class SkillServer(LanguageServer):
    """A language server for `.skill` files, backed by the compiler's own checker."""

    def __init__(self, include: Sequence[Path | str] = ()) -> None:
        try:
            version = metadata.version("skillc")
        except metadata.PackageNotFoundError:  # pragma: no cover - run from a source tree
            version = "0"
        super().__init__("skillc", version, text_document_sync_kind=lsp.TextDocumentSyncKind.Full)
        self.include = tuple(include)
        self.current: dict[str, Analysis] = {}
        self.parsed: dict[str, Analysis] = {}
        self.disk: dict[Path, tuple[float, Analysis]] = {}

    # ---- state
    @property
    def positions(self) -> Positions:
        """Converts columns between the server (characters) and the client (its encoding)."""
        return Positions(self.workspace.position_codec, self.lines_of)

    def lines_of(self, uri: str) -> list[str] | None:
        """The lines of an open document, else of the file on disk."""
        doc = self.workspace.text_documents.get(uri)
        if doc is not None:
            source: str = doc.source
            return source.split("\n")
        path = to_fs_path(uri)
        try:
            return None if path is None else Path(path).read_text(encoding="utf-8").split("\n")
        except (OSError, UnicodeDecodeError):
            return None

    def refresh(self, uri: str) -> Analysis:
        """Re-check an open document and publish its diagnostics."""
        doc = self.workspace.get_text_document(uri)
        path = Path(to_fs_path(uri) or doc.path).resolve()
        analysis = analyse(path, doc.source, self.include)
        self.current[uri] = analysis
        if analysis.scope is not None:
            self.parsed[uri] = analysis
        elif uri not in self.parsed:
            # Never parsed yet (a file being written): its imports still give names to complete.
            imports = "\n".join(line for line in doc.source.split("\n") if _IMPORT.match(line))
            fallback = analyse(path, imports, self.include)
            if fallback.scope is not None:
                self.parsed[uri] = fallback
        diagnostics = self.positions.to_client(features.diagnostics(analysis), uri)
        self.text_document_publish_diagnostics(
            lsp.PublishDiagnosticsParams(uri=uri, diagnostics=diagnostics)
        )
        return analysis

    def analysis(self, uri: str) -> Analysis | None:
        """The last analysis of a document that parsed (None before the first one)."""
        if uri not in self.current and uri in self.workspace.text_documents:
            self.refresh(uri)
        return self.parsed.get(uri)

    def roots(self) -> list[Path]:
        """The workspace folders (the root path for a client that sends no folders)."""
        roots = [Path(p) for f in self.workspace.folders.values() if (p := to_fs_path(f.uri))]
        if not roots and self.workspace.root_path:
            roots = [Path(self.workspace.root_path)]
        return roots

    def all_analyses(self) -> list[Analysis]:
        """The open documents' analyses, then those of the workspace's other `.skill` files."""
        found = list(self.parsed.values())
        open_paths = {a.path for a in found}
        for path in workspace_files(self.roots()):
            if path in open_paths:
                continue
            try:
                mtime = path.stat().st_mtime
                cached = self.disk.get(path)
                if cached is None or cached[0] != mtime:
                    text = path.read_text(encoding="utf-8")
                    cached = (mtime, analyse(path, text, self.include))
                    self.disk[path] = cached
            except (OSError, UnicodeDecodeError):
                continue
            found.append(cached[1])
        return found

    def rename(self, occ: Occurrence, new_name: str) -> lsp.WorkspaceEdit | None:
        """The edit renaming what ``occ`` names everywhere in the workspace."""
        # Without workspace folders only the document's own folder may be edited.
        allowed = self.roots() or [occ.span.path.parent]
        return features.rename_edit(self.all_analyses(), occ.key, new_name, allowed)

    def occurrence(self, uri: str, pos: lsp.Position) -> tuple[Analysis, Occurrence] | None:
        analysis = self.analysis(uri)
        if analysis is None:
            return None
        pos = self.positions.from_client(uri, pos)
        occ = analysis.at(analysis.path, pos.line, pos.character)
        return None if occ is None else (analysis, occ)


def workspace_files(roots: Sequence[Path]) -> list[Path]:
    """The `.skill` files under the workspace folders, hidden folders (``.venv``, ``.git``) and
    ``node_modules`` left out, at most :data:`MAX_WORKSPACE_FILES`."""
    files: list[Path] = []
    for root in roots:
        for folder, dirs, names in os.walk(root):
            dirs[:] = sorted(d for d in dirs if not d.startswith(".") and d not in _SKIPPED)
            for name in sorted(names):
                if name.endswith(".skill"):
                    files.append(Path(folder, name).resolve())
                    if len(files) >= MAX_WORKSPACE_FILES:
                        return files
    return files


_SKIPPED = frozenset({"node_modules", "__pycache__", "build", "dist"})


def make_server(include: Sequence[Path | str] = ()) -> SkillServer:
    """A server with every feature registered."""
    server = SkillServer(include)

    @server.feature(lsp.TEXT_DOCUMENT_DID_OPEN)
    def did_open(ls: SkillServer, params: lsp.DidOpenTextDocumentParams) -> None:
        ls.refresh(params.text_document.uri)

    @server.feature(lsp.TEXT_DOCUMENT_DID_CHANGE)
    def did_change(ls: SkillServer, params: lsp.DidChangeTextDocumentParams) -> None:
        ls.refresh(params.text_document.uri)

    @server.feature(lsp.TEXT_DOCUMENT_DID_SAVE)
    def did_save(ls: SkillServer, params: lsp.DidSaveTextDocumentParams) -> None:
        ls.disk.clear()  # a saved library changes what its importers see: re-check them all
        for uri in list(ls.current):
            ls.refresh(uri)

    @server.feature(lsp.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(ls: SkillServer, params: lsp.DidCloseTextDocumentParams) -> None:
        uri = params.text_document.uri
        ls.current.pop(uri, None)
        ls.parsed.pop(uri, None)
        ls.text_document_publish_diagnostics(lsp.PublishDiagnosticsParams(uri=uri, diagnostics=[]))

    @server.feature(lsp.TEXT_DOCUMENT_HOVER)
    def hover(ls: SkillServer, params: lsp.HoverParams) -> lsp.Hover | None:
        found = ls.occurrence(params.text_document.uri, params.position)
        uri = params.text_document.uri
        return None if found is None else ls.positions.to_client(features.hover(*found), uri)

    @server.feature(lsp.TEXT_DOCUMENT_DEFINITION)
    def definition(ls: SkillServer, params: lsp.DefinitionParams) -> list[lsp.Location] | None:
        found = ls.occurrence(params.text_document.uri, params.position)
        if found is None:
            return None
        uri = params.text_document.uri
        return ls.positions.to_client(features.definitions([found[0]], found[1].key), uri) or None

    @server.feature(lsp.TEXT_DOCUMENT_REFERENCES)
    def references(ls: SkillServer, params: lsp.ReferenceParams) -> list[lsp.Location] | None:
        found = ls.occurrence(params.text_document.uri, params.position)
        if found is None:
            return None
        declaration = params.context.include_declaration
        locations = features.references([found[0], *ls.all_analyses()], found[1].key, declaration)
        return ls.positions.to_client(locations, params.text_document.uri)

    @server.feature(
        lsp.TEXT_DOCUMENT_COMPLETION,
        lsp.CompletionOptions(trigger_characters=["(", ",", "=", '"', ":"]),
    )
    def completion(ls: SkillServer, params: lsp.CompletionParams) -> lsp.CompletionList:
        uri = params.text_document.uri
        doc = ls.workspace.get_text_document(uri)
        pos = ls.positions.from_client(uri, params.position)
        items = complete(ls.analysis(uri), doc.source, pos.line, pos.character)
        return lsp.CompletionList(is_incomplete=False, items=items)

    @server.feature(lsp.TEXT_DOCUMENT_PREPARE_RENAME)
    def prepare_rename(ls: SkillServer, params: lsp.PrepareRenameParams) -> lsp.Range | None:
        found = ls.occurrence(params.text_document.uri, params.position)
        if found is None or found[1].key[0] == "file":
            return None
        return ls.positions.to_client(features.span_range(found[1].span), params.text_document.uri)

    @server.feature(lsp.TEXT_DOCUMENT_RENAME)
    def rename(ls: SkillServer, params: lsp.RenameParams) -> lsp.WorkspaceEdit | None:
        found = ls.occurrence(params.text_document.uri, params.position)
        if found is None or found[1].key[0] == "file":
            return None
        if not _NAME.fullmatch(params.new_name) or params.new_name in KEYWORDS:
            raise ValueError(f"`{params.new_name}` is not a name the language accepts here")
        edit = ls.rename(found[1], params.new_name)
        if edit is None:
            raise ValueError(f"`{found[1].name}` is defined or used outside the workspace")
        return ls.positions.to_client(edit, params.text_document.uri)

    @server.feature(lsp.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    def symbols(ls: SkillServer, params: lsp.DocumentSymbolParams) -> list[lsp.DocumentSymbol]:
        analysis = ls.analysis(params.text_document.uri)
        if analysis is None:
            return []
        return ls.positions.to_client(features.document_symbols(analysis), params.text_document.uri)

    @server.feature(lsp.TEXT_DOCUMENT_FORMATTING)
    def formatting(
        ls: SkillServer, params: lsp.DocumentFormattingParams
    ) -> list[lsp.TextEdit] | None:
        uri = params.text_document.uri
        doc = ls.workspace.get_text_document(uri)
        edits = features.formatting(Path(to_fs_path(uri) or doc.path), doc.source)
        return ls.positions.to_client(edits, uri)

    @server.feature(
        lsp.TEXT_DOCUMENT_CODE_ACTION,
        lsp.CodeActionOptions(code_action_kinds=[lsp.CodeActionKind.QuickFix]),
    )
    def code_action(ls: SkillServer, params: lsp.CodeActionParams) -> list[lsp.CodeAction]:
        uri = params.text_document.uri
        analysis = ls.current.get(uri) or ls.analysis(uri)
        if analysis is None:
            return []
        parsed = ls.parsed.get(uri, analysis)
        text = ls.workspace.get_text_document(uri).source
        # The fixes slice the text: they need the diagnostics' ranges in characters.
        originals: dict[int, lsp.Diagnostic] = {}
        converted = []
        for diag in params.context.diagnostics:
            copy = attrs.evolve(diag, range=ls.positions.range_from_client(uri, diag.range))
            originals[id(copy)] = diag
            converted.append(copy)
        actions = features.code_actions(analysis, text, converted, ls.rename)
        if parsed is not analysis:  # renames need the index, which only a parsed text has
            actions = [a for a in actions if not a.title.startswith("Rename")]
        for action in actions:
            ls.positions.to_client(action.edit, uri)
            action.diagnostics = [originals.get(id(d), d) for d in action.diagnostics or []]
        return actions

    return server


def serve(include: Sequence[Path | str] = ()) -> None:
    """Run the server over stdin/stdout until the client exits."""
    server = make_server(include)
    server.start_io(sys.stdin.buffer, sys.stdout.buffer)
