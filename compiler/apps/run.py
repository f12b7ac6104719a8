"""``skillc run``: load a tree (``.xml``, or ``.skill`` compiled on the fly) and run it in a world.

Output: the summary (result, ticks, simulated time, goal checks) goes to
stdout, or to stderr when ``--trace -`` writes the trace to stdout.  Errors
and leaf messages go to stderr.  Exit status: 0 when the tree succeeded and
every ``--goal`` holds; 1 on failure, a bad file, a failed goal or a world
error; 2 on a usage error (click's convention).
"""

from __future__ import annotations

import difflib
import json
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import IO, Any, NoReturn

import click
from skillc.runtime.errors import LoadError
from skillc.runtime.executor import DEFAULT_MAX_TICKS, RunResult, run
from skillc.runtime.loader import Document, build_tree, parse_file, parse_string
from skillc.runtime.worlds import WORLDS, make_world
from skillc.runtime.worlds.base import GoalReport, World, WorldError
from skillc.runtime.worlds.history import with_history
from skillc.runtime.worlds.options import parse_options

from .extras import require_world
from .interrupts import interrupted


def _known_world(name: str) -> bool:
    return name in ("scripted", "assembly") or name.startswith("metaworld")


def world_goals(world_name: str) -> tuple[str, ...] | None:
    """The goals ``--goal`` may name in a world; None when it takes any name (MetaWorld checks
    its own ``info["success"]``).  The assembly world must be importable (the sim extra)."""
    if world_name == "scripted":
        return ()
    if world_name == "assembly":
        from skillc.runtime.worlds.assembly.goals import GOALS

        return tuple(GOALS)
    return None


def check_goals(world_name: str, goals: Iterable[str], param_hint: str = "'--goal'") -> None:
    """Reject a goal the world does not have before anything runs (exit status 2)."""
    known = world_goals(world_name)
    if known is None:
        return
    for goal in goals:
        if goal in known:
            continue
        if not known:
            raise click.BadParameter(f"the {world_name} world has no goals (goals exist in the "
                                     "assembly and metaworld worlds)", param_hint=param_hint)
        close = difflib.get_close_matches(goal, known, n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        raise click.BadParameter(f"the {world_name} world has no goal '{goal}' (its goals: "
                                 f"{', '.join(known)}){hint}", param_hint=param_hint)


def _fail(message: str) -> NoReturn:
    click.echo(message, err=True)
    raise SystemExit(1)


def _compile(file: Path, main: str | None, level: int, include: tuple[Path, ...] = ()) -> Document:
    from ..api import compile_path  # lazy: the compiler is heavy
    from ..passes import PassUnavailable

    try:
        result = compile_path(file, main=main, level=level, include=include)
    except PassUnavailable as err:  # -O2 without pyeda: an error, never a quietly smaller -O2
        _fail(f"{file}: error: {err}")
    if not result.ok or result.xml is None:
        click.echo(result.render(), err=True)
        raise SystemExit(1)
    return parse_string(result.xml, source=f"{file} (compiled)")


def _load_document(
    file: Path, main: str | None, level: int = 0, episodes: bool = True,
    include: tuple[Path, ...] = (),
) -> tuple[Document, str | None, str | None]:
    """The document, the main tree to ask the loader for, and the learned policy it runs.

    With ``episodes`` and no ``main``, a learned policy X runs as its whole
    episode, ``X_episode`` (then X is the third value; None otherwise).
    """
    if not file.exists():
        _fail(f"{file}: error: no such file")
    if file.suffix == ".skill":
        doc = _compile(file, main, 0, include)
    elif level:
        raise click.UsageError("-O applies to .skill files; an .xml tree runs as it is")
    else:
        doc = parse_file(file)
    episode = doc.episode_tree() if episodes and main is None else None
    policy = doc.main_tree_to_execute if episode is not None else None
    if level:
        # the optimiser drops definitions the main tree does not reach: make the episode main
        doc = _compile(file, episode or main, level, include)
    if episode is not None:
        return doc, episode, policy
    if file.suffix == ".skill":
        return doc, (main if main is not None and main in doc.trees else None), None
    return doc, main, None


class ProgramError(Exception):
    """A program `skillc run` refuses to load; the message is what the command prints."""


def load_program(
    file: Path, main: str | None = None, level: int = 0, episodes: bool = True,
    include: tuple[Path, ...] = (),
) -> tuple[Document, str | None, str | None]:
    """``skillc run``'s loading of FILE, for other applications (``skillc eval``).

    The same document, main tree and learned policy as :func:`_load_document`, but
    a problem raises :class:`ProgramError` instead of printing and exiting.
    """
    import contextlib
    import io

    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):  # _fail and _compile print the diagnostics there
            return _load_document(file, main, level, episodes, include)
    except SystemExit:
        raise ProgramError(err.getvalue().strip() or f"{file}: error: cannot load") from None
    except LoadError as exc:
        raise ProgramError(exc.render()) from None
    except click.UsageError as exc:
        raise ProgramError(f"{file}: error: {exc.message}") from None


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
@click.option("-I", "include", multiple=True, type=click.Path(path_type=Path, file_okay=False),
              metavar="DIR", help="search DIR for the imports of a .skill file (repeatable; "
                                  "as skillc compile -I)")
@click.option("--btlog", type=click.Path(dir_okay=False, path_type=Path), metavar="FILE.btlog",
              help="write BehaviorTree.CPP's FileLogger2 log of the run (Groot2 replays it)")
@click.option("--render", "render_out", type=click.Path(dir_okay=False, path_type=Path),
              metavar="OUT.svg|.png|.dot", help="draw the run's last state, failing path in red")
@click.option("--tree", "show_tree", is_flag=True,
              help="show the tree with its statuses as it runs (redrawn on a terminal)")
@click.option("--trace-blackboard", "trace_blackboard", is_flag=True,
              help="with --trace: also record the blackboard's changes after each tick")
@click.option("--watch", is_flag=True,
              help="hot reload: when FILE changes, swap the tree between two ticks, keeping "
                   "the state of what did not change")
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
    include: tuple[Path, ...] = (),
    btlog: Path | None = None,
    render_out: Path | None = None,
    show_tree: bool = False,
    watch: bool = False,
    trace_blackboard: bool = False,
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
    require_world("run", world_name)  # one line naming the extra, before any work
    check_goals(world_name, goals)  # a goal the world lacks fails now, not after the run
    try:
        # the scripted world scripts the history leaves like any other leaf, so a whole
        # episode means nothing there: it runs the task, one decision of the policy
        episodes = world_name != "scripted"
        doc, loader_main, policy = _load_document(file, main_tree, level, episodes, include)
    except LoadError as exc:
        _fail(exc.render())
    if policy is not None:
        click.echo(f"note: running {loader_main}, the whole episode of the learned policy "
                   f"{policy} (--main {policy} runs one decision)", err=True)
    try:
        declared = doc.declared_leaves()
        made = make_world(world_name, seed=seed, outcomes=outcomes, leaves=declared, **options)
        world = with_history(made, declared)
    except WorldError as exc:
        render = getattr(exc, "render", None)
        _fail(render() if callable(render) else f"{file}: error: {exc}")
    for warning in getattr(made, "warnings", ()):  # the scripted world: outcomes of lost leaves
        click.echo(warning, err=True)
    if trace_blackboard and trace_out is None:
        raise click.UsageError("--trace-blackboard records into the trace: add --trace")
    views = _views(file, loader_main, level, episodes, include, trace_blackboard, btlog,
                   render_out, show_tree, watch)
    if watch and live is None:  # --live paces its own runs
        views.pace = 1.0 if speed is None else speed
    live_view = None
    if live is not None:
        from .teach.liveview import LiveServer, LiveView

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
             live_view, 1.0 if speed is None else speed, views, level,
             None if watch else lambda: with_history(make_world(
                 world_name, seed=seed, outcomes=outcomes, leaves=declared, **options), declared))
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
         speed: float = 1.0, views: Any = None, level: int = 0,
         remake: Callable[[], World] | None = None) -> None:
    try:
        tree = build_tree(doc, world, main=main, trace=trace_out is not None)
    except LoadError as exc:
        _fail(exc.render())
    if views is not None:
        tree = views.attach(tree, doc, world)
    from .progress import Status

    def ticks() -> int:
        return int(getattr(tree, "tick_count", 0))

    try:
        with Status(lambda: f"running {getattr(tree, 'main', file)}: tick {ticks():,}"):
            if live_view is not None:
                result = live_view.run(tree, world, label=tree.main, max_ticks=max_ticks,
                                       speed=speed, document=doc)
            else:
                result = run(tree, world, max_ticks)
    except WorldError as exc:
        _fail(f"{file}: error: the world failed: {exc}")
    except KeyboardInterrupt:  # no trace or summary: a partial run is not a result
        interrupted(f"{ticks()} tick{'' if ticks() == 1 else 's'} run")
    if views is not None:
        views.finish(result, title=f"{file.name}: {result.status.value}")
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
        from .explain import annotate_trace

        annotate_trace(result.trace, tree, doc, world)
        if trace_out == "-":
            _write_trace(result.trace, sys.stdout)
        else:
            import io

            from ..fileio import write_atomically

            text = io.StringIO()
            _write_trace(result.trace, text)
            try:
                write_atomically(Path(trace_out), text.getvalue().encode("utf-8"))
            except OSError as exc:
                _fail(f"{trace_out}: error: cannot write the trace: {exc.strerror}")
    for message in result.messages:
        click.echo(f"note: {message}", err=True)
    if result.status.value == "FAILURE" and remake is not None:
        for line in _explanation(file, doc, tree, level, result, remake, max_ticks):
            click.echo(line, err=True)
    for line in _summary(result, world, reports):
        click.echo(line, err=summary_to_stderr)
    if not (result.ok and goals_ok):
        raise SystemExit(1)


def _explanation(file: Path, doc: Document, tree: Any, level: int, result: RunResult,
                 remake: Callable[[], World], max_ticks: int) -> list[str]:
    """Why the run failed (docs/runtime.md, "Why a run failed").

    The decisive leaf comes from the run's trace; an untraced run is run again, traced,
    in a fresh world with the same seed and options (runs are deterministic), so that a
    run that succeeds pays nothing for its explanation.  Positions come through the source
    map of a .skill file (compiled again) or from the .xml file.
    """
    from .explain import annotate_trace, explain, failure_from_trace, rows_from_document

    records = result.trace
    if records is None:
        again = remake()
        try:
            traced = build_tree(doc, again, main=tree.main, trace=True)
            rerun = run(traced, again, max_ticks)
            if rerun.trace is not None and (rerun.status, rerun.ticks) == (result.status,
                                                                           result.ticks):
                annotate_trace(rerun.trace, traced, doc, again)
                records = rerun.trace
        except (LoadError, WorldError):
            records = None
        finally:
            again.close()
        if records is None:
            return ["note: cannot explain the failure: a traced run again did not fail the same way"]
    failure = failure_from_trace(records)

    smap = None
    if file.suffix == ".skill":
        from ..api import compile_path
        from ..backends.source_map import source_map

        try:
            result = compile_path(file, main=tree.main, level=level)
            program = result.optimized if result.optimized is not None else result.program
            scope = None if result.optimized is not None else result.scope
            if result.ok and program is not None:
                smap = source_map(program, scope, tree.main)
        except Exception:  # the explanation is a courtesy: never hide the run's outcome
            smap = None
    rows = rows_from_document(doc, tree.main, None if file.suffix == ".skill" else str(file), smap)
    return explain(rows, failure)


def _views(file: Path, main: str | None, level: int, episodes: bool, include: tuple[Path, ...],
           trace_blackboard: bool, btlog: Path | None, render_out: Path | None, show_tree: bool,
           watch: bool) -> Any:
    """The views of the run (``--btlog``, ``--render``, ``--tree``, ``--watch``,
    ``--trace-blackboard``)."""
    from .runviews import RunViews

    if btlog is not None and watch:
        raise click.UsageError("--btlog records one tree; it cannot follow --watch's reloads")

    def reload() -> Document:
        from skillc.runtime.reload import ReloadRefused

        try:
            return load_program(file, main, level, episodes, include)[0]
        except ProgramError as exc:
            raise ReloadRefused(str(exc)) from None

    return RunViews(btlog=btlog, render=render_out, tree=show_tree,
                    trace=trace_blackboard, watch=file if watch else None, reload=reload)
