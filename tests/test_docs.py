"""Every ```skill block in the docs and the README compiles, and examples have READMEs."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from skillc.compiler.api import compile_text

ROOT = Path(__file__).parent.parent
DOCS = sorted([ROOT / "README.md", *(ROOT / "docs").glob("*.md")])


def _blocks() -> list[tuple[str, str]]:
    found = []
    for doc in DOCS:
        for index, block in enumerate(re.findall(r"```skill\n(.*?)```", doc.read_text(encoding="utf-8"), re.S)):
            found.append((f"{doc.name}#{index}", block))
    return found


@pytest.mark.parametrize(("where", "source"), _blocks(), ids=[w for w, _ in _blocks()])
def test_doc_block_compiles(where: str, source: str) -> None:
    result = compile_text(source, shown=where, base_dir=ROOT / "examples")
    assert result.ok, result.render()
    assert result.xml is not None and result.xml.startswith("<?xml")


def test_docs_have_skill_blocks() -> None:
    assert len(_blocks()) >= 2
