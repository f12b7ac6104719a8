"""`skillc compile -O0/-O1/-O2 --dump-ir-after PASS`, through click's CliRunner."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner
from lxml import etree
from skillc.compiler.apps.cli import cli
from skillc.runtime import build_tree, make_world, parse_string

ROOT = Path(__file__).resolve().parents[2]
COMPILE_GOLDEN = ROOT / "tests" / "golden" / "compile"
CASES = sorted(COMPILE_GOLDEN.glob("*.skill"))
EXAMPLES = sorted([*ROOT.glob("examples/*.skill"), *ROOT.glob("examples/metaworld/*.skill")])


def _run(args: list[str], cwd: Path) -> tuple[int, str, str]:
    old = Path.cwd()
    os.chdir(cwd)
    try:
        result = CliRunner().invoke(cli, args, catch_exceptions=False)
    finally:
        os.chdir(old)
    return result.exit_code, result.stdout, result.stderr


def tree_nodes(xml: str) -> int:
    """Nodes inside the ``<BehaviorTree>`` elements of a file."""
    root = etree.fromstring(xml.encode("utf-8"))
    return sum(len(list(tree.iter())) - 1 for tree in root.iter("BehaviorTree"))


def _main(case: Path) -> list[str]:
    m = re.match(r"#\s*main:\s*(\w+)", case.read_text(encoding="utf-8").split("\n", 1)[0])
    return ["--main", m.group(1)] if m else []


@pytest.mark.parametrize("case", CASES, ids=lambda p: p.stem)
def test_O0_is_byte_identical_to_the_compile_goldens(case: Path) -> None:
    code, out, err = _run(["compile", "-O0", case.name, *_main(case)], case.parent)
    assert code == 0, err
    assert out == case.with_suffix(".xml").read_text(encoding="utf-8")


@pytest.mark.parametrize("case", CASES + EXAMPLES, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_optimised_xml_loads_in_the_runtime(case: Path) -> None:
    """The -O1/-O2 XML passes every load check of the executor (BT.CPP's rules)."""
    _, reference, _ = _run(["compile", case.name, *_main(case)], case.parent)
    for level in ("-O1", "-O2"):
        code, out, err = _run(["compile", level, case.name, *_main(case)], case.parent)
        assert code == 0, err
        assert tree_nodes(out) <= tree_nodes(reference)
        doc = parse_string(out)
        world = make_world("scripted", leaves=doc.declared_leaves())
        for tree_id in doc.trees:
            build_tree(doc, world, main=tree_id)


@pytest.mark.parametrize("case", EXAMPLES, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_O0_is_the_default_for_the_examples(case: Path) -> None:
    assert _run(["compile", case.name], case.parent) == _run(
        ["compile", "-O0", case.name], case.parent
    )


def test_dump_ir_after_writes_skill_source_to_stderr(tmp_path: Path) -> None:
    (tmp_path / "t.skill").write_text(
        "action x()\naction y()\ntask t {\n    sequence { x(); y() }\n}\n", encoding="utf-8"
    )
    code, out, err = _run(["compile", "-O1", "--dump-ir-after", "flatten", "t.skill"], tmp_path)
    assert code == 0
    assert out == _run(["compile", "-O1", "t.skill"], tmp_path)[1]
    assert err.startswith("# ---- after flatten (round 1)\n# ---- module t.skill\n")
    assert "task t {\n    x()\n    y()\n}\n" in err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["-O3"], "3 is not in the range"),
        (["-O1", "--dump-ir-after", "merge_subtrees"], "that pass runs at -O2"),
        (["--dump-ir-after", "flatten"], "that pass runs at -O1"),
        (["-O2", "--dump-ir-after", "inline"], "'inline' is not one of"),
    ],
)
def test_usage_errors(args: list[str], message: str, tmp_path: Path) -> None:
    (tmp_path / "t.skill").write_text("action x()\ntask t { x() }\n", encoding="utf-8")
    code, _, err = _run(["compile", *args, "t.skill"], tmp_path)
    assert code == 2
    assert message in err


def test_main_survives_drop_unused(tmp_path: Path) -> None:
    (tmp_path / "t.skill").write_text(
        "action x()\naction y()\nskill helper() { x(); y() }\ntask t { x() }\n",
        encoding="utf-8",
    )
    _, out, _ = _run(["compile", "-O1", "t.skill"], tmp_path)
    assert 'ID="helper"' not in out
    code, out, err = _run(["compile", "-O1", "--main", "helper", "t.skill"], tmp_path)
    assert code == 0, err
    assert 'main_tree_to_execute="helper"' in out and '<BehaviorTree ID="helper">' in out


def test_O2_without_pyeda_is_a_one_line_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A base install has no pyeda: -O2 fails (exit 1) and says what to do; -O1 still works."""
    (tmp_path / "t.skill").write_text(
        "condition a()\naction x()\ntask t { check a() or a()\n x() }\n", encoding="utf-8"
    )
    monkeypatch.setitem(sys.modules, "pyeda.inter", None)  # the import raises ImportError
    code, out, err = _run(["compile", "-O2", "t.skill", "-o", "t.xml"], tmp_path)
    assert code == 1
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("Error: -O2 needs pyeda")
    assert "pip install 'skillc[learn]'" in err and "-O1" in err
    assert not (tmp_path / "t.xml").exists()
    code, out, err = _run(["compile", "-O1", "t.skill"], tmp_path)
    assert code == 0, err
    assert "<BehaviorTree" in out


def test_O2_without_pyeda_in_a_fresh_process(tmp_path: Path) -> None:
    """The same through the real entry point, with pyeda blocked before anything imports it."""
    (tmp_path / "t.skill").write_text("condition a()\ntask t { check a() }\n", encoding="utf-8")
    code = (
        "import sys; sys.modules['pyeda'] = None; sys.modules['pyeda.inter'] = None\n"
        "from skillc.compiler.apps.cli import main\n"
        "sys.argv = ['skillc'] + sys.argv[1:]\n"
        "main()\n"
    )
    run = subprocess.run([sys.executable, "-c", code, "compile", "-O2", str(tmp_path / "t.skill")],
                         capture_output=True, text=True, timeout=120, check=False)
    assert run.returncode == 1
    assert run.stdout == ""
    assert run.stderr.splitlines() == [
        "Error: -O2 needs pyeda for the minimize_conditions pass, and pyeda is not installed: "
        "pip install 'skillc[learn]', or use -O1"
    ]
