"""What ``skillc run`` can show of a run besides its summary.

``--btlog`` (BT.CPP's FileLogger2 file for Groot2), ``--render`` (a picture
of the last state), ``--tree`` (the console tree), ``--watch`` (hot reload)
and the blackboard records of ``--trace``.  :class:`RunViews` attaches them to
the tree before the run and finishes them after it.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click
from skillc.runtime.executor import RunResult
from skillc.runtime.tree import Tree
from skillc.runtime.worlds.base import World


@dataclass
class RunViews:
    """The views a run asked for; :meth:`attach` before the run, :meth:`finish` after."""

    btlog: Path | None = None
    render: Path | None = None
    tree: bool = False
    trace: bool = False
    """Record the blackboard's changes into the trace (``--trace-blackboard``)."""
    watch: Path | None = None
    reload: Callable[[], Any] | None = None
    """Loads the watched file again (raises ReloadRefused); needed with ``watch``."""
    pace: float | None = None
    """Real-time factor to run at (``--watch`` without ``--live``: time to edit); 0: no pacing."""

    def __post_init__(self) -> None:
        self._writer: Any = None
        self._tracker: Any = None
        self._view: Any = None
        self._tracer: Any = None
        self._watcher: Any = None
        self._doc: Any = None

    @property
    def wanted(self) -> bool:
        """Whether any view needs the tree's hooks."""
        return bool(self.btlog or self.render or self.tree or self.trace or self.watch)

    def attach(self, tree: Tree, doc: Any, world: World) -> Tree:
        """The tree to run, with the views attached (the same tree when none is asked for)."""
        if not self.wanted:
            return tree
        from skillc.runtime.loggers.observer import hooked

        hooked_tree = hooked(tree)
        self._doc = doc
        if self.btlog is not None:
            from skillc.runtime.loggers.btlog import BtlogWriter

            try:
                self._writer = BtlogWriter(self.btlog, doc, hooked_tree)
            except (OSError, ValueError) as exc:
                raise click.ClickException(f"{self.btlog}: cannot write the log: {exc}") from None
        if self.trace:
            from skillc.runtime.loggers.blackboard import BlackboardTracer

            self._tracer = BlackboardTracer(hooked_tree)
        self._track(hooked_tree, doc)
        if self.watch is not None:
            from skillc.runtime.reload import Watcher

            assert self.reload is not None
            self._watcher = Watcher(self.watch, hooked_tree, doc, world, self.reload,
                                    lambda line: click.echo(line, err=True))
            self._watcher.on_reload.append(lambda report: self._retrack(hooked_tree))
        if self.pace:
            hooked_tree.before.append(_pacer(world, self.pace))
        return hooked_tree

    def _track(self, tree: Any, doc: Any) -> None:
        if not (self.render or self.tree):
            return
        from skillc.runtime.loggers.statuses import StatusTracker

        self._tracker = StatusTracker(doc, tree)
        if self.tree:
            from .treeview import TreeView

            if self._view is None:
                self._view = TreeView(self._tracker, sys.stderr, title=tree.main)
                tree.after.append(self._view.after_tick)
            else:
                self._view.tracker = self._tracker

    def _retrack(self, tree: Any) -> None:
        # a reload replaced the nodes: follow the new ones
        if self._tracker is not None:
            self._tracker.close()
            self._track(tree, self._watcher.doc)
        if self._tracer is not None:
            self._tracer.rescan(tree)

    def finish(self, result: RunResult, title: str = "") -> None:
        """Close the log, draw the picture, merge the blackboard records into the trace."""
        if self._writer is not None:
            self._writer.close()
        if self._view is not None:
            self._view.close()
        if self._tracer is not None and result.trace is not None:
            from skillc.runtime.loggers.blackboard import merge

            result.trace = merge(result.trace, self._tracer.records)
        if self.render is not None and self._tracker is not None:
            from .render import render_run

            try:
                render_run(self._tracker, self.render, title=title)
            except (OSError, ValueError) as exc:
                raise click.ClickException(f"{self.render}: cannot draw the run: {exc}") from None


def _pacer(world: World, speed: float) -> Callable[[Any, Any], None]:
    """A tick hook that waits until the wall clock catches up with ``speed`` × simulated time."""
    import time

    start = time.monotonic()
    origin = world.sim_time()

    def pace(tree: Any, status: Any) -> None:
        wait = (world.sim_time() - origin) / speed - (time.monotonic() - start)
        if wait > 0:
            time.sleep(wait)

    return pace
