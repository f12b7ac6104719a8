"""Golden files of the optimiser: the IR after -O2, printed as `.skill` source.

* ``golden/passes/NAME.skill`` → ``NAME.O2.skill`` (one file per pass, named
  after it, plus hand-written programs);
* ``examples/*.skill`` and ``examples/metaworld/*.skill`` →
  ``golden/passes/examples/NAME.O2.skill`` (``metaworld_NAME`` for the latter).

The expected text is every module of the optimised program (imports
included), as ``--dump-ir-after`` prints it.  ``pytest --update-goldens``
rewrites the expected files; review them with ``git diff``.  A case's first
line may be ``# main: TASK``.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from skillc.compiler import api
from skillc.compiler.passes import PASS_NAMES, dump_program

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden" / "passes"
EXAMPLES = ROOT / "examples"


def _cases() -> list[tuple[Path, Path]]:
    cases = [
        (source, source.with_name(source.stem + ".O2.skill"))
        for source in sorted(GOLDEN.glob("*.skill"))
        if not source.name.endswith(".O2.skill")
    ]
    for source in sorted([*EXAMPLES.glob("*.skill"), *EXAMPLES.glob("metaworld/*.skill")]):
        rel = source.relative_to(EXAMPLES).with_suffix("")
        name = "_".join(rel.parts)
        cases.append((source, GOLDEN / "examples" / f"{name}.O2.skill"))
    return cases


def _main(source: Path) -> str | None:
    m = re.match(r"#\s*main:\s*(\w+)", source.read_text(encoding="utf-8").split("\n", 1)[0])
    return m.group(1) if m else None


def optimised_source(source: Path) -> str:
    """The program of ``source`` after -O2, as `.skill` text."""
    result = api.compile_path(source, _main(source), level=2)
    assert result.ok, result.render()
    assert result.optimized is not None
    return dump_program(result.optimized, "skillc compile -O2")


@pytest.mark.parametrize(
    ("source", "expected"), _cases(), ids=lambda p: p.stem if isinstance(p, Path) else p
)
def test_golden_O2(source: Path, expected: Path, update_goldens: bool) -> None:
    actual = optimised_source(source)
    if update_goldens:
        expected.parent.mkdir(parents=True, exist_ok=True)
        expected.write_text(actual, encoding="utf-8")
        return
    assert expected.exists(), f"missing golden {expected.name}: run pytest --update-goldens"
    assert actual == expected.read_text(encoding="utf-8"), f"{expected.name} differs"


def test_every_pass_has_a_golden_file() -> None:
    """STYLE habit 2: each pass has a golden case named after it."""
    for name in PASS_NAMES:
        assert (GOLDEN / f"{name}.skill").exists(), name


@pytest.mark.parametrize(
    ("source", "expected"), _cases(), ids=lambda p: p.stem if isinstance(p, Path) else p
)
def test_optimised_root_module_compiles_again(source: Path, expected: Path) -> None:
    """The printed IR is source code: the root module's text compiles as it is."""
    text = optimised_source(source).rsplit("# ---- module ", 1)[1].split("\n", 1)[1]
    result = api.compile_text(text, _main(source), shown=source.name, base_dir=source.parent)
    assert result.ok, result.render()
