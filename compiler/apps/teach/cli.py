"""``skillc teach``: teach skills by dialogue, in a REPL or from a script.

Usage::

    skillc teach --world assembly [--library DIR] [--seed N]          # interactive
    skillc teach --script dialogue.txt --world assembly --library DIR  # scripted

A script holds one utterance a line; ``#`` starts a comment.  Every reply is
printed; the library is saved in DIR after every change.  Exit status: 0
when the last task taught or called succeeded (and the world goal it
corresponds to holds); 1 otherwise (no task, a failed task, teaching left
unfinished, an NLU model that cannot be loaded, a broken library); 2 on usage
errors.  The NLU model is ``--model DIR``, else the one `skillc nlu train` saved
in ``$SKILLC_HOME/nlu-model``, else the one shipped with skillc.
"""

from __future__ import annotations

import contextlib
import functools
import sys
import time
from pathlib import Path
from typing import Any

import click

EXIT_OK, EXIT_FAILED = 0, 1
DEFAULT_LIBRARY = Path("skill_library")
LIVE_DEFAULT_PORT = 8765


def read_script(path: Path) -> list[tuple[int, str]]:
    """(line number, utterance) for each non-blank line; ``#`` starts a comment."""
    out: list[tuple[int, str]] = []
    text = path.read_text(encoding="utf-8")
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if line:
            out.append((number, line))
    return out


def _fail(message: str) -> None:
    click.echo(f"error: {message}", err=True)
    sys.exit(EXIT_FAILED)


@click.command("teach")
@click.option(
    "--script",
    "script",
    type=click.Path(exists=True, dir_okay=False, path_type=Path),
    help="Read utterances from FILE (one a line, # comments) instead of the terminal.",
)
@click.option(
    "--world",
    "world_name",
    type=click.Choice(["assembly", "scripted"]),
    default="assembly",
    show_default=True,
    help="The world the robot acts in (scripted: every leaf succeeds, for dry runs).",
)
@click.option(
    "--library",
    "library_dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=DEFAULT_LIBRARY,
    show_default=True,
    help="Directory of the skill library (library.skill, library.xml); created if new.",
)
@click.option("--seed", type=int, default=0, show_default=True, help="The world's random seed.")
@click.option(
    "--no-synonyms",
    is_flag=True,
    help="Switch the synonymous-skill module off (no Confirm Synonym, no merging).",
)
@click.option(
    "--threshold",
    type=float,
    default=None,
    help="Synonym score threshold (default: the calibrated one, from "
    "$SKILLC_HOME/nlu-synonyms.json, else the calibration shipped with skillc).",
)
@click.option(
    "--model",
    "model_dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="The trained NLU model (default: $SKILLC_HOME/nlu-model, i.e. ~/.skillc/nlu-model, "
    "when `skillc nlu train` saved one there, else the model shipped with skillc).",
)
@click.option(
    "--live",
    type=click.IntRange(0, 65535),
    is_flag=False,
    flag_value=LIVE_DEFAULT_PORT,
    default=None,
    metavar="[PORT]",
    help=f"Serve the live view on http://127.0.0.1:PORT/ (default {LIVE_DEFAULT_PORT}; "
    "0 picks a free port).",
)
@click.option(
    "--speed",
    type=click.FloatRange(min=0),
    default=None,
    help="Real-time factor of the simulation (default 1 with --live, else 0 = "
    "as fast as possible).",
)
@click.option(
    "--live-linger",
    type=click.FloatRange(min=0),
    default=0.0,
    show_default=True,
    help="Seconds to keep serving the live view after a script ends.",
)
@click.option(
    "--max-ticks",
    type=click.IntRange(min=1),
    default=20_000,
    show_default=True,
    help="Tick limit of one step.",
)
def teach_command(
    script: Path | None,
    world_name: str,
    library_dir: Path,
    seed: int,
    no_synonyms: bool,
    threshold: float | None,
    model_dir: Path | None,
    live: int | None,
    speed: float | None,
    live_linger: float,
    max_ticks: int,
) -> None:
    """Teach the robot skills by talking to it (NL2BT).

    Each instruction runs at once in the world.  Unknown skills are taught
    step by step ("assemble the SIM card" … "that's it"), may nest, and are
    generalised over the objects and places named when teaching them.  The
    library is saved as `.skill` source and BehaviorTree.CPP XML after every
    change.  Uses the NLU model of `skillc nlu train` when there is one, else
    the model shipped with skillc (see --model).
    """
    from ...frontends.nlu.api import INFERENCE_MODULES
    from ..extras import require, world_modules

    require("teach", {"nlu": INFERENCE_MODULES, "sim": world_modules(world_name)})
    from skillc.runtime.worlds import WorldError

    from ...frontends.dialogue.lang_en import ENGLISH
    from ...frontends.nlu import NluError
    from .execution import Executor
    from .library import LibraryError, SkillLibrary
    from .session import TeachingSession

    try:
        parser = _parser(model_dir)
        synonyms = None if no_synonyms else _synonyms(threshold)
    except NluError as exc:
        _fail(f"cannot load the NLU: {exc}")
        return
    try:
        library = SkillLibrary.open(library_dir, stdlib="assembly")
    except LibraryError as exc:
        _fail(f"the library in {library_dir} does not check:\n{exc}")
        return
    view = server = None
    if live is not None:
        from .liveview import LiveServer, LiveView

        view = LiveView(title=f"skillc teach — {library_dir}")
        try:
            server = LiveServer(view, port=live).start()
        except OSError as exc:
            _fail(f"cannot serve the live view on port {live}: {exc.strerror or exc}")
            return
        click.echo(f"live view: {server.url}", err=True)
    step_speed = speed if speed is not None else (1.0 if live is not None else 0.0)
    executor = Executor(world_name, seed, live=view, speed=step_speed, max_ticks=max_ticks)
    session = TeachingSession(
        parser,
        library,
        executor,
        ENGLISH,
        synonyms=synonyms,
        source=str(script) if script is not None else "<terminal>",
        on_save=(lambda lib: view.set_library(lib.xml(), str(lib.directory))) if view else None,
    )
    if view is not None:
        view.set_library(library.xml(), str(library_dir))
    try:
        if script is not None:
            _run_script(session, script, view)
        else:
            _repl(session, view)
        code = _report(session)
        if view is not None and live_linger > 0:
            time.sleep(live_linger)
    except WorldError as exc:
        _fail(f"the world failed: {exc}")
        return
    except LibraryError as exc:
        _fail(f"the library does not check (a bug?):\n{exc}")
        return
    except KeyboardInterrupt:  # every change was saved when it was made (atomically)
        from ..interrupts import interrupted
        from .library import SOURCE_NAME

        if (library_dir / SOURCE_NAME).exists():
            interrupted(f"library {library_dir} saved as of the last completed change")
        interrupted(f"nothing taught yet; no library written in {library_dir}")
    finally:
        session.close()
        if server is not None:
            server.stop()
    sys.exit(code)


def _parser(model_dir: Path | None) -> Any:
    """The NLU parser of `model_dir`, else the user's trained model, else the shipped one
    (loaded once per process and resolved model directory)."""
    from ...frontends.nlu import require_extra
    from ...frontends.nlu.paths import find_model_dir

    require_extra()
    from ..nlu import announce_loading  # a status line on stderr while the model loads

    announce_loading()
    return _load_parser(find_model_dir(model_dir).resolve(), model_dir)


@functools.lru_cache(maxsize=2)
def _load_parser(_resolved: Path, model_dir: Path | None) -> Any:
    from ...frontends.nlu import load_parser

    return load_parser(model_dir)


def _synonyms(threshold: float | None) -> Any:
    """The synonym module (loaded once per process, calibration file and threshold)."""
    from ...frontends.nlu import require_extra
    from ...frontends.nlu.paths import find_synonyms_path

    require_extra()
    return _load_synonyms(find_synonyms_path(), threshold)


@functools.lru_cache(maxsize=2)
def _load_synonyms(calibration: Path | None, threshold: float | None) -> Any:
    from ...frontends.nlu import load_synonym_model

    return load_synonym_model(threshold=threshold, calibration=calibration)


def _say(view: Any, who: str, text: str) -> None:
    if view is not None:
        view.say(who, text)


def _turn(session: Any, utterance: str, line: int | None, view: Any) -> None:
    _say(view, "you", utterance)
    turn = session.handle(utterance, line)
    for reply in turn.replies:
        click.echo(f"robot> {reply}")
        _say(view, "robot", reply.strip())
    if turn.task is not None:
        summary = "; ".join(turn.task.lines())
        click.echo(f"  [{summary}; stored subtrees: {session.library.subtree_count()}]")


def _run_script(session: Any, script: Path, view: Any) -> None:
    for number, utterance in read_script(script):
        click.echo(f"you> {utterance}")
        _turn(session, utterance, number, view)


HELP = """Talk to the robot: one instruction a line, e.g.
  assemble the SIM card              (teach a new skill: then its steps, then "that's it")
  transfer the SIM card to the phone (call a skill it knows)
Commands: :library (print the library), :quit, quit or exit (or end of input)."""


def _repl(session: Any, view: Any) -> None:
    with contextlib.suppress(ImportError):  # line editing for input(), where there is one
        import readline  # noqa: F401
    click.echo(HELP)
    while True:
        try:
            utterance = input("you> ").strip()
        except EOFError:
            click.echo()
            return
        if not utterance or utterance.startswith("#"):
            continue
        if utterance.lower().rstrip(".!") in (":quit", ":q", ":exit", "quit", "exit", "bye"):
            return
        if utterance in (":library", ":lib"):
            click.echo(session.library.source(), nl=False)
            continue
        if utterance in (":help", ":h", "?"):
            click.echo(HELP)
            continue
        _turn(session, utterance, None, view)


def _report(session: Any) -> int:
    """Print the summary; the exit status."""
    library = session.library
    taught = len(library.taught())
    aliases = len(library.aliases())
    if library.directory is not None and (library.directory / "library.skill").exists():
        click.echo(
            f"library: {library.directory / 'library.skill'}, {library.directory / 'library.xml'}"
        )
    click.echo(
        f"stored subtrees: {library.subtree_count()} "
        f"(taught skills and tasks: {taught}, aliases: {aliases})"
    )
    unfinished = session.unfinished()
    if unfinished:
        click.echo(f"warning: teaching not finished, not saved: {', '.join(unfinished)}", err=True)
    task = session.last_task
    if task is None:
        click.echo("no task was taught or called", err=True)
        return EXIT_FAILED
    for line in task.lines():
        click.echo(line)
    return EXIT_OK if task.success and not unfinished else EXIT_FAILED
