"""The live view's state: the library, the running tree and its statuses, the dialogue.

:class:`LiveView` is written by the thread that runs trees (``run``,
``set_library``, ``say``) and read by the HTTP server's threads
(``state``, ``library``); a lock guards it, and what readers get is an
immutable snapshot made on the writing thread, so a reader never walks a
tree that is being ticked.
"""

from __future__ import annotations

import threading
import time
from typing import Any

from skillc.runtime.executor import DEFAULT_MAX_TICKS, RunResult, run
from skillc.runtime.loader import Document, parse_string
from skillc.runtime.tree import Tree
from skillc.runtime.worlds.base import World

from .model import document_json, leaf_values, running_json
from .probe import StatusProbe

SNAPSHOT_INTERVAL = 0.05
"""Seconds of wall time between two snapshots of a running tree."""
LOG_LIMIT = 200
"""Dialogue lines kept."""


class _PacedWorld:
    """Forwards to a world; after each ``advance`` it updates the view and paces the run."""

    def __init__(self, world: World, view: LiveView, speed: float) -> None:
        self._world = world
        self._view = view
        self._speed = speed
        self._wall0 = time.monotonic()
        self._sim0 = world.sim_time()

    def __getattr__(self, name: str) -> Any:
        return getattr(self._world, name)

    def advance(self) -> None:
        self._world.advance()
        self._view._after_tick(self._world.sim_time())
        if self._speed > 0:
            due = (self._world.sim_time() - self._sim0) / self._speed
            wait = due - (time.monotonic() - self._wall0)
            if wait > 0:
                time.sleep(wait)


class LiveView:
    """What the live page shows; see the module docstring."""

    def __init__(self, title: str = "skillc live view") -> None:
        self.title = title
        self._lock = threading.Lock()
        self._version = 0
        self._library: dict[str, Any] = {"title": "", "main": None, "trees": []}
        self._library_version = 0
        self._run: dict[str, Any] | None = None
        self._history: list[dict[str, Any]] = []
        self._log: list[dict[str, str]] = []
        self._runs = 0
        # Written only by the running thread:
        self._tree: Tree | None = None
        self._probe: StatusProbe | None = None
        self._nodes: list[Any] = []
        self._label = ""
        self._last_snapshot = 0.0
        self._picture_nodes: list[Any] = []  # render.py's nodes of the last run, for the picture

    # ------------------------------------------------------------------ writers

    def set_library(self, xml: str | bytes, title: str = "") -> None:
        """Show the trees of an XML document as the library."""
        self.set_library_document(parse_string(xml, source=title or "<library>"), title)

    def set_library_document(self, doc: Document, title: str = "") -> None:
        """Show the trees of a parsed document as the library."""
        library = document_json(doc, title)
        with self._lock:
            self._library = library
            self._library_version += 1
            self._version += 1

    def say(self, who: str, text: str) -> None:
        """Add a line of dialogue (``who`` is ``you`` or ``robot``)."""
        with self._lock:
            self._log.append({"who": who, "text": text})
            del self._log[:-LOG_LIMIT]
            self._version += 1

    def run(
        self,
        tree: Tree,
        world: World,
        *,
        label: str = "",
        max_ticks: int = DEFAULT_MAX_TICKS,
        speed: float = 0.0,
        document: Document | None = None,
    ) -> RunResult:
        """Run ``tree`` like :func:`skillc.runtime.run`, showing its statuses as it ticks.

        ``speed`` is the real-time factor (1: one simulated second per second;
        0: as fast as possible); ``document`` gives the XML attributes shown on
        the nodes.
        """
        structure = running_json(tree.root, document)
        self._tree = tree
        self._label = label or tree.main
        self._nodes = list(tree.nodes())
        self._picture_nodes = _picture_nodes(document, tree)
        probe = StatusProbe(tree)
        self._probe = probe
        with self._lock:
            self._runs += 1
            self._run = {
                "label": self._label,
                "number": self._runs,
                "structure": structure,
                "tick": 0,
                "status": "RUNNING",
                "sim_time": world.sim_time(),
                "statuses": {},
                "values": {},
                "changes": 0,
                "seen": [],
            }
            self._version += 1
        status = "FAILURE"
        try:
            result = run(tree, _PacedWorld(world, self, speed), max_ticks)
            status = result.status.value
            return result
        finally:
            self._snapshot(status, world.sim_time())
            probe.detach()
            self._probe = None
            self._tree = None
            with self._lock:
                self._history.append({"label": self._label, "number": self._runs, "status": status})
                del self._history[:-LOG_LIMIT]
                self._version += 1

    def _after_tick(self, sim_time: float) -> None:
        now = time.monotonic()
        if now - self._last_snapshot >= SNAPSHOT_INTERVAL:
            self._last_snapshot = now
            self._snapshot("RUNNING", sim_time)

    def _snapshot(self, status: str, sim_time: float | None) -> None:
        probe, tree = self._probe, self._tree
        if probe is None or tree is None:
            return
        statuses = {n.path: probe.status_of(n) for n in self._nodes if id(n) in probe.last}
        values: dict[str, dict[str, str]] = {}
        for n in self._nodes:
            v = leaf_values(n)
            if v:
                values[n.path] = v
        with self._lock:
            if self._run is None:
                return
            self._run = {
                **self._run,
                "tick": tree.tick_count,
                "status": status,
                "statuses": statuses,
                "values": values,
                "changes": probe.changes,
                "seen": sorted(probe.seen),
            }
            if sim_time is not None:
                self._run["sim_time"] = sim_time
            self._version += 1

    # ------------------------------------------------------------------ readers

    def state(self) -> dict[str, Any]:
        """The page's polling answer: versions, the running tree, history and dialogue."""
        with self._lock:
            return {
                "title": self.title,
                "version": self._version,
                "library_version": self._library_version,
                "run": self._run,
                "history": list(self._history),
                "log": list(self._log),
            }

    def picture_svg(self) -> bytes | None:
        """The last run's tree drawn by ``skillc render``, coloured by its statuses (SVG).

        None before any run, for a run without a document, or without Graphviz.
        """
        with self._lock:
            run, nodes = self._run, self._picture_nodes
        if run is None or not nodes:
            return None
        from ...render import render_graph

        by_path = run["statuses"]
        statuses = {n.uid: by_path[n.node.path] for n in nodes if n.node.path in by_path}
        try:
            graph = render_graph(nodes, title=f"{run['label']} · {run['status']}",
                                 statuses=statuses)
            return bytes(graph.pipe(format="svg"))
        except Exception:  # graphviz (the binding or its dot) is missing: no picture
            return None

    def library(self) -> dict[str, Any]:
        """The library trees (fetched again when ``library_version`` changes)."""
        with self._lock:
            return {"version": self._library_version, **self._library}


def _picture_nodes(document: Document | None, tree: Tree) -> list[Any]:
    if document is None:
        return []
    from skillc.runtime.loggers.xmltree import tree_nodes

    try:
        return list(tree_nodes(document, tree))
    except (ValueError, KeyError, IndexError):  # a tree the walk cannot follow: no picture
        return []
