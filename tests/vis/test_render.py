"""``skillc render`` and ``skillc run --render``: SVG pictures whose nodes are the tree's."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner
from lxml import etree
from skillc.compiler.apps.cli import cli
from skillc.compiler.apps.run import load_program
from skillc.compiler.btcpp.xml_io import safe_parser
from skillc.runtime.loggers.xmltree import document_nodes

pytest.importorskip("graphviz")
if __import__("shutil").which("dot") is None:
    pytest.skip("Graphviz's dot is not installed", allow_module_level=True)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
FILES = sorted(p for p in EXAMPLES.rglob("*") if p.suffix in (".skill", ".xml")
               and "sweeps" not in p.parts)
SVG = "{http://www.w3.org/2000/svg}"


def svg_nodes(path: Path) -> dict[str, tuple[str, str]]:
    """Graphviz node name -> (its class attribute, its text), from the SVG."""
    root = etree.fromstring(path.read_bytes(), safe_parser())
    out = {}
    for g in root.iter(f"{SVG}g"):
        classes = (g.get("class") or "").split()
        if "node" in classes:
            title = g.find(f"{SVG}title")
            text = "\n".join(t.text or "" for t in g.iter(f"{SVG}text"))
            out[title.text] = (g.get("class"), text)
    return out


@pytest.mark.parametrize("source", FILES, ids=lambda p: str(p.relative_to(EXAMPLES)))
def test_every_example_renders_its_nodes(source: Path, tmp_path: Path) -> None:
    out = tmp_path / "tree.svg"
    result = CliRunner().invoke(cli, ["render", str(source), "-o", str(out)])
    assert result.exit_code == 0, result.output
    drawn = svg_nodes(out)
    doc, _, _ = load_program(source, episodes=False)
    if doc.main_tree_to_execute is None and len(doc.trees) > 1:
        expected = {f"t{i}_n{info.uid}": info for i, tree_id in enumerate(sorted(doc.trees))
                    for info in document_nodes(doc, tree_id)}
    else:
        expected = {f"n{info.uid}": info for info in document_nodes(doc, doc.main_tree())}
    assert set(drawn) == set(expected)
    for name, info in expected.items():
        classes, text = drawn[name]
        assert info.category.lower() in classes.split()
        assert (info.called or info.registration) in text


def test_collapsed_subtrees_hide_the_called_trees(tmp_path: Path) -> None:
    out = tmp_path / "tree.svg"
    result = CliRunner().invoke(cli, ["render", str(EXAMPLES / "sim_card.skill"), "-o",
                                      str(out), "--collapse"])
    assert result.exit_code == 0, result.output
    doc, _, _ = load_program(EXAMPLES / "sim_card.skill", episodes=False)
    infos = list(document_nodes(doc, doc.main_tree()))
    top = {f"n{i.uid}" for i in infos if i.subtree == ""}
    assert set(svg_nodes(out)) == top


def test_dot_output_is_deterministic(tmp_path: Path) -> None:
    outs = [tmp_path / "a.dot", tmp_path / "b.dot"]
    for out in outs:
        assert CliRunner().invoke(cli, ["render", str(EXAMPLES / "ffc.skill"), "-o",
                                        str(out)]).exit_code == 0
    assert outs[0].read_text() == outs[1].read_text()
    assert "cluster_" in outs[0].read_text()


def test_unknown_format_is_a_usage_error(tmp_path: Path) -> None:
    result = CliRunner().invoke(cli, ["render", str(EXAMPLES / "ffc.skill"), "-o",
                                      str(tmp_path / "x.pdf")])
    assert result.exit_code == 2


def test_run_render_colours_statuses_and_the_failing_path(tmp_path: Path) -> None:
    outcomes = tmp_path / "outcomes.txt"
    outcomes.write_text("exists: FAILURE\n")
    out = tmp_path / "run.dot"
    result = CliRunner().invoke(cli, ["run", str(EXAMPLES / "sim_card.skill"), "--world",
                                      "scripted", "--outcomes", str(outcomes), "--render",
                                      str(out)])
    assert result.exit_code == 1, result.output  # exists fails: the task fails
    dot = out.read_text()
    assert "FAILURE" in dot.splitlines()[1]  # the title says how the run ended
    failing = [line for line in dot.splitlines() if "penwidth=3" in line]
    # the root, the first transfer call and down to the failed condition
    assert any(line.strip().startswith("n1 ") for line in failing)
    assert any("exists" in line and "#ef9a9a" in line for line in failing)
    assert any("n1 -> n2" in line for line in failing)


def test_live_view_draws_the_run_with_its_statuses(tmp_path: Path) -> None:
    from skillc.compiler.apps.teach.liveview import LiveView
    from skillc.runtime.loader import build_tree
    from skillc.runtime.worlds.scripted import ScriptedWorld

    doc, _, _ = load_program(EXAMPLES / "sim_card.skill", episodes=False)
    view = LiveView()
    assert view.picture_svg() is None  # nothing ran yet
    world = ScriptedWorld(doc.declared_leaves(), {})
    assert view.run(build_tree(doc, world), world, speed=0.0, document=doc).ok
    svg = view.picture_svg()
    assert svg is not None
    path = tmp_path / "live.svg"
    path.write_bytes(svg)
    drawn = svg_nodes(path)
    assert set(drawn) == {f"n{i.uid}" for i in document_nodes(doc, doc.main_tree())}
    assert b"#a5d6a7" in svg  # SUCCESS green
