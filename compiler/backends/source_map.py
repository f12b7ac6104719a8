"""Source maps: every element of the compiled XML → the statement it came from.

``skillc compile --source-map OUT.map.json`` writes one.  Each node of the main tree,
as BehaviorTree.CPP instantiates it (subtrees expanded, depth first), gets its UID
and its path the way BehaviorTree.CPP 4 (and Groot2, and skillc's runtime) number
and name them: UIDs from 1 in creation order; a path is the node's name, with
``::UID`` when it has no ``name`` attribute, under its subtree's path
(``transfer::2/MoveTo::3/Fallback::4``).  Every element of every ``<BehaviorTree>``
is also listed by its position (``tree`` ID and child ``index`` path), main tree or
not.  An element that no statement produced by itself (the Sequence of a statement
list, the inner nodes of a primitive or an ``until``) maps to the nearest statement
that contains it.  Through -O1/-O2 the map follows the optimised program: inlined
and merged statements keep the origin of the source they were written in.
"""

from __future__ import annotations

from typing import Any

from lxml import etree

from .. import ir
from ..diagnostics import DiagnosticSink
from ..typecheck import Scope, build_scope
from .btcpp_xml import Origins, emit_xml

FORMAT = "skillc-source-map/1"


def _where(origin: ir.Origin | None) -> dict[str, Any] | None:
    if origin is None or not origin.line:
        return None
    return {
        "file": origin.source,
        "line": origin.line,
        "col": origin.col,
        "end_line": origin.end_line,
        "end_col": origin.end_col,
    }


def source_map(
    program: ir.Program, scope: Scope | None, main: str | None, xml: str | None = None
) -> dict[str, Any]:
    """The source map of ``program`` compiled with ``main`` (a JSON-ready dict).

    ``program`` is the program that was lowered (the optimised one at -O1/-O2);
    ``xml``, when given, is checked to be the text this lowering gives.
    """
    if scope is None:
        scope = build_scope(program, DiagnosticSink())
    origins: Origins = []
    text = emit_xml(program, scope, main, origins).decode("utf-8")
    if xml is not None and xml != text:
        raise ValueError("the XML is not the one this program compiles to")
    where: dict[tuple[str, tuple[int, ...]], dict[str, Any]] = {}
    for element, origin in origins:  # the outermost statement comes last: it wins
        found = _where(origin)
        if found is None:
            continue
        key = _position(element)
        if key is not None:
            where[key] = found
    root = etree.fromstring(text.encode("utf-8"))
    trees: dict[str, Any] = {str(t.get("ID")): t for t in root if t.tag == "BehaviorTree"}
    elements: list[dict[str, Any]] = []
    for tree_id, tree in trees.items():
        for element in tree.iter():
            if element is tree or not isinstance(element.tag, str):
                continue
            key = _position(element)
            assert key is not None
            elements.append(
                {"tree": tree_id, "index": list(key[1]), "tag": element.tag, **_inherited(key, where)}
            )
    nodes: list[dict[str, Any]] = []
    if main is not None and main in trees:
        _instantiate(trees, main, "", nodes, where)
    return {
        "format": FORMAT,
        "main": main,
        "trees": {tid: where.get((tid, ())) for tid in trees},
        "nodes": nodes,
        "elements": elements,
    }


def _position(element: Any) -> tuple[str, tuple[int, ...]] | None:
    """(BehaviorTree ID, child indices from it) of an element of the document."""
    index: list[int] = []
    current = element
    while current is not None and current.tag != "BehaviorTree":
        parent = current.getparent()
        if parent is None:
            return None
        index.append([c for c in parent if isinstance(c.tag, str)].index(current))
        current = parent
    if current is None:
        return None
    return (current.get("ID"), tuple(reversed(index)))


def _inherited(
    key: tuple[str, tuple[int, ...]], where: dict[tuple[str, tuple[int, ...]], dict[str, Any]]
) -> dict[str, Any]:
    tree, index = key
    for n in range(len(index), -1, -1):
        found = where.get((tree, index[:n]))
        if found is not None:
            return found
    return {"file": None, "line": 0, "col": 0, "end_line": 0, "end_col": 0}


def _instantiate(
    trees: dict[str, Any],
    tree_id: str,
    prefix: str,
    nodes: list[dict[str, Any]],
    where: dict[tuple[str, tuple[int, ...]], dict[str, Any]],
) -> None:
    """BehaviorTree.CPP's creation order: depth first, a SubTree's tree right after it."""
    root = next(c for c in trees[tree_id] if isinstance(c.tag, str))
    stack: list[tuple[Any, str, tuple[int, ...], str]] = [(root, prefix, (0,), tree_id)]
    while stack:
        element, pre, index, tid = stack.pop()
        uid = len(nodes) + 1
        kind = element.get("ID") if element.tag == "SubTree" else element.tag
        name = element.get("name") or kind
        path = pre + name + (f"::{uid}" if name == kind else "")
        nodes.append(
            {"uid": uid, "path": path, "tree": tid, "index": list(index), "tag": element.tag,
             **_inherited((tid, index), where)}
        )
        if element.tag == "SubTree" and kind in trees:
            child = next(c for c in trees[kind] if isinstance(c.tag, str))
            stack.append((child, path + "/", (0,), kind))
            continue
        kids = [c for c in element if isinstance(c.tag, str)]
        for i in range(len(kids) - 1, -1, -1):
            stack.append((kids[i], pre, (*index, i), tid))


def lookup(source_map: dict[str, Any], *, uid: int | None = None, path: str | None = None) -> dict[str, Any] | None:
    """The node of a source map with this UID or BT.CPP path (None when there is none)."""
    for node in source_map.get("nodes", []):
        if (uid is not None and node["uid"] == uid) or (path is not None and node["path"] == path):
            return dict(node)
    return None
