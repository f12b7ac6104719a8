"""Teachers that record demonstrations, and the action history learned policies read.

* :mod:`.recorder` — episodes: read the state, ask the teacher, run its call, write JSON Lines;
* :mod:`.assembly` — scripted teachers for the assembly cell (NL2BT tasks 1–3, the flip task);
* :mod:`.metaworld` — MetaWorld's scripted policies, segmented into our primitives;
* :mod:`.interactive` — the terminal teacher (a numbered menu of primitives);
* :mod:`skillc.runtime.worlds.history` — ``note_action`` / ``last_action_is`` for any world (:class:`HistoryWorld`);
* :mod:`.evaluate` — run a learned skill for whole episodes over many seeds.

:func:`record` is what ``skillc demo record`` calls.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import IO, Any

from skillc.runtime.worlds.history import HISTORY_LEAVES, HistoryWorld, with_history

__all__ = [
    "HISTORY_LEAVES",
    "HistoryWorld",
    "RecordSummary",
    "record",
    "teacher_names",
    "with_history",
    "write_summary",
]


def library_of(world_name: str) -> str:
    """The skill library whose primitives a world's teachers use."""
    return "metaworld" if world_name.startswith("metaworld") else world_name


def teacher_names(world_name: str) -> list[str]:
    """The teachers available for a world."""
    if world_name == "assembly":
        from .assembly import TASKS

        return [*TASKS, "interactive"]
    if world_name.startswith("metaworld:"):
        from skillc.runtime.worlds.metaworld import task_key

        from .metaworld import SEGMENTERS

        try:
            task = task_key(world_name)
        except Exception:
            return ["interactive"]
        return (["policy"] if task in SEGMENTERS else []) + ["interactive"]
    return ["interactive"]


@dataclass
class RecordSummary:
    """What :func:`record` did."""

    records: list[Any] = field(default_factory=list)
    """The kept episodes (:class:`~.recorder.EpisodeRecord`)."""
    dropped: list[Any] = field(default_factory=list)
    """Episodes whose goal did not hold at the end (not written)."""
    quit: bool = False
    """The interactive teacher stopped early."""

    @property
    def lines(self) -> int:
        """Lines in the kept episodes."""
        return sum(len(r.lines) for r in self.records)


def record(
    world_name: str,
    teacher_name: str,
    *,
    episodes: int,
    seed: int = 0,
    options: Mapping[str, Any] | None = None,
    max_steps: int = 60,
    goal: str | None = None,
    keep_failed: bool = False,
    stdin: IO[str] | None = None,
    stdout: IO[str] | None = None,
    progress: Callable[[str], None] | None = None,
    summary: RecordSummary | None = None,
) -> RecordSummary:
    """Record ``episodes`` episodes (seeds ``seed``, ``seed + 1``, …) with one teacher.

    ``progress`` gets one line after each episode.  The episodes go into ``summary``
    (a new one by default) as each one ends, so that a caller interrupted midway
    still has the finished ones.  Raises ``ValueError`` for an unknown teacher and
    :class:`~skillc.runtime.worlds.base.WorldError` for a world that cannot be made.
    """
    import sys

    from .recorder import Library, Quit, make, record_episode

    if world_name != "assembly" and not world_name.startswith("metaworld:"):
        raise ValueError(
            f"cannot record in world `{world_name}`: demonstrations come from `assembly` "
            "or `metaworld:<task>`"
        )
    names = teacher_names(world_name)
    if teacher_name not in names:
        raise ValueError(
            f"no teacher `{teacher_name}` for world {world_name}; available: {', '.join(names)}"
        )
    library = Library(library_of(world_name))
    opts: dict[str, Any] = dict(options or {})
    meta: dict[str, Any] = {"library": library.name, "world": world_name, "teacher": teacher_name}
    summary = RecordSummary() if summary is None else summary
    teacher: Any = None
    task: Any = None
    features = library.conditions()
    check = goal
    if teacher_name == "interactive":
        from .interactive import InteractiveTeacher

        teacher = InteractiveTeacher(library.primitives(), stdin or sys.stdin, stdout or sys.stderr)
    elif world_name == "assembly":
        from .assembly import TASKS, PlanTeacher

        task = TASKS[teacher_name]
        teacher = PlanTeacher(task)
        check = goal or task.goal
    for i in range(episodes):
        episode_opts = opts
        if task is not None:
            per_episode = task.episode_options(i) if task.episode_options else {}
            episode_opts = {**task.options, **per_episode, **opts}
        world = make(world_name, seed + i, episode_opts)
        try:
            if teacher_name == "policy":
                from skillc.runtime.worlds.metaworld import task_key

                from .metaworld import SEGMENTERS, record_policy_episode

                rec = record_policy_episode(
                    world, SEGMENTERS[task_key(world_name)], library, episode=i, seed=seed + i, meta=meta
                )
            else:
                try:
                    rec = record_episode(
                        world, teacher, library, features, episode=i, seed=seed + i,
                        meta=meta, max_steps=max_steps, goal=check,
                    )
                except Quit:
                    summary.quit = True
                    break
        finally:
            world.close()
        ok = rec.goal is not False
        if progress is not None:
            verdict = "" if rec.goal is None else (" goal ok" if rec.goal else f" goal FAILED: {rec.detail}")
            progress(f"episode {i} (seed {seed + i}): {len(rec.lines)} steps{verdict}")
        if ok or keep_failed:
            summary.records.append(rec)
        else:
            summary.dropped.append(rec)
    return summary


def write_summary(summary: RecordSummary, output: object) -> str:
    """One line about a recording, for the CLI."""
    text = f"recorded {len(summary.records)} episode(s), {summary.lines} lines, to {output}"
    if summary.dropped:
        text += f"; dropped {len(summary.dropped)} whose goal failed (--keep-failed keeps them)"
    if summary.quit:
        text += "; stopped by the teacher"
    return text
