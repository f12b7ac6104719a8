"""Every ```skill block in the docs and the README compiles, and examples have READMEs."""

from __future__ import annotations

import re
import subprocess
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


# --------------------------------------------------------------------------- self-contained repo

OUTSIDE_NAMES = re.compile(
    r"(?<![\w.-])((?:[\w.-]+/)*(?:DESIGN\.md|BTCPP_V4\.md|STYLE\.md)"
    r"|(?:shared|seeds)/[\w./-]*)"
)
"""Paths of the documents a development checkout kept beside the repository.

A clone has none of them, so no file may cite one unless the repository
itself holds a file at that path.
"""

_TEXT_LIMIT = 4 * 2**20
"""Files larger than this are data (models, recordings), not prose or code."""


def _repo_files() -> list[Path]:
    """The files of the repository: git's tracked and untracked-but-not-ignored files."""
    try:
        out = subprocess.run(
            ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
            cwd=ROOT,
            capture_output=True,
            check=True,
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    paths = [ROOT / p for p in out.decode("utf-8").split("\0") if p]
    return [p for p in paths if p.is_file()]


def _text(path: Path) -> str | None:
    if path.stat().st_size > _TEXT_LIMIT:
        return None
    data = path.read_bytes()
    if b"\0" in data[:8192]:
        return None
    return data.decode("utf-8", errors="replace")


def test_no_file_cites_a_document_the_repo_does_not_contain() -> None:
    files = _repo_files()
    present = {p.relative_to(ROOT).as_posix() for p in files}
    this = Path(__file__).resolve()
    missing = []
    for path in files:
        if path.resolve() == this:
            continue  # the pattern above names them
        text = _text(path)
        if text is None:
            continue
        for lineno, line in enumerate(text.splitlines(), 1):
            for match in OUTSIDE_NAMES.finditer(line):
                cited = match.group(1).rstrip(".")
                if not _contains(present, path, cited):
                    missing.append(f"{path.relative_to(ROOT)}:{lineno}: {cited}")
    assert not missing, "references to files a clone does not have:\n" + "\n".join(missing)


def _contains(present: set[str], citing: Path, cited: str) -> bool:
    """Whether ``cited`` names a file of the repository (from the root or the citing folder)."""
    here = citing.parent.relative_to(ROOT).as_posix()
    for candidate in {cited.lstrip("./"), f"{here}/{cited}".lstrip("./")}:
        folder = candidate.rstrip("/") + "/"
        if candidate in present or any(p.startswith(folder) for p in present):
            return True
    return False


LINK = re.compile(r"(?<!!)\[[^\]\n]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)|!\[[^\]\n]*\]\(([^)\s]+)\)")
"""An inline Markdown link or image: ``[text](target "title")``."""


def _prose(text: str) -> str:
    """Markdown without fenced code blocks and inline code (links there are not links)."""
    return re.sub(r"`[^`\n]*`", "", _strip_fences(text))


def _anchors(text: str) -> set[str]:
    """GitHub's heading anchors of a Markdown text."""
    anchors = set()
    for heading in re.findall(r"^#{1,6}\s+(.*?)\s*#*\s*$", _strip_fences(text), flags=re.M):
        slug = re.sub(r"[^\w\- ]", "", heading.replace("`", "").lower()).replace(" ", "-")
        anchors.add(slug)
    return anchors


def _strip_fences(text: str) -> str:
    return re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)


@pytest.mark.parametrize("doc", DOCS, ids=[d.name for d in DOCS])
def test_every_relative_link_resolves(doc: Path) -> None:
    text = doc.read_text(encoding="utf-8")
    broken = []
    for match in LINK.finditer(_prose(text)):
        target = match.group(1) or match.group(2)
        if re.match(r"[a-z][a-z0-9+.-]*:", target):
            continue  # https:, mailto: …
        path_part, _, anchor = target.partition("#")
        linked = (doc.parent / path_part).resolve() if path_part else doc
        if not linked.exists():
            broken.append(f"{target}: no such file")
        elif anchor and linked.suffix == ".md" and anchor not in _anchors(
            linked.read_text(encoding="utf-8")
        ):
            broken.append(f"{target}: no heading with that anchor")
    assert not broken, f"{doc.name}: " + "; ".join(broken)
