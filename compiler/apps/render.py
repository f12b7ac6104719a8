"""``skillc render``: draw a tree as BehaviorTree people expect, with Graphviz.

Shapes follow Groot's conventions: a control is a rounded box with its symbol
(``→`` Sequence, ``?`` Fallback, ``⇉`` Parallel…), a decorator an octagon, an
action a plain box, a condition an ellipse, a SubTree call a folder; a called
tree is drawn as a cluster (``--collapse``: the folder alone).  The Graphviz
node of a tree node is named ``n<UID>``, with BT.CPP's UIDs (the same as in a
``.btlog``), so a picture and a log name nodes alike.  With statuses (a run's
last state: :func:`render_graph`'s ``statuses``) each node is filled with its
colour and the failing path is drawn bold red.  Output is deterministic: the
same tree gives the same ``.dot``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

if TYPE_CHECKING:
    import graphviz
    from skillc.runtime.loggers.xmltree import NodeInfo
    from skillc.runtime.status import Status

FORMATS = ("svg", "png", "dot")

_SYMBOLS = {
    "Sequence": "→", "SequenceWithMemory": "→*", "AsyncSequence": "→",
    "ReactiveSequence": "⟳→", "Fallback": "?", "AsyncFallback": "?",
    "ReactiveFallback": "⟳?", "Parallel": "⇉", "ParallelAll": "⇉",
    "IfThenElse": "if", "WhileDoElse": "while",
}

_STYLE: dict[str, dict[str, str]] = {
    "Control": {"shape": "box", "style": "rounded,filled", "fillcolor": "#e3ecfa"},
    "Decorator": {"shape": "octagon", "style": "filled", "fillcolor": "#f3e5f5"},
    "Action": {"shape": "box", "style": "filled", "fillcolor": "#ffffff"},
    "Condition": {"shape": "ellipse", "style": "filled", "fillcolor": "#fffde7"},
    "SubTree": {"shape": "folder", "style": "filled", "fillcolor": "#e0f2f1"},
}

STATUS_COLOURS = {
    "RUNNING": "#ffcc80", "SUCCESS": "#a5d6a7", "FAILURE": "#ef9a9a", "SKIPPED": "#cfd8dc",
}
"""Fill colour of a node by its status (IDLE keeps the kind's colour)."""

_FAIL_EDGE = {"color": "#c62828", "penwidth": "3"}


def node_label(info: NodeInfo) -> str:
    """The text of a node: symbol and ID, the name when it differs, then the ports."""
    head = info.called if info.called is not None else info.registration
    symbol = _SYMBOLS.get(info.registration)
    lines = [f"{symbol} {head}" if symbol else head]
    name = info.element.get("name")
    if name and name != head:
        lines.append(f'"{name}"')
    for key, value in sorted(info.attributes().items()):
        lines.append(f"{key}: {value}")
    return "\n".join(lines)


def _failing_path(infos: list[NodeInfo], statuses: Mapping[int, Status]) -> set[int]:
    """UIDs from the root down every child that failed, while the parent failed too."""
    children: dict[int, list[int]] = {}
    for info in infos:
        children.setdefault(info.parent, []).append(info.uid)
    path: set[int] = set()
    stack = [uid for uid in children.get(0, []) if _word(statuses.get(uid)) == "FAILURE"]
    while stack:
        uid = stack.pop()
        path.add(uid)
        stack.extend(c for c in children.get(uid, []) if _word(statuses.get(c)) == "FAILURE")
    return path


def _word(status: Any) -> str | None:
    return None if status is None else str(getattr(status, "value", status))


def render_graph(infos: Iterable[NodeInfo], *, title: str = "", collapse: bool = False,
                 statuses: Mapping[int, Status] | None = None,
                 last_tick: Mapping[int, Status] | None = None,
                 prefix: str = "") -> graphviz.Digraph:
    """The Graphviz graph of a tree's nodes (:func:`document_nodes` order).

    ``statuses`` colour the nodes (by UID); the failing path follows the
    FAILURE statuses of ``last_tick`` (default: ``statuses``).  Graphviz names
    the nodes ``<prefix>n<UID>``.
    """
    import graphviz

    nodes = list(infos)
    statuses = statuses or {}
    failing = _failing_path(nodes, statuses if last_tick is None else last_tick)
    graph = graphviz.Digraph(f"{prefix}tree", graph_attr={
        "rankdir": "TB", "ordering": "out", "fontname": "Helvetica", "label": title,
        "labelloc": "t", "nodesep": "0.3", "ranksep": "0.45",
    }, node_attr={"fontname": "Helvetica", "fontsize": "11", "margin": "0.12,0.06"},
        edge_attr={"arrowhead": "none", "color": "#546e7a"})
    by_uid = {info.uid: info for info in nodes}
    hidden: set[int] = set()
    clusters: dict[int, graphviz.Digraph] = {}  # SubTree UID -> cluster of the called tree

    def container(info: NodeInfo) -> graphviz.Digraph:
        # the cluster of the nearest SubTree call above the node, else the graph
        parent = by_uid.get(info.parent)
        while parent is not None:
            if parent.registration == "SubTree" and parent.uid in clusters:
                return clusters[parent.uid]
            parent = by_uid.get(parent.parent)
        return graph

    for info in nodes:
        if info.parent in hidden or (collapse and _under_subtree(info, by_uid)):
            hidden.add(info.uid)
            continue
        attrs = dict(_STYLE.get(info.category, _STYLE["Action"]))
        word = _word(statuses.get(info.uid))
        if word in STATUS_COLOURS:
            attrs["fillcolor"] = STATUS_COLOURS[word]
        if info.uid in failing:
            attrs.update(color=_FAIL_EDGE["color"], penwidth=_FAIL_EDGE["penwidth"])
        tooltip = info.path + (f" [{word}]" if word else "")
        container(info).node(f"{prefix}n{info.uid}", node_label(info), tooltip=tooltip,
                             **{"class": f"{info.category.lower()} uid-{info.uid}"}, **attrs)
        if info.parent:
            edge = dict(_FAIL_EDGE) if info.uid in failing else {}
            graph.edge(f"{prefix}n{info.parent}", f"{prefix}n{info.uid}", **edge)
        if info.registration == "SubTree" and not collapse:
            cluster = graphviz.Digraph(f"cluster_{prefix}{info.uid}", graph_attr={
                "label": f"{info.called} ({info.path})", "style": "rounded,dashed",
                "color": "#78909c", "fontsize": "10"})
            clusters[info.uid] = cluster
    # nested clusters are added innermost first, so that each contains its own
    for uid in sorted(clusters, reverse=True):
        owner = container(by_uid[uid])
        owner.subgraph(clusters[uid])
    return graph


def _under_subtree(info: NodeInfo, by_uid: Mapping[int, NodeInfo]) -> bool:
    parent = by_uid.get(info.parent)
    return parent is not None and parent.registration == "SubTree"


def write_picture(graph: graphviz.Digraph, out: Path) -> None:
    """Write ``graph`` to ``out`` in the format its suffix names (svg, png or dot)."""
    from ..fileio import write_atomically

    fmt = out.suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        raise ValueError(f"{out}: unknown picture format '.{fmt}' (use .svg, .png or .dot)")
    data = graph.source.encode("utf-8") if fmt == "dot" else graph.pipe(format=fmt)
    write_atomically(out, data)


def render_document(doc: Any, main: str | None, out: Path, *, collapse: bool = False,
                    title: str = "") -> None:
    """Draw tree ``main`` (default: the document's main tree) of ``doc`` into ``out``."""
    import graphviz
    from skillc.runtime.loggers.xmltree import document_nodes

    if main is not None or doc.main_tree_to_execute is not None or len(doc.trees) == 1:
        tree_id = doc.main_tree(main)
        graph = render_graph(document_nodes(doc, tree_id), title=title or tree_id,
                             collapse=collapse)
    else:  # a library: every tree, each in a frame of its own, named t<i>_n<UID>
        graph = graphviz.Digraph("library", graph_attr={"label": title, "labelloc": "t",
                                                        "fontname": "Helvetica"})
        for index, tree_id in enumerate(sorted(doc.trees)):
            part = render_graph(document_nodes(doc, tree_id), title=tree_id, collapse=collapse,
                                prefix=f"t{index}_")
            part.name = f"cluster_t{index}"
            part.graph_attr.update(style="rounded", color="#b0bec5")
            graph.subgraph(part)
    write_picture(graph, out)


def render_run(tracker: Any, out: Path, *, title: str = "", collapse: bool = False) -> None:
    """Draw a run's last state (a :class:`~skillc.runtime.loggers.statuses.StatusTracker`)."""
    graph = render_graph(tracker.infos, title=title, collapse=collapse,
                         statuses=tracker.statuses(), last_tick=tracker.statuses(tracker.tick))
    write_picture(graph, out)


def _load(file: Path, include: tuple[Path, ...]) -> Any:
    """The document of FILE: parsed (.xml) or compiled (.skill); exits with the diagnostics."""
    from skillc.runtime.loader import parse_file, parse_string

    if not file.exists():
        click.echo(f"{file}: error: no such file", err=True)
        raise SystemExit(1)
    if file.suffix != ".skill":
        return parse_file(file)
    from ..api import compile_path  # lazy: the compiler is heavy

    result = compile_path(file, include=include)
    if not result.ok or result.xml is None:
        click.echo(result.render(), err=True)
        raise SystemExit(1)
    return parse_string(result.xml, source=f"{file} (compiled)")


@click.command("render")
@click.argument("file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("-o", "--output", "out", required=True, type=click.Path(dir_okay=False,
              path_type=Path), help="the picture to write: .svg, .png or .dot")
@click.option("--main", "main_tree", metavar="TREE", help="the tree to draw (default: the main one)")
@click.option("--collapse", is_flag=True, help="draw SubTree calls as one node, not as clusters")
@click.option("-I", "include", multiple=True, type=click.Path(path_type=Path, file_okay=False),
              metavar="DIR", help="search DIR for the imports of a .skill file (repeatable)")
def render_command(file: Path, out: Path, main_tree: str | None, collapse: bool,
                   include: tuple[Path, ...]) -> None:
    """Draw FILE (.skill or .xml) as a tree picture (Graphviz's dot must be installed)."""
    from skillc.runtime.errors import LoadError

    if out.suffix.lstrip(".").lower() not in FORMATS:
        raise click.BadParameter(f"'{out.suffix}': use .svg, .png or .dot", param_hint="'-o'")
    try:
        doc = _load(file, include)
        if main_tree is not None and doc.trees and main_tree not in doc.trees:
            raise click.BadParameter(f"no tree '{main_tree}' in {file}", param_hint="'--main'")
        render_document(doc, main_tree, out, collapse=collapse, title=file.name)
    except LoadError as exc:
        click.echo(exc.render(), err=True)
        raise SystemExit(1) from None
    except Exception as exc:  # graphviz.ExecutableNotFound and friends
        if type(exc).__name__ == "ExecutableNotFound":
            click.echo("error: Graphviz's `dot` is not installed (apt-get install graphviz)",
                       err=True)
            raise SystemExit(1) from None
        raise
