"""Each kind of fix a hint names becomes a quick fix whose edit makes the text check.

(The server's answer to codeAction is tested end to end in test_server.py; this checks
the edits of every hint kind on the analysis directly.)
"""

from __future__ import annotations

from pathlib import Path

import pytest

lsp = pytest.importorskip("lsprotocol.types")
from skillc.compiler.apps.lsp import features  # noqa: E402
from skillc.compiler.apps.lsp.index import analyse  # noqa: E402

HEADER = (
    "enum Dir { up, down }\nobject box\nlocation shelf\n"
    'action go(d: Dir, speed: Float = 1.0) "Go."\ncondition near(l: Location)\n'
)

CASES = {
    "undefined call": "task t {\n    goo(up)\n}\n",
    "keyword": "task t {\n    go(up, sped=2.0)\n}\n",
    "member": "task t {\n    go(dwn)\n}\n",
    "quoted symbol": 'task t {\n    check near("shelf")\n}\n',
    "big int": "task t {\n    go(up, 3000000000)\n}\n",
    "reserved name": "action Sequence()\ntask t {\n    Sequence()\n}\n",
    "brace at end": "task t {\n    go(up)\n",
    "brace after block": "task t {\n    sequence {\n        go(up)\n    go(down)\n}\n",
}


def _apply(text: str, edits: list[lsp.TextEdit]) -> str:
    lines = text.split("\n")

    def offset(p: lsp.Position) -> int:
        return sum(len(line) + 1 for line in lines[: p.line]) + p.character

    for edit in sorted(edits, key=lambda e: offset(e.range.start), reverse=True):
        text = text[: offset(edit.range.start)] + edit.new_text + text[offset(edit.range.end) :]
    return text


@pytest.mark.parametrize("case", CASES)
def test_quick_fix_makes_the_text_check(case: str, tmp_path: Path) -> None:
    path = tmp_path / "fix.skill"
    text = HEADER + CASES[case]
    analysis = analyse(path, text)
    diagnostics = features.diagnostics(analysis)
    assert diagnostics and not analysis.result.ok

    def rename(occ: features.Occurrence, name: str) -> lsp.WorkspaceEdit | None:
        return features.rename_edit([analysis], occ.key, name, [tmp_path])

    actions = features.code_actions(analysis, text, diagnostics, rename)
    assert len(actions) == len(diagnostics), [d.message for d in diagnostics]
    for action in actions:
        assert action.edit is not None and action.edit.changes is not None
        text = _apply(text, action.edit.changes[path.as_uri()])
    fixed = analyse(path, text)
    assert fixed.result.ok, fixed.result.render()
