"""`skillc`: the command line over the typed API (``api.py``).

Exit codes: 0 ok, 1 diagnostics (or a failed run), 2 usage errors.
Diagnostics go to stderr; results (XML, source, tables) to stdout or ``-o``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from . import api
from .diagnostics import DiagnosticSink
from .fileio import write_atomically
from .passes import PASS_NAMES, PASSES, PassUnavailable, passes_at

EXIT_OK, EXIT_DIAGNOSTICS, EXIT_USAGE = 0, 1, 2

def _emit(data: str, output: Path | None) -> None:
    if output is None:
        sys.stdout.write(data)
        sys.stdout.flush()
    else:
        try:
            write_atomically(output, data.encode("utf-8"))
        except OSError as err:
            raise click.ClickException(f"cannot write `{output}`: {err.strerror or err}") from err


def _report(sink: DiagnosticSink) -> None:
    text = sink.render()
    if text:
        sys.stderr.write(text)


FILE = click.Path(path_type=Path, dir_okay=True, allow_dash=False)


@click.group(context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(package_name="skillc")
def cli() -> None:
    """skillc: compile robot skills to BehaviorTree.CPP v4 behavior trees.

    Write skills in the small `.skill` language, check them, and compile them to
    XML that BehaviorTree.CPP and Groot2 load as is.

    \b
    Examples:
      skillc check examples/sim_card.skill
      skillc compile examples/sim_card.skill -o sim_card.xml
      skillc fmt --check examples/*.skill
      skillc decompile tree.xml
      skillc lib examples/*.skill --json
    """


@cli.command()
@click.argument("files", nargs=-1, required=True, type=FILE)
def check(files: tuple[Path, ...]) -> None:
    """Parse and type-check FILES (and what they import); report every problem found."""
    failed = False
    for path in files:
        result = api.check_path(path)
        _report(result.sink)
        failed |= not result.ok
    sys.exit(EXIT_DIAGNOSTICS if failed else EXIT_OK)


@cli.command("compile")
@click.argument("file", type=FILE)
@click.option(
    "--main",
    "main",
    metavar="TASK",
    help="The task (or skill) to execute; default: the file's only task.",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Write the XML here (atomically) instead of stdout.",
)
@click.option(
    "-O",
    "level",
    type=click.IntRange(0, 2),
    default=0,
    show_default=True,
    metavar="LEVEL",
    help="Optimise: -O0 none (the XML mirrors the source), -O1 structural passes, -O2 all.",
)
@click.option(
    "--dump-ir-after",
    "dump_after",
    type=click.Choice(PASS_NAMES),
    help="Print the IR as .skill source to stderr after each run of this pass.",
)
def compile_command(
    file: Path, main: str | None, output: Path | None, level: int, dump_after: str | None
) -> None:
    """Compile FILE to BehaviorTree.CPP v4 XML.

    Every skill, primitive and task the file defines or uses becomes a
    <BehaviorTree>; <TreeNodesModel> declares every leaf and subtree with typed
    ports.  The output is deterministic.  -O1/-O2 run the optimiser first
    (docs/optimiser.md); -O0, the default, gives the unoptimised tree.  -O2
    needs pyeda (pip install 'skillc[learn]'): without it the command fails.
    """
    if dump_after is not None and dump_after not in [p.name for p in passes_at(level)]:
        needed = next(p.level for p in PASSES if p.name == dump_after)
        raise click.UsageError(f"--dump-ir-after {dump_after}: that pass runs at -O{needed}")
    try:
        result = api.compile_path(file, main, level, dump_after)
    except PassUnavailable as err:  # -O2 without pyeda: an error, never a quietly smaller -O2
        raise click.ClickException(str(err)) from err
    for dump in result.ir_dumps:
        sys.stderr.write(dump)
    _report(result.sink)
    if not result.ok or result.xml is None:
        sys.exit(EXIT_DIAGNOSTICS)
    _emit(result.xml, output)


@cli.command()
@click.argument("files", nargs=-1, required=True, type=FILE)
@click.option(
    "--check", "check_only", is_flag=True, help="Write nothing; exit 1 if a file is not formatted."
)
@click.option("-w", "--write", is_flag=True, help="Rewrite the files in place (atomically).")
def fmt(files: tuple[Path, ...], check_only: bool, write: bool) -> None:
    """Print FILES in canonical form (or check, or rewrite them).

    Formatting is idempotent, keeps comments, and never changes the XML that
    a file compiles to.
    """
    from .formatting import format_path

    if check_only and write:
        raise click.UsageError("--check and --write exclude each other")
    failed = unformatted = False
    for path in files:
        original, formatted, sink = format_path(path)
        _report(sink)
        if formatted is None:
            failed = True
            continue
        if check_only:
            if formatted != original:
                click.echo(f"{path}: not formatted", err=True)
                unformatted = True
        elif write:
            if formatted != original:
                _emit(formatted, path)
        else:
            _emit(formatted, None)
    sys.exit(EXIT_DIAGNOSTICS if failed or unformatted else EXIT_OK)


@cli.command()
@click.argument("file", type=FILE)
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Write the source here (atomically) instead of stdout.",
)
def decompile(file: Path, output: Path | None) -> None:
    """Turn BehaviorTree.CPP v4 XML into `.skill` source.

    The XML must use BehaviorTree.CPP's standard nodes and leaves; leaves that
    <TreeNodesModel> does not declare get declarations inferred from their
    attributes (with a warning).  Compiling the printed source reproduces the
    file's trees.  The XML is parsed with entities, DTDs and network access off.
    """
    result = api.decompile_path(file)
    _report(result.sink)
    if not result.ok or result.source is None:
        sys.exit(EXIT_DIAGNOSTICS)
    _emit(result.source, output)


@cli.command()
@click.argument("files", nargs=-1, required=True, type=FILE)
@click.option("--json", "as_json", is_flag=True, help="Print the index as JSON, for tools.")
def lib(files: tuple[Path, ...], as_json: bool) -> None:
    """List every skill in FILES: level, parameters, description, callees.

    Levels follow the Fast Learner paper: leaves and primitives are 0, a skill
    is one more than the highest level it calls.
    """
    from .library import Entry, library_index

    entries: list[Entry] = []
    failed = False
    for path in files:
        result = api.check_path(path)
        _report(result.sink)
        if not result.ok or result.scope is None:
            failed = True
            continue
        entries.extend(e for e in library_index(result.scope) if e not in entries)
    if failed:
        sys.exit(EXIT_DIAGNOSTICS)
    entries.sort(key=lambda e: (-e.level, e.kind != "task", e.kind != "skill", e.name))
    if as_json:
        click.echo(json.dumps({"skills": [e.as_json() for e in entries]}, indent=2))
        return
    for e in entries:
        click.echo(f"[{e.level}] {e.kind:<9} {e.signature}")
        if e.description:
            click.echo(f"      {e.description}")
        if e.callees:
            click.echo(f"      calls: {', '.join(e.callees)}")
        if e.aliases:
            click.echo(f"      aliases: {', '.join(e.aliases)}")


def _install_optional_commands() -> None:
    """Commands whose implementation lives in other parts of the package."""
    try:
        from skillc.runtime.cli import run_command
    except ImportError:
        pass
    else:
        cli.add_command(run_command, "run")
    # Learning from demonstration: imported unconditionally, so that a broken module fails
    # loudly (its heavy dependencies, scikit-learn and pyeda, load only when a command runs).
    from .learning.cli import demo_group, learn_command

    cli.add_command(learn_command, "learn")
    cli.add_command(demo_group, "demo")
    # Teaching by dialogue: a broken import must fail loudly, not hide the command.
    from .frontends.dialogue.cli import teach_command

    cli.add_command(teach_command, "teach")
    # Natural-language understanding: imported unconditionally so that a broken module fails
    # loudly; torch and transformers load only inside its commands.
    from .frontends.nlu.cli import nlu

    cli.add_command(nlu, "nlu")


_install_optional_commands()


def main() -> None:
    """Entry point of the `skillc` console script."""
    try:
        cli.main(prog_name="skillc", standalone_mode=True)
    except KeyboardInterrupt:  # pragma: no cover - interactive only
        sys.exit(130)
