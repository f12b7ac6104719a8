"""``skillc run --tree``: the tree with each node's status, redrawn as it runs (rich).

Like py_trees' ``unicode_tree``: one line per node, indented under its parent,
with the status of the tick that just ran (``✓`` SUCCESS, ``✕`` FAILURE,
``*`` RUNNING, ``-`` not ticked).  On a terminal the view is redrawn in place
after every tick; elsewhere (a pipe, a file) only the last state is printed,
once, as plain text.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import IO, Any

from .render import node_label

_MARKS = {"SUCCESS": ("✓", "green"), "FAILURE": ("✕", "red"), "RUNNING": ("*", "yellow"),
          "SKIPPED": ("~", "bright_black")}


def _line(info: Any, status: Any) -> tuple[str, str | None]:
    word = None if status is None else str(status.value)
    mark, colour = _MARKS.get(word or "", ("-", None))
    label = node_label(info).split("\n", 1)[0]
    if info.element.get("name") and info.element.get("name") != label.split(" ")[-1]:
        label += f' "{info.element.get("name")}"'
    return f"{label} [{mark}]", colour


def tree_text(infos: list[Any], statuses: Mapping[int, Any]) -> str:
    """The tree as indented unicode text (``statuses`` by UID)."""
    depth: dict[int, int] = {0: -1}
    lines = []
    for info in infos:
        depth[info.uid] = depth.get(info.parent, -1) + 1
        text, _ = _line(info, statuses.get(info.uid))
        prefix = "    " * depth[info.uid] + ("--> " if depth[info.uid] else "")
        lines.append(prefix + text)
    return "\n".join(lines)


def _rich_tree(infos: list[Any], statuses: Mapping[int, Any], title: str) -> Any:
    from rich.text import Text
    from rich.tree import Tree

    top = Tree(Text(title, style="bold"))
    branches: dict[int, Any] = {0: top}
    for info in infos:
        text, colour = _line(info, statuses.get(info.uid))
        branches[info.uid] = branches[info.parent].add(Text(text, style=colour or ""))
    return top


class TreeView:
    """Shows a :class:`~skillc.runtime.loggers.statuses.StatusTracker`'s tree after each tick."""

    def __init__(self, tracker: Any, out: IO[str], title: str = "") -> None:
        self.tracker = tracker
        self.out = out
        self.title = title
        self.live: Any = None
        if out.isatty():
            from rich.console import Console
            from rich.live import Live

            self.live = Live(self._render(), console=Console(file=out), auto_refresh=False,
                             transient=False)
            self.live.start()

    def _render(self) -> Any:
        tracker = self.tracker
        return _rich_tree(tracker.infos, tracker.statuses(tracker.tick),
                          f"{self.title} tick {tracker.tick}")

    def after_tick(self, tree: Any, status: Any) -> None:
        """Redraw (a tick hook of :class:`~skillc.runtime.loggers.observer.HookedTree`)."""
        if self.live is not None:
            self.live.update(self._render(), refresh=True)

    def close(self) -> None:
        """Stop redrawing; off a terminal, print the last state once."""
        if self.live is not None:
            self.live.stop()
            return
        tracker = self.tracker
        self.out.write(tree_text(tracker.infos, tracker.statuses(tracker.tick)) + "\n")
