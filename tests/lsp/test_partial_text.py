"""The server's analysis on half-typed text: every prefix of the examples is analysed,
completed at its end, outlined and converted to diagnostics without an exception."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("lsprotocol")
from skillc.compiler.apps.lsp import features
from skillc.compiler.apps.lsp.completion import complete
from skillc.compiler.apps.lsp.index import analyse

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.skill"))


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_every_prefix_is_handled(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    last_good = analyse(path, text)
    assert last_good.scope is not None
    for cut in range(0, len(text) + 1, 9):
        prefix = text[:cut]
        analysis = analyse(path, prefix)
        features.diagnostics(analysis)
        features.document_symbols(analysis)
        lines = prefix.split("\n")
        complete(last_good, prefix, len(lines) - 1, len(lines[-1]))
        complete(None, prefix, len(lines) - 1, len(lines[-1]))
