"""Run a (learned) skill for whole episodes over many seeds and check the goal.

``skillc demo eval learned.skill --world assembly --goal sim_card --seeds 0-9``
uses :func:`evaluate`: for each seed a fresh world, wrapped in
:class:`~skillc.runtime.worlds.history.HistoryWorld` when the file declares the history leaves,
the tree ``main`` (default: ``NAME_episode`` when the file has one, else the
file's task) ticked to completion, then the goal check.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from skillc.runtime.executor import run
from skillc.runtime.loader import Document, build_tree, parse_file, parse_string
from skillc.runtime.worlds import make_world
from skillc.runtime.worlds.history import with_history


@dataclass(frozen=True, slots=True)
class EpisodeResult:
    """One evaluated episode."""

    seed: int
    status: str
    ticks: int
    goal: bool
    detail: str
    wall: float

    @property
    def success(self) -> bool:
        """The tree succeeded and the goal holds."""
        return self.status == "SUCCESS" and self.goal


def load(path: str) -> Document:
    """An XML document from a ``.skill`` (compiled) or ``.xml`` file."""
    if path.endswith(".skill"):
        from pathlib import Path

        from ....api import compile_path

        result = compile_path(Path(path))
        if not result.ok or result.xml is None:
            raise ValueError(result.render())
        return parse_string(result.xml, source=f"{path} (compiled)")
    return parse_file(path)


def default_main(doc: Document) -> str | None:
    """``X_episode`` when the file's main tree X has an episode skill, else the main tree."""
    main: str | None = doc.episode_tree() or doc.main_tree_to_execute
    return main


def evaluate(
    doc: Document,
    world_name: str,
    seeds: Iterable[int],
    goal: str | None,
    *,
    main: str | None = None,
    options: Mapping[str, Any] | None = None,
    max_ticks: int = 20_000,
    on_result: Callable[[EpisodeResult], None] | None = None,
) -> list[EpisodeResult]:
    """Run ``main`` once per seed (see the module docstring); ``on_result`` gets each
    episode's result as soon as it is known."""
    chosen = main or default_main(doc)
    out = []
    for seed in seeds:
        t0 = time.perf_counter()
        world = with_history(
            make_world(world_name, seed=seed, **dict(options or {})), doc.declared_leaves()
        )
        try:
            tree = build_tree(doc, world, main=chosen)
            result = run(tree, world, max_ticks)
            if goal is not None:
                report = world.check_goal(goal)
                ok, detail = report.success, report.detail
            else:
                ok, detail = True, ""
        finally:
            world.close()
        out.append(EpisodeResult(seed, result.status.value, result.ticks, ok, detail, time.perf_counter() - t0))
        if on_result is not None:
            on_result(out[-1])
    return out
