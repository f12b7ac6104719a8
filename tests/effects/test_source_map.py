"""Source maps (`skillc compile --source-map`): UIDs and paths as the runtime numbers them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.cli import cli
from skillc.runtime.loader import load_tree
from skillc.runtime.worlds import make_world

ROOT = Path(__file__).resolve().parents[2]


def _runtime_paths(xml: Path) -> list[str]:
    leaves = {}
    text = xml.read_text()
    import re

    for kind, name in re.findall(r"<(Action|Condition) ID=\"(\w+)\"", text):
        leaves[name] = kind.lower()
    tree = load_tree(xml, make_world("scripted", leaves=leaves))
    out: list[str] = []
    stack = [tree.root]
    while stack:
        node = stack.pop()
        out.append(node.path)
        stack.extend(reversed(node.children_nodes()))
    return out


@pytest.mark.parametrize("level", ["-O0", "-O1"])
def test_source_map_numbers_nodes_as_the_runtime(tmp_path: Path, level: str) -> None:
    xml, mapping = tmp_path / "t.xml", tmp_path / "t.map.json"
    result = CliRunner().invoke(
        cli, ["compile", str(ROOT / "examples" / "sim_card.skill"), level, "-o", str(xml),
              "--source-map", str(mapping)],
        catch_exceptions=False,
    )
    assert result.exit_code == 0, result.stderr
    data = json.loads(mapping.read_text())
    assert data["main"] == "sim_card_assembly"
    nodes = data["nodes"]
    assert [n["uid"] for n in nodes] == list(range(1, len(nodes) + 1))
    assert [n["path"] for n in nodes] == _runtime_paths(xml)
    by_path = {n["path"]: n for n in nodes}
    first = by_path["transfer::2"]
    assert (Path(first["file"]).name, first["line"], first["col"]) == ("sim_card.skill", 7, 5)
    assert all(n["file"] and n["line"] > 0 for n in nodes)
    assert all(e["file"] for e in data["elements"])


def test_source_map_does_not_change_the_xml(tmp_path: Path) -> None:
    source = str(ROOT / "examples" / "transfer.skill")
    plain = CliRunner().invoke(cli, ["compile", source], catch_exceptions=False)
    mapped = CliRunner().invoke(
        cli, ["compile", source, "--source-map", str(tmp_path / "m.json")], catch_exceptions=False
    )
    assert plain.exit_code == mapped.exit_code == 0
    assert plain.stdout == mapped.stdout
    data = json.loads((tmp_path / "m.json").read_text())
    assert data["main"] is None and data["nodes"] == [] and data["elements"]
