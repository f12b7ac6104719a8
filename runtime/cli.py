"""``skillc run``: load a tree (``.xml``, or ``.skill`` compiled on the fly) and run it in a world.

Output: the summary (result, ticks, simulated time, goal checks) goes to
stdout, or to stderr when ``--trace -`` writes the trace to stdout.  Errors
and leaf messages go to stderr.  Exit status: 0 when the tree succeeded and
every ``--goal`` holds; 1 on failure, a bad file, a failed goal or a world
error; 2 on a usage error (click's convention).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import IO, Any, NoReturn

import click

from .errors import LoadError
from .executor import DEFAULT_MAX_TICKS, RunResult, run
from .loader import Document, build_tree, parse_file, parse_string
from .worlds import WORLDS, make_world
from .worlds.base import GoalReport, World, WorldError
from .worlds.history import with_history
from .worlds.options import parse_options


def _known_world(name: str) -> bool:
    return name in ("scripted", "assembly") or name.startswith("metaworld")


def _fail(message: str) -> NoReturn:
    click.echo(message, err=True)
    raise SystemExit(1)


def _compile(file: Path, main: str | None, level: int) -> Document:
    from skillc.compiler.api import compile_path  # lazy: the compiler is heavy
    from skillc.compiler.passes import PassUnavailable

    try:
        result = compile_path(file, main=main, level=level)
    except PassUnavailable as err:  # -O2 without pyeda: an error, never a quietly smaller -O2
        _fail(f"{file}: error: {err}")
    if not result.ok or result.xml is None:
        click.echo(result.render(), err=True)
        raise SystemExit(1)
    return parse_string(result.xml, source=f"{file} (compiled)")


def _load_document(
    file: Path, main: str | None, level: int = 0, episodes: bool = True
) -> tuple[Document, str | None, str | None]:
    """The document, the main tree to ask the loader for, and the learned policy it runs.

    With ``episodes`` and no ``main``, a learned policy X runs as its whole
    episode, ``X_episode`` (then X is the third value; None otherwise).
    """
    if not file.exists():
        _fail(f"{file}: error: no such file")
    if file.suffix == ".skill":
        doc = _compile(file, main, 0)
    elif level:
        raise click.UsageError("-O applies to .skill files; an .xml tree runs as it is")
    else:
        doc = parse_file(file)
    episode = doc.episode_tree() if episodes and main is None else None
    policy = doc.main_tree_to_execute if episode is not None else None
    if level:
        # the optimiser drops definitions the main tree does not reach: make the episode main
        doc = _compile(file, episode or main, level)
    if episode is not None:
        return doc, episode, policy
    if file.suffix == ".skill":
        return doc, (main if main is not None and main in doc.trees else None), None
    return doc, main, None


def _write_trace(records: list[dict[str, Any]], out: IO[str]) -> None:
    for record in records:
        out.write(json.dumps(record, default=str) + "\n")


def _summary(result: RunResult, world: World, goals: list[GoalReport | str]) -> list[str]:
    lines = [
        f"result: {result.status.value}",
        f"ticks: {result.ticks}",
        f"sim time: {result.sim_time:.3f} s (tick period {world.tick_period:g} s)",
    ]
    for goal in goals:
        if isinstance(goal, str):
            lines.append(goal)
        else:
            verdict = "PASS" if goal.success else "FAIL"
            detail = f" ({goal.detail})" if goal.detail else ""
            lines.append(f"goal {goal.goal}: {verdict}{detail}")
    return lines


@click.command("run")
@click.argument("file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--world", "world_name", required=True, metavar="W",
              help=f"the world to run in: {', '.join(WORLDS)}")
@click.option("--seed", type=int, default=0, show_default=True, help="the world's random seed")
@click.option("--outcomes", type=click.Path(dir_okay=False, path_type=Path),
              help="scripted world: a file of 'LEAF_ID: STATUS [STATUS ...]' lines")
@click.option("--trace", "trace_out", metavar="FILE|-",
              help="write a JSONL trace of every leaf tick ('-' for stdout)")
@click.option("--max-ticks", type=click.IntRange(min=1), default=DEFAULT_MAX_TICKS,
              show_default=True, help="stop (and fail) after this many ticks")
@click.option("--goal", "goals", multiple=True, metavar="NAME",
              help="check this task's success after the run (repeatable)")
@click.option("--main", "main_tree", metavar="TREE",
              help="the tree (or task) to execute (default: the file's main tree; for a learned "
                   "policy X with an X_episode skill, the whole episode)")
@click.option("--option", "world_options", multiple=True, metavar="KEY=VALUE",
              help="a world option, e.g. sim_card_face_down=none (repeatable; see the world's docs)")
@click.option("-O", "level", type=click.IntRange(0, 2), default=0, show_default=True,
              metavar="LEVEL", help="optimise a .skill file before running it (as skillc compile -O)")
@click.option("--live", type=click.IntRange(0, 65535), is_flag=False, flag_value=8765,
              default=None, metavar="[PORT]",
              help="serve the live view on http://127.0.0.1:PORT/ while it runs (default 8765; "
                   "0 picks a free port)")
@click.option("--speed", type=click.FloatRange(min=0), default=None,
              help="real-time factor with --live (default 1; 0 = as fast as possible)")
@click.option("--live-linger", type=click.FloatRange(min=0), default=0.0, show_default=True,
              help="seconds to keep serving the live view after the run")
def run_command(
    file: Path,
    world_name: str,
    seed: int,
    outcomes: Path | None,
    trace_out: str | None,
    max_ticks: int,
    goals: tuple[str, ...],
    main_tree: str | None,
    world_options: tuple[str, ...] = (),
    level: int = 0,
    live: int | None = None,
    speed: float | None = None,
    live_linger: float = 0.0,
) -> None:
    """Run FILE (.xml, or .skill compiled on the fly) in a world.

    A policy learned by `skillc learn` runs as a whole episode (X_episode) by
    default in a simulated world, which also implements its history leaves
    note_action and last_action_is; in the scripted world its task runs: one
    decision.
    """
    if not _known_world(world_name):
        raise click.BadParameter(f"unknown world '{world_name}'; known worlds: "
                                 f"{', '.join(WORLDS)}", param_hint="'--world'")
    if outcomes is not None and world_name != "scripted":
        raise click.UsageError("--outcomes is only used by --world scripted")
    try:
        options = parse_options(world_options)
    except ValueError as exc:
        raise click.BadParameter(str(exc), param_hint="'--option'") from None
    if "seed" in options or "outcomes" in options:
        raise click.BadParameter("use --seed and --outcomes for those", param_hint="'--option'")
    try:
        # the scripted world scripts the history leaves like any other leaf, so a whole
        # episode means nothing there: it runs the task, one decision of the policy
        episodes = world_name != "scripted"
        doc, loader_main, policy = _load_document(file, main_tree, level, episodes)
    except LoadError as exc:
        _fail(exc.render())
    if policy is not None:
        click.echo(f"note: running {loader_main}, the whole episode of the learned policy "
                   f"{policy} (--main {policy} runs one decision)", err=True)
    try:
        declared = doc.declared_leaves()
        world = with_history(make_world(world_name, seed=seed, outcomes=outcomes,
                                        leaves=declared, **options), declared)
    except WorldError as exc:
        render = getattr(exc, "render", None)
        _fail(render() if callable(render) else f"{file}: error: {exc}")
    live_view = None
    if live is not None:
        from .liveview import LiveServer, LiveView

        live_view = LiveView(title=f"skillc run {file}")
        live_view.set_library_document(doc, str(file))
        try:
            server = LiveServer(live_view, port=live).start()
        except OSError as exc:
            world.close()
            _fail(f"{file}: error: cannot serve the live view on port {live}: "
                  f"{exc.strerror or exc}")
        click.echo(f"live view: {server.url}", err=True)
    try:
        _run(file, doc, world, loader_main, trace_out, max_ticks, goals,
             live_view, 1.0 if speed is None else speed)
    finally:
        if live_view is not None:
            import time

            time.sleep(live_linger)
            server.stop()
        try:
            world.close()
        except Exception as exc:  # closing must not hide the run's outcome
            click.echo(f"note: closing the world failed: {exc}", err=True)


def _run(file: Path, doc: Document, world: World, main: str | None, trace_out: str | None,
         max_ticks: int, goals: tuple[str, ...], live_view: Any = None,
         speed: float = 1.0) -> None:
    try:
        tree = build_tree(doc, world, main=main, trace=trace_out is not None)
    except LoadError as exc:
        _fail(exc.render())
    try:
        if live_view is not None:
            result = live_view.run(tree, world, label=tree.main, max_ticks=max_ticks,
                                   speed=speed, document=doc)
        else:
            result = run(tree, world, max_ticks)
    except WorldError as exc:
        _fail(f"{file}: error: the world failed: {exc}")
    reports: list[GoalReport | str] = []
    goals_ok = True
    for goal in goals:
        try:
            report = world.check_goal(goal)
        except WorldError as exc:
            reports.append(f"goal {goal}: ERROR ({exc})")
            goals_ok = False
            continue
        reports.append(report)
        goals_ok = goals_ok and report.success
    summary_to_stderr = trace_out == "-"
    if trace_out is not None and result.trace is not None:
        if trace_out == "-":
            _write_trace(result.trace, sys.stdout)
        else:
            try:
                with open(trace_out, "w", encoding="utf-8") as fh:
                    _write_trace(result.trace, fh)
            except OSError as exc:
                _fail(f"{trace_out}: error: cannot write the trace: {exc.strerror}")
    for message in result.messages:
        click.echo(f"note: {message}", err=True)
    for line in _summary(result, world, reports):
        click.echo(line, err=summary_to_stderr)
    if not (result.ok and goals_ok):
        raise SystemExit(1)
