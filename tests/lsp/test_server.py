"""`skillc lsp` end to end: a real LSP client (pytest-lsp) drives the server over stdio.

One server runs for the whole module (starting it is the slow part); the
workspace is a temporary copy of the examples, so rename may edit it.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import pytest

pytest_lsp = pytest.importorskip("pytest_lsp")
from lsprotocol import types as lsp  # noqa: E402  (after the skip: pygls's dependency)
from pytest_lsp import ClientServerConfig, LanguageClient  # noqa: E402
from skillc.compiler import api  # noqa: E402
from skillc.compiler.diagnostics import DiagnosticSink  # noqa: E402
from skillc.compiler.formatting import format_text  # noqa: E402
from skillc.compiler.frontends.loader import display_path  # noqa: E402
from skillc.compiler.library import Entry  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
pytestmark = pytest.mark.asyncio(loop_scope="module")


@pytest.fixture(scope="module")
def workspace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("workspace")
    for path in EXAMPLES.glob("*.skill"):
        shutil.copy(path, root / path.name)
    return root


@pytest_lsp.fixture(
    scope="module",
    config=ClientServerConfig(
        server_command=[sys.executable, "-m", "skillc.compiler.apps.cli", "lsp"]
    ),
)
async def client(lsp_client: LanguageClient, workspace: Path):  # type: ignore[no-untyped-def]
    await lsp_client.initialize_session(
        lsp.InitializeParams(
            capabilities=pytest_lsp.client_capabilities("visual-studio-code"),
            root_uri=workspace.as_uri(),
            workspace_folders=[lsp.WorkspaceFolder(uri=workspace.as_uri(), name="examples")],
        )
    )
    yield
    await lsp_client.shutdown_session()


async def open_doc(client: LanguageClient, path: Path, text: str | None = None) -> str:
    """Open a document and wait for its diagnostics; returns its URI."""
    uri = path.as_uri()
    client.text_document_did_open(
        lsp.DidOpenTextDocumentParams(
            lsp.TextDocumentItem(
                uri=uri,
                language_id="skill",
                version=1,
                text=path.read_text() if text is None else text,
            )
        )
    )
    await client.wait_for_notification(lsp.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    return uri


def pos_of(text: str, needle: str, nth: int = 0) -> lsp.Position:
    """The position of the ``nth`` occurrence of ``needle`` in ``text``."""
    offset = -1
    for _ in range(nth + 1):
        offset = text.index(needle, offset + 1)
    line = text.count("\n", 0, offset)
    return lsp.Position(line, offset - (text.rfind("\n", 0, offset) + 1))


def expected(path: Path, text: str) -> list[tuple[str, int, int, str]]:
    """(code, line, column, message with hint) as `skillc check` reports them, 0-based."""
    path.write_text(text)
    out = []
    for d in api.check_path(path).sink.sorted():
        assert d.origin is not None and d.origin.source == display_path(path)
        message = d.message + (f"\nhint: {d.hint}" if d.hint else "")
        out.append((d.code.code, max(d.origin.line - 1, 0), max(d.origin.col - 1, 0), message))
    return out


def got(client: LanguageClient, uri: str) -> list[tuple[str, int, int, str]]:
    return [
        (str(d.code), d.range.start.line, d.range.start.character, d.message)
        for d in client.diagnostics[uri]
    ]


# --------------------------------------------------------------------------- diagnostics


async def test_examples_have_no_diagnostics(client: LanguageClient, workspace: Path) -> None:
    for path in sorted(workspace / p.name for p in EXAMPLES.glob("*.skill")):
        uri = await open_doc(client, path)
        assert got(client, uri) == expected(path, path.read_text()), path.name


async def test_diagnostics_are_those_of_check(client: LanguageClient, workspace: Path) -> None:
    path = workspace / "typo.skill"
    text = (
        'import "transfer"\n\ntask t {\n    transfer(sim_crd, platform)\n'
        "    Move(sideways)\n    transfer(sim_card, platform, speed=2)\n}\n"
    )
    want = expected(path, text)
    assert {c for c, *_ in want} >= {"E010", "E025"}
    uri = await open_doc(client, path, text)
    assert got(client, uri) == want
    diag = next(d for d in client.diagnostics[uri] if d.code == "E010")
    assert diag.severity == lsp.DiagnosticSeverity.Error and diag.source == "skillc"

    # the quick fix of "did you mean `sim_card`?" replaces the name
    actions = await client.text_document_code_action_async(
        lsp.CodeActionParams(
            text_document=lsp.TextDocumentIdentifier(uri),
            range=diag.range,
            context=lsp.CodeActionContext(diagnostics=[diag]),
        )
    )
    assert actions
    action = actions[0]
    assert isinstance(action, lsp.CodeAction) and action.edit and action.edit.changes
    (edit,) = action.edit.changes[uri]
    assert edit.new_text == "sim_card" and edit.range == diag.range

    # typing a syntax error reports it as `check` does
    broken = text.replace("task t {", "task t {{")
    client.text_document_did_change(
        lsp.DidChangeTextDocumentParams(
            text_document=lsp.VersionedTextDocumentIdentifier(version=2, uri=uri),
            content_changes=[lsp.TextDocumentContentChangeWholeDocument(text=broken)],
        )
    )
    await client.wait_for_notification(lsp.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    assert got(client, uri) == expected(path, broken)


async def test_columns_are_utf16_units(client: LanguageClient, workspace: Path) -> None:
    # the emoji is one character but two UTF-16 units: names after it shift by one
    text = 'import "transfer"\n\ntask t { "\U0001f916 demo"; transfr(sim_card, platform) }\n'
    uri = await open_doc(client, workspace / "emoji.skill", text)
    line = text.split("\n")[2]
    units = len(line[: line.index("transfr")].encode("utf-16-le")) // 2
    (diag,) = client.diagnostics[uri]
    assert diag.code == "E010" and diag.range.start == lsp.Position(2, units)
    assert diag.range.end == lsp.Position(2, units + len("transfr"))
    hover = await client.text_document_hover_async(
        lsp.HoverParams(
            text_document=lsp.TextDocumentIdentifier(uri),
            position=lsp.Position(2, units + len("transfr(s")),
        )
    )
    assert hover is not None and hover.range is not None
    assert hover.range.start == lsp.Position(2, units + len("transfr("))
    actions = await client.text_document_code_action_async(
        lsp.CodeActionParams(
            text_document=lsp.TextDocumentIdentifier(uri),
            range=diag.range,
            context=lsp.CodeActionContext(diagnostics=[diag]),
        )
    )
    assert actions and isinstance(actions[0], lsp.CodeAction) and actions[0].edit
    assert actions[0].edit.changes is not None
    (edit,) = actions[0].edit.changes[uri]
    assert edit.range == diag.range and edit.new_text == "transfer"


# --------------------------------------------------------------------------- navigation


async def test_hover_shows_signature_description_level(
    client: LanguageClient, workspace: Path
) -> None:
    path = workspace / "sim_card.skill"
    text = path.read_text()
    uri = await open_doc(client, path)
    result = await client.text_document_hover_async(
        lsp.HoverParams(
            text_document=lsp.TextDocumentIdentifier(uri),
            position=pos_of(text, "transfer(sim_card"),
        )
    )
    assert result is not None and isinstance(result.contents, lsp.MarkupContent)
    value = result.contents.value
    assert "skill transfer(part: Object, des: Location)" in value
    assert "suction cup" in value and "level 1" in value
    if "contract" in Entry.__dataclass_fields__:  # the effect analysis reports contracts
        assert "**contract** needs:" in value


async def test_rename_quick_fix(client: LanguageClient, workspace: Path) -> None:
    path = workspace / "reserved.skill"
    text = "action Sequence()\n\ntask t {\n    Sequence()\n}\n"
    uri = await open_doc(client, path, text)
    (diag,) = client.diagnostics[uri]
    assert diag.code == "E012" and diag.message.endswith("hint: rename it, e.g. `Sequence_`")
    actions = await client.text_document_code_action_async(
        lsp.CodeActionParams(
            text_document=lsp.TextDocumentIdentifier(uri),
            range=diag.range,
            context=lsp.CodeActionContext(diagnostics=[diag]),
        )
    )
    assert actions and isinstance(actions[0], lsp.CodeAction) and actions[0].edit
    changes = actions[0].edit.changes
    assert changes is not None
    assert [e.range.start for e in changes[uri]] == [pos_of(text, "Sequence", n) for n in (0, 1)]
    assert {e.new_text for e in changes[uri]} == {"Sequence_"}


async def test_definition_and_references_across_imports(
    client: LanguageClient, workspace: Path
) -> None:
    path = workspace / "sim_card.skill"
    text = path.read_text()
    uri = await open_doc(client, path)
    where = pos_of(text, "transfer(sim_card")
    result = await client.text_document_definition_async(
        lsp.DefinitionParams(text_document=lsp.TextDocumentIdentifier(uri), position=where)
    )
    assert isinstance(result, list) and len(result) == 1
    target = workspace / "transfer.skill"
    assert result[0].uri == target.as_uri()
    assert result[0].range.start == pos_of(target.read_text(), "transfer(part")

    refs = await client.text_document_references_async(
        lsp.ReferenceParams(
            text_document=lsp.TextDocumentIdentifier(uri),
            position=where,
            context=lsp.ReferenceContext(include_declaration=True),
        )
    )
    assert refs is not None
    files = {Path(r.uri.removeprefix("file://")).name for r in refs}
    # every example that calls transfer, and its definition
    users = {p.name for p in workspace.glob("*.skill") if "transfer(" in p.read_text()}
    assert files == users | {"transfer.skill"}

    # an enum member goes to the standard library's enum
    move = await client.text_document_definition_async(
        lsp.DefinitionParams(
            text_document=lsp.TextDocumentIdentifier(uri), position=pos_of(text, "forward")
        )
    )
    assert isinstance(move, list) and move[0].uri.endswith("assembly.skill")


async def test_document_symbols(client: LanguageClient, workspace: Path) -> None:
    uri = await open_doc(client, workspace / "transfer.skill")
    symbols = await client.text_document_document_symbol_async(
        lsp.DocumentSymbolParams(text_document=lsp.TextDocumentIdentifier(uri))
    )
    assert symbols is not None
    (skill,) = symbols
    assert isinstance(skill, lsp.DocumentSymbol) and skill.name == "transfer"
    assert [c.name for c in skill.children or []] == ["part", "des"]


# --------------------------------------------------------------------------- completion


async def complete(client: LanguageClient, uri: str, text: str, at: lsp.Position) -> list[str]:
    client.text_document_did_change(
        lsp.DidChangeTextDocumentParams(
            text_document=lsp.VersionedTextDocumentIdentifier(version=10, uri=uri),
            content_changes=[lsp.TextDocumentContentChangeWholeDocument(text=text)],
        )
    )
    await client.wait_for_notification(lsp.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    result = await client.text_document_completion_async(
        lsp.CompletionParams(text_document=lsp.TextDocumentIdentifier(uri), position=at)
    )
    assert isinstance(result, lsp.CompletionList)
    return [item.label for item in result.items]


async def test_completion_by_position(client: LanguageClient, workspace: Path) -> None:
    path = workspace / "complete.skill"
    base = 'import "transfer"\n\ntask t {\n    transfer(sim_card, platform)\n}\n'
    uri = await open_doc(client, path, base)
    end_of_body = pos_of(base, "}\n")

    # a statement: skills, leaves, primitives and statement keywords
    labels = await complete(client, uri, base, lsp.Position(end_of_body.line - 1, 4))
    assert {"transfer", "MoveTo", "move_to", "sequence", "retry"} <= set(labels)

    # the first argument of Move is a Direction: its members and its keyword
    text = base.replace("}\n", "    Move(\n}\n")
    labels = await complete(client, uri, text, _after(text, "Move("))
    assert {"up", "down", "forward", "direction="} <= set(labels)
    assert "sim_card" not in labels

    # transfer's `des` is a Location: locations and objects, no enum members
    text = base.replace("}\n", "    transfer(sim_card, des=\n}\n")
    labels = await complete(client, uri, text, _after(text, "des="))
    assert {"platform", "sim_slot", "sim_card"} <= set(labels) and "up" not in labels

    # after `check`, conditions only
    text = base.replace("}\n", "    check \n}\n")
    labels = await complete(client, uri, text, _after(text, "check "))
    assert "pump_ready" in labels and "move_to" not in labels

    # top level: declaration keywords
    labels = await complete(client, uri, base, lsp.Position(1, 0))
    assert {"skill", "task", "import", "enum"} <= set(labels)


async def test_completion_in_a_file_that_never_parsed(
    client: LanguageClient, workspace: Path
) -> None:
    text = 'import "transfer"\n\ntask t {\n    tra'
    uri = await open_doc(client, workspace / "fresh.skill", text)
    assert any(d.code == "E004" for d in client.diagnostics[uri])
    result = await client.text_document_completion_async(
        lsp.CompletionParams(
            text_document=lsp.TextDocumentIdentifier(uri), position=_after(text, "    tra")
        )
    )
    assert isinstance(result, lsp.CompletionList)
    assert {"transfer", "MoveTo"} <= {item.label for item in result.items}


def _after(text: str, needle: str) -> lsp.Position:
    start = pos_of(text, needle)
    return lsp.Position(start.line, start.character + len(needle))


# --------------------------------------------------------------------------- editing


async def test_rename_across_imports(client: LanguageClient, workspace: Path) -> None:
    path = workspace / "sim_card.skill"
    text = path.read_text()
    uri = await open_doc(client, path)
    edit = await client.text_document_rename_async(
        lsp.RenameParams(
            text_document=lsp.TextDocumentIdentifier(uri),
            position=pos_of(text, "transfer(sim_card"),
            new_name="carry",
        )
    )
    assert edit is not None and edit.changes is not None
    changed = {Path(u.removeprefix("file://")).name: e for u, e in edit.changes.items()}
    assert "transfer.skill" in changed and "sim_card.skill" in changed
    assert all(e.new_text == "carry" for edits in changed.values() for e in edits)
    assert len(changed["sim_card.skill"]) == text.count("transfer(")

    # a name defined in the standard library (outside the workspace) is not renamed
    with pytest.raises(Exception, match="outside the workspace"):
        await client.text_document_rename_async(
            lsp.RenameParams(
                text_document=lsp.TextDocumentIdentifier(uri),
                position=pos_of(text, "Move("),
                new_name="Shift",
            )
        )


async def test_formatting_is_fmt(client: LanguageClient, workspace: Path) -> None:
    path = workspace / "ugly.skill"
    text = 'import   "transfer"\ntask   t{transfer( sim_card,platform ) ;Move(up)}\n'
    uri = await open_doc(client, path, text)
    edits = await client.text_document_formatting_async(
        lsp.DocumentFormattingParams(
            text_document=lsp.TextDocumentIdentifier(uri),
            options=lsp.FormattingOptions(tab_size=4, insert_spaces=True),
        )
    )
    assert edits is not None and len(edits) == 1
    assert edits[0].new_text == format_text(text, display_path(path), DiagnosticSink())
    for example in sorted(workspace / p.name for p in EXAMPLES.glob("*.skill")):
        uri = await open_doc(client, example)
        edits = await client.text_document_formatting_async(
            lsp.DocumentFormattingParams(
                text_document=lsp.TextDocumentIdentifier(uri),
                options=lsp.FormattingOptions(tab_size=4, insert_spaces=True),
            )
        )
        source = example.read_text()
        assert edits is not None
        after = edits[0].new_text if edits else source
        assert after == format_text(source, display_path(example), DiagnosticSink())
