"""The typed API behind the CLI: load, check, compile, format, decompile.

Every function returns a result holding diagnostics; none raises for bad
user input.  The CLI (``cli.py``) only maps results to output and exit codes.
One thing is not the input's fault and raises: asking for an optimisation
level whose passes need a package that is not installed (``-O2`` without
pyeda) raises :class:`skillc.compiler.passes.PassUnavailable`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from . import ir
from .diagnostics import E_MAIN, E_NESTING, E_TOO_LARGE, W_EMPTY_LIBRARY, DiagnosticSink, suggest
from .frontends.btcpp_xml import DecompileResult
from .frontends.loader import load_program, program_from_text
from .frontends.source import MAX_SOURCE_BYTES, no_cyclic_gc
from .typecheck import Scope, build_scope, check_program


@dataclass
class Result:
    """Diagnostics of a run, plus what it produced."""

    sink: DiagnosticSink = field(default_factory=DiagnosticSink)
    program: ir.Program | None = None
    scope: Scope | None = None

    @property
    def ok(self) -> bool:
        """True when no error was reported."""
        return not self.sink.has_errors

    def render(self) -> str:
        """The diagnostics as text (empty when there are none)."""
        return self.sink.render()


@dataclass
class CompileResult(Result):
    """A compilation: the XML text when it succeeded."""

    xml: str | None = None
    main: str | None = None
    optimized: ir.Program | None = None
    """The program after the passes of ``level`` (None at -O0)."""
    ir_dumps: list[str] = field(default_factory=list)
    """`.skill` source of the IR after the ``dump_after`` pass (for ``--dump-ir-after``)."""


@no_cyclic_gc()
def check_path(path: Path) -> Result:
    """Parse and check a file and its imports."""
    result = Result()
    try:
        result.program = load_program(path, result.sink)
        if result.program is not None:
            result.scope = check_program(result.program, result.sink)
    except RecursionError:
        result.sink.add(E_NESTING, "the input is nested too deeply", ir.Origin(str(path)))
    return result


@no_cyclic_gc()
def check_text(text: str, shown: str = "<input>", base_dir: Path | None = None) -> Result:
    """Parse and check source text (imports resolve from ``base_dir``)."""
    result = Result()
    if len(text) > MAX_SOURCE_BYTES:
        result.sink.add(
            E_TOO_LARGE,
            f"the input is larger than {MAX_SOURCE_BYTES // 2**20} MiB",
            ir.Origin(shown),
        )
        return result
    try:
        result.program = program_from_text(text, shown, result.sink, base_dir)
        if result.program is not None:
            result.scope = check_program(result.program, result.sink)
    except RecursionError:
        result.sink.add(E_NESTING, "the input is nested too deeply", ir.Origin(shown))
    return result


def choose_main(
    program: ir.Program, scope: Scope, main: str | None, sink: DiagnosticSink
) -> str | None:
    """The tree to execute: ``--main``, else the root file's only task (None for a library)."""
    root_defs = [d for d in program.root_module.decls if isinstance(d, ir.Primitive | ir.Skill)]
    if main is not None:
        if main in scope.definitions:
            return main
        names = [d.name for d in scope.definitions.values()]
        sink.add(
            E_MAIN,
            f"there is no task or skill `{main}`",
            ir.Origin(program.root),
            hint=suggest(main, names),
        )
        return None
    tasks = [d for d in root_defs if isinstance(d, ir.Skill) and d.is_task]
    if len(tasks) == 1:
        return tasks[0].name
    if len(tasks) > 1:
        sink.add(
            E_MAIN,
            f"{len(tasks)} tasks are defined ({', '.join(t.name for t in tasks)}): choose one",
            tasks[1].origin,
            hint=f"pass `--main {tasks[0].name}`",
        )
        return None
    if not root_defs:
        sink.add(
            W_EMPTY_LIBRARY, "the file defines no skill, primitive or task", ir.Origin(program.root)
        )
    return None


def _require_level(level: int) -> None:
    """Raise ``PassUnavailable`` now when ``-O<level>`` cannot run (before any work is done)."""
    if level > 0:
        from .passes import require_level

        require_level(level)


@no_cyclic_gc()
def compile_program(
    result: CompileResult, main: str | None, level: int = 0, dump_after: str | None = None
) -> CompileResult:
    """Optimise (``level`` 0–2, see ``docs/optimiser.md``) and lower a checked program to XML.

    Raises :class:`skillc.compiler.passes.PassUnavailable` when a pass of ``level``
    needs a package that is not installed (pyeda for ``-O2``).
    """
    from .backends.btcpp_xml import emit_xml

    _require_level(level)
    if result.program is None or result.scope is None or not result.ok:
        return result
    chosen = choose_main(result.program, result.scope, main, result.sink)
    if not result.ok:
        return result
    try:
        program, scope = result.program, result.scope
        if level > 0 or dump_after is not None:
            from .passes import optimize

            keep = () if chosen is None else (chosen,)
            program = optimize(
                program, level, dump_after, keep=keep, on_dump=result.ir_dumps.append
            )
            scope = build_scope(program, DiagnosticSink())
            result.optimized = program
        result.xml = emit_xml(program, scope, chosen).decode("utf-8")
    except RecursionError:
        result.sink.add(
            E_NESTING, "the program is nested too deeply", ir.Origin(result.program.root)
        )
    result.main = chosen
    return result


@no_cyclic_gc()
def compile_path(
    path: Path, main: str | None = None, level: int = 0, dump_after: str | None = None
) -> CompileResult:
    """Compile a `.skill` file to BehaviorTree.CPP v4 XML text (``-O<level>``).

    Raises :class:`skillc.compiler.passes.PassUnavailable` when ``-O<level>``
    cannot run here (``-O2`` without pyeda), before reading the file.
    """
    _require_level(level)
    checked = check_path(path)
    result = CompileResult(sink=checked.sink, program=checked.program, scope=checked.scope)
    return compile_program(result, main, level, dump_after)


@no_cyclic_gc()
def compile_text(
    text: str,
    main: str | None = None,
    shown: str = "<input>",
    base_dir: Path | None = None,
    level: int = 0,
    dump_after: str | None = None,
) -> CompileResult:
    """Compile source text to XML text (``-O<level>``); raises like :func:`compile_path`."""
    _require_level(level)
    checked = check_text(text, shown, base_dir)
    result = CompileResult(sink=checked.sink, program=checked.program, scope=checked.scope)
    return compile_program(result, main, level, dump_after)


def decompile_path(path: Path) -> DecompileResult:
    """Import a BehaviorTree.CPP v4 XML file as an IR module (``.source`` holds its `.skill` text)."""
    from .frontends.btcpp_xml import decompile_path as _decompile

    return _decompile(path)
