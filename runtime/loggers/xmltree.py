"""The instantiated tree as BehaviorTree.CPP sees it: UIDs, paths, and its logger's XML.

BT.CPP numbers the nodes of a tree as it instantiates them (``Tree::getUID``,
starting at 1): depth first, in document order, and a ``<SubTree>`` node is
followed at once by the nodes of the tree it calls.  :func:`tree_nodes` walks a
document's elements in that order, next to our loader's nodes (which are built
in the same order), and gives each node its UID, registration name and full
path.  :func:`logger_xml` writes the XML that BT.CPP's ``WriteTreeToXML(tree,
add_metadata=true, add_builtin_models=true)`` writes into the header of a
``FileLogger2`` file: one ``<BehaviorTree>`` per subtree *instance* with a
``_fullpath``, every node with its ``_uid``, then the ``<TreeNodesModel>``.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, replace
from typing import Any

from lxml import etree

from ...compiler.btcpp.nodes import (
    BUILTIN_NODES,
    EXPLICIT_TAGS,
    POST_CONDITIONS,
    PRE_CONDITIONS,
    SUBTREE,
)
from ..nodes.base import Node
from ..tree import Tree
from .observer import walk


@dataclass(frozen=True, slots=True)
class NodeInfo:
    """One instantiated node: where it comes from and what BT.CPP calls it."""

    uid: int
    node: Node | None
    """The runtime node (None for :func:`document_nodes`)."""
    element: Any
    """The lxml element of the node in the document."""
    registration: str
    """The registration ID (``Sequence``, ``move_to``, or ``SubTree``)."""
    category: str
    """Control, Decorator, Action, Condition or SubTree."""
    subtree: str
    """The ``_fullpath`` of the subtree instance the node belongs to ("" for the main tree)."""
    called: str | None = None
    """For a SubTree node: the ID of the tree it calls."""
    parent: int = 0
    """The UID of the parent node (0 for the root)."""
    path: str = ""
    """BT.CPP's full path of the node (``config.path``: ``S::3/Fallback::4``)."""

    @property
    def name(self) -> str:
        """The instance name (the ``name`` attribute, else the registration ID)."""
        return str(self.element.get("name") or self.called or self.registration)

    def attributes(self) -> dict[str, str]:
        """The node's ports and scripts as written (reserved attributes left out)."""
        keep = set(PRE_CONDITIONS) | set(POST_CONDITIONS)
        return {k: v for k, v in self.element.attrib.items()
                if k not in ("name", "ID") and (not k.startswith("_") or k in keep)}


def _elements(el: Any) -> list[Any]:
    return [c for c in el if isinstance(c.tag, str)]


def _root_element(doc: Any, tree_id: str) -> Any:
    return _elements(doc.trees[tree_id].element)[0]


def _category(doc: Any, registration: str, tag: str) -> str:
    spec = BUILTIN_NODES.get(registration)
    if spec is not None:
        return str(spec.category)
    model = doc.models.get(registration)
    if model is not None:
        return str(model.kind)
    return tag if tag in EXPLICIT_TAGS else "Action"


def _path(prefix: str, name: str | None, type_id: str, uid: int) -> str:
    """BT.CPP's ``config.path``: a node named as its type gets ``::UID``."""
    instance = name or type_id
    return prefix + instance + (f"::{uid}" if instance == type_id else "")


def document_nodes(doc: Any, main: str) -> Iterator[NodeInfo]:
    """The nodes tree ``main`` of ``doc`` instantiates, in UID order (``node`` is None)."""
    uid = 0
    stack: list[tuple[Any, str, int]] = [(_root_element(doc, main), "", 0)]
    while stack:
        el, subtree, parent = stack.pop()
        uid += 1
        tag = str(el.tag)
        prefix = subtree + "/" if subtree else ""
        if tag == SUBTREE:
            called = str(el.get("ID"))
            path = _path(prefix, el.get("name"), called, uid)
            yield NodeInfo(uid, None, el, SUBTREE, SUBTREE, subtree, called, parent, path)
            stack.append((_root_element(doc, called), path, uid))
            continue
        registration = str(el.get("ID")) if tag in EXPLICIT_TAGS else tag
        yield NodeInfo(uid, None, el, registration, _category(doc, registration, tag), subtree,
                       None, parent, _path(prefix, el.get("name"), registration, uid))
        stack.extend((c, subtree, uid) for c in reversed(_elements(el)))


def tree_nodes(doc: Any, tree: Tree) -> list[NodeInfo]:
    """Every node of ``tree`` (built from ``doc``) with its UID, in UID order."""
    nodes = list(walk(tree.root))
    out: list[NodeInfo] = []
    for node, info in zip(nodes, document_nodes(doc, tree.main), strict=False):
        out.append(replace(info, node=node))
    if len(out) != len(nodes):
        raise ValueError(f"the document has {len(out)} nodes where the tree has {len(nodes)}")
    return out


def _model_ports(doc: Any, registration: str) -> list[tuple[str, str, str | None, str | None]]:
    """(tag, name, type, default) of a node type's ports, as BT.CPP's manifest lists them."""
    spec = BUILTIN_NODES.get(registration)
    if spec is not None:
        return [(f"{p.direction}_port", p.name, p.type, p.default) for p in spec.ports]
    model = doc.models.get(registration)
    if model is None:
        return []
    return [(f"{p.direction}_port", p.name, p.type, p.default) for p in model.ports.values()]


def logger_xml(doc: Any, infos: list[NodeInfo]) -> str:
    """The XML BT.CPP's FileLogger2 puts in its header, for the tree of ``infos``."""
    root = etree.Element("root", BTCPP_format="4")
    trees: dict[str, Any] = {}
    parents: dict[int, Any] = {}
    plain = {i.uid for i in infos if i.registration != SUBTREE}
    for info in infos:
        holder = trees.get(info.subtree)
        if holder is None:
            holder = etree.SubElement(root, "BehaviorTree", ID=_enclosing_tree(info.element),
                                      _fullpath=info.subtree)
            trees[info.subtree] = holder
        # a subtree's root goes into its own <BehaviorTree>, not under the SubTree node
        parent = parents.get(info.parent) if info.parent in plain else None
        if parent is None:
            parent = holder
        if info.registration == SUBTREE:
            el = etree.SubElement(parent, SUBTREE, ID=info.called or "")
            el.set("_fullpath", info.path)
        else:
            el = etree.SubElement(parent, info.registration, name=info.name)
        el.set("_uid", str(info.uid))
        for key, value in sorted(info.attributes().items()):
            el.set(key, value)
        parents[info.uid] = el
    models = etree.SubElement(root, "TreeNodesModel")
    used = sorted({i.registration for i in infos} | set(doc.models))
    for registration in used:
        if registration == SUBTREE or (registration in doc.trees and registration not in doc.models):
            continue
        category = _category(doc, registration, "Action")
        model = etree.SubElement(models, category, ID=registration)
        for tag, name, type_name, default in _model_ports(doc, registration):
            port = etree.SubElement(model, tag, name=name)
            if type_name:
                port.set("type", type_name)
            if default is not None:
                port.set("default", default)
    etree.indent(root, space="    ")
    return etree.tostring(root, encoding="unicode")


def _enclosing_tree(el: Any) -> str:
    while el is not None and el.tag != "BehaviorTree":
        el = el.getparent()
    return str(el.get("ID")) if el is not None else ""
