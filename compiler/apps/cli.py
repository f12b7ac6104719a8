"""`skillc`: the command line over the typed API (``skillc.compiler.api``).

This module builds the click group: ``check``, ``compile``, ``fmt``,
``decompile`` and ``lib`` here, the other subcommands from their application
modules (:mod:`.run`, :mod:`.learn.cli`, :mod:`.teach.cli`, :mod:`.nlu`,
:mod:`.eval.cli`), imported only when their command runs (:data:`APPLICATIONS`).
Nothing heavy is imported before a command needs it — not the compiler for
``--help``, not networkx or lxml for ``check`` — so that every command starts
within a few tenths of a second of the interpreter (``benchmarks/bench_startup.py``).
Nothing imports this module but the console script (``tests/test_architecture.py``).

Exit codes: 0 ok, 1 diagnostics (or a failed run, or a missing extra), 2 usage
errors, 130 interrupted (Ctrl-C: one line on stderr, never a traceback).
Diagnostics go to stderr; results (XML, source, tables) to stdout or ``-o``.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .interrupts import interrupted, quiet_interrupts

_restore_interrupts = quiet_interrupts()  # Ctrl-C while click loads: exit 130, no traceback

import click  # noqa: E402  (after the handler above)

if TYPE_CHECKING:
    from ..diagnostics import DiagnosticSink

EXIT_OK, EXIT_DIAGNOSTICS, EXIT_USAGE = 0, 1, 2


def _emit(data: str, output: Path | None) -> None:
    if output is None:
        sys.stdout.write(data)
        sys.stdout.flush()
    else:
        from ..fileio import write_atomically

        try:
            write_atomically(output, data.encode("utf-8"))
        except OSError as err:
            raise click.ClickException(f"cannot write `{output}`: {err.strerror or err}") from err


def _busy(verb: str, path: Path) -> Any:
    """A status line on stderr while a large file is worked on (on a terminal, after 1 s)."""
    from .progress import Status

    try:
        size = f" ({path.stat().st_size / 1e6:.1f} MB)"
    except OSError:
        size = ""
    return Status(f"{verb} {path}{size}")


def _unified_diff(path: Path, original: str, formatted: str) -> str:
    import difflib

    lines = difflib.unified_diff(original.splitlines(keepends=True),
                                 formatted.splitlines(keepends=True),
                                 fromfile=str(path), tofile=str(path))
    # a last line without a newline gets one, with diff's marker, so the patch applies
    return "".join(line if line.endswith("\n") else f"{line}\n\\ No newline at end of file\n"
                   for line in lines)


class _PassChoice(click.Choice):  # type: ignore[type-arg]
    """``click.Choice`` of the optimiser's pass names, read from the pass manager only when
    an option value is checked or help is shown (the manager imports every pass)."""

    def __init__(self) -> None:
        super().__init__(())

    @property  # type: ignore[override]
    def choices(self) -> Sequence[str]:
        from ..passes import PASS_NAMES

        return PASS_NAMES

    @choices.setter
    def choices(self, value: Sequence[str]) -> None:
        pass


def _report(sink: DiagnosticSink) -> None:
    text = sink.render()
    if text:
        sys.stderr.write(text)


FILE = click.Path(path_type=Path, dir_okay=True, allow_dash=False)
INCLUDE = click.option(
    "-I",
    "include",
    multiple=True,
    type=click.Path(path_type=Path, file_okay=False),
    metavar="DIR",
    help="Search DIR for imports (repeatable): after the importing file's folder, "
    "before $SKILLC_PATH and the standard library.",
)


APPLICATIONS: dict[str, tuple[str, str, str]] = {
    "demo": (".learn.cli", "demo_group",
             "Record, check and replay demonstrations (JSON Lines of state/action steps)."),
    "eval": (".eval.cli", "eval_group",
             "Run sweeps of episodes on Ray and report their success rates."),
    "learn": (".learn.cli", "learn_command",
              "Learn a behavior tree from DEMOS (JSON Lines) with BT-Espresso."),
    "nlu": (".nlu", "nlu",
            "Natural-language understanding for teaching by dialogue (NL2BT stage I)."),
    "run": (".run", "run_command", "Run FILE (.xml, or .skill compiled on the fly) in a world."),
    "explain": (".explain", "explain_command",
                "Explain why a recorded run failed: LOG is a --trace JSONL file or a .btlog."),
    "teach": (".teach.cli", "teach_command", "Teach the robot skills by talking to it (NL2BT)."),
    "lsp": (".lsp.command", "lsp_command",
            "Run the language server for editors (LSP over stdio; needs the `lsp` extra)."),
    "plan": (".plan.cli", "plan_group",
             "Plan an instruction with a language model over a skill library."),
    "render": (".render", "render_command",
               "Draw FILE (.skill or .xml) as a tree picture (Graphviz's dot must be installed)."),
}
"""Subcommand → (module, attribute, its short help): loaded when the command runs.

To add a command, add its line here (the module must import nothing heavy either).

``skillc --help`` lists them from the short help here without importing them;
``tests/test_cli.py`` checks that each one imports and that its help matches.
"""


def _shorten(text: str, limit: int) -> str:
    if len(text) <= limit:
        return text
    cut = text[: max(limit - 3, 1)].rsplit(" ", 1)[0]
    return f"{cut.rstrip(' ,;:')}..."


class SkillcGroup(click.Group):
    """The ``skillc`` group: lazily loaded application commands, and Ctrl-C as exit 130.

    click turns a ``KeyboardInterrupt`` into ``Aborted!`` with exit status 1 (the
    status of diagnostics); here it becomes :func:`~.interrupts.interrupted`.
    """

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted({*super().list_commands(ctx), *APPLICATIONS})

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        command = super().get_command(ctx, cmd_name)
        if command is None and cmd_name in APPLICATIONS:
            module, attribute, _ = APPLICATIONS[cmd_name]
            command = getattr(importlib.import_module(module, __package__), attribute)
            assert isinstance(command, click.Command)
            self.add_command(command, cmd_name)
        return command

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        names = self.list_commands(ctx)
        limit = formatter.width - 6 - max(len(n) for n in names)
        rows = []
        for name in names:
            command = self.commands.get(name)
            if command is None:
                rows.append((name, _shorten(APPLICATIONS[name][2], limit)))
            elif not command.hidden:
                rows.append((name, command.get_short_help_str(limit)))
        with formatter.section("Commands"):
            formatter.write_dl(rows)

    def make_context(self, info_name: str | None, args: list[str],
                     parent: click.Context | None = None, **extra: Any) -> click.Context:
        try:
            return super().make_context(info_name, args, parent, **extra)
        except KeyboardInterrupt:  # while parsing, or while printing --help
            interrupted()

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt:  # a command that does not say what it has done
            interrupted()
        except click.Abort as exc:  # click.prompt's Ctrl-C
            if isinstance(exc.__context__, KeyboardInterrupt):
                interrupted()
            raise


@click.group(cls=SkillcGroup,
             context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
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


STRICT = click.option(
    "--strict", is_flag=True, help="Effect warnings (W2xx: a `requires` may not hold) are errors."
)


def _strict(sink: Any, strict: bool) -> None:
    if strict:
        from ..effects import make_strict

        make_strict(sink)


@cli.command()
@click.argument("files", nargs=-1, required=True, type=FILE)
@INCLUDE
@STRICT
def check(files: tuple[Path, ...], include: tuple[Path, ...], strict: bool) -> None:
    """Parse and type-check FILES (and what they import); report every problem found."""
    from .. import api

    failed = False
    for path in files:
        with _busy("checking", path):
            result = api.check_path(path, include)
        _strict(result.sink, strict)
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
    type=_PassChoice(),
    help="Print the IR as .skill source to stderr after each run of this pass.",
)
@click.option(
    "--source-map",
    "source_map_path",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Also write a JSON map: each XML node (BT.CPP UID and path) → file:line:col.",
)
@INCLUDE
@STRICT
def compile_command(
    file: Path,
    main: str | None,
    output: Path | None,
    level: int,
    dump_after: str | None,
    include: tuple[Path, ...],
    strict: bool,
    source_map_path: Path | None = None,
) -> None:
    """Compile FILE to BehaviorTree.CPP v4 XML.

    Every skill, primitive and task the file defines or uses becomes a
    <BehaviorTree>; <TreeNodesModel> declares every leaf and subtree with typed
    ports.  The output is deterministic.  -O1/-O2 run the optimiser first
    (docs/optimiser.md); -O0, the default, gives the unoptimised tree.  -O2
    needs pyeda (pip install 'skillc[learn]'): without it the command fails.
    """
    from .. import api

    if level > 0 or dump_after is not None:  # -O0 needs no pass: the manager is not imported
        from ..passes import PASSES, PassUnavailable, passes_at, require_level

        if dump_after is not None and dump_after not in [p.name for p in passes_at(level)]:
            needed = next(p.level for p in PASSES if p.name == dump_after)
            raise click.UsageError(f"--dump-ir-after {dump_after}: that pass runs at -O{needed}")
        try:
            require_level(level)
        except PassUnavailable as err:  # -O2 without pyeda: an error, never a smaller -O2
            raise click.ClickException(str(err)) from err  # one line, naming the extra
    with _busy("compiling", file):
        result = api.compile_path(file, main, level, dump_after, include)
    for dump in result.ir_dumps:
        sys.stderr.write(dump)
    _strict(result.sink, strict)
    _report(result.sink)
    if not result.ok or result.xml is None:
        sys.exit(EXIT_DIAGNOSTICS)
    if source_map_path is not None:
        _write_source_map(result, source_map_path)
    _emit(result.xml, output)


def _write_source_map(result: Any, path: Path) -> None:
    import json

    from ..backends.source_map import source_map

    program = result.optimized if result.optimized is not None else result.program
    scope = None if result.optimized is not None else result.scope
    data = source_map(program, scope, result.main, result.xml)
    _emit(json.dumps(data, indent=1) + "\n", path)


@cli.command()
@click.argument("files", nargs=-1, required=True, type=FILE)
@click.option(
    "--check", "check_only", is_flag=True, help="Write nothing; exit 1 if a file is not formatted."
)
@click.option("-w", "--write", is_flag=True, help="Rewrite the files in place (atomically).")
@click.option(
    "--diff",
    "show_diff",
    is_flag=True,
    help="Write nothing; print a unified diff of what formatting would change, and exit 1 "
    "if a file is not formatted.",
)
def fmt(files: tuple[Path, ...], check_only: bool, write: bool, show_diff: bool) -> None:
    """Print FILES in canonical form (or check, or rewrite them).

    Formatting is idempotent, keeps comments, and never changes the XML that
    a file compiles to.
    """
    from ..formatting import format_path

    if write and (check_only or show_diff):
        raise click.UsageError(f"{'--check' if check_only else '--diff'} and --write exclude "
                               "each other")
    failed = unformatted = False
    for path in files:
        with _busy("formatting", path):
            original, formatted, sink = format_path(path)
        _report(sink)
        if formatted is None:
            failed = True
            continue
        if show_diff:
            if formatted != original:
                _emit(_unified_diff(path, original or "", formatted), None)
                unformatted = True
        elif check_only:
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
    from .. import api

    with _busy("decompiling", file):
        result = api.decompile_path(file)
    _report(result.sink)
    if not result.ok or result.source is None:
        sys.exit(EXIT_DIAGNOSTICS)
    _emit(result.source, output)


@cli.command()
@click.argument("files", nargs=-1, required=True, type=FILE)
@click.option("--json", "as_json", is_flag=True, help="Print the index as JSON, for tools.")
@INCLUDE
def lib(files: tuple[Path, ...], as_json: bool, include: tuple[Path, ...]) -> None:
    """List every skill in FILES: level, parameters, description, callees.

    Levels follow the Fast Learner paper: leaves and primitives are 0, a skill
    is one more than the highest level it calls.
    """
    import json

    from .. import api
    from ..library import Entry, library_index

    entries: list[Entry] = []
    failed = False
    for path in files:
        with _busy("checking", path):
            result = api.check_path(path, include)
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
        if e.contract:
            click.echo(f"      {e.contract}")


def main() -> None:
    """Entry point of the `skillc` console script.

    Ctrl-C anywhere (while a command's modules are still being imported too)
    ends with one line and exit status 130; :class:`SkillcGroup` catches it inside
    click, this outside.
    """
    try:
        cli.main(prog_name="skillc", standalone_mode=True)
    except KeyboardInterrupt:
        interrupted()


_restore_interrupts()  # from here on Ctrl-C is a KeyboardInterrupt that main() turns into 130

if __name__ == "__main__":
    main()
