"""The taught skill library: IR declarations, checked, saved as `.skill` source and XML.

A library directory holds

* ``library.skill`` — ``import "assembly"`` (the world's primitives) and every
  skill, task and alias taught so far, as canonical `.skill` source that a
  person can read, edit and compile (``skillc check``, ``skillc fmt``);
* ``library.xml`` — the same library lowered to BehaviorTree.CPP v4 XML
  (every taught tree and every primitive it reaches; no main tree: pick one
  with ``skillc run library.xml --main NAME``).

Both files are rewritten after every change with
:func:`skillc.compiler.fileio.write_atomically` (temporary file, fsync,
``os.replace``): a reader, or a process killed mid-save, sees the previous
or the new version of each file, never a torn one.  ``library.skill`` is
written first; it is the file a session loads.
"""

from __future__ import annotations

import dataclasses
import functools
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

from ... import ir
from ...backends.btcpp_xml import emit_xml
from ...backends.skill_source import format_module
from ...diagnostics import DiagnosticSink
from ...frontends.loader import load_program, program_from_text
from ...typecheck import Scope, check_program

SOURCE_NAME = "library.skill"
XML_NAME = "library.xml"
STEP_TASK = "_teach_step"
"""The throw-away task that runs one instruction (never saved)."""

HEADER = (
    "# Skills taught by dialogue (`skillc teach`).  This file is rewritten after\n"
    "# every change; edit it between sessions if you like (comments are not kept).\n"
)

TaughtDecl = ir.Skill | ir.Alias


class LibraryError(Exception):
    """The library does not check (a broken hand edit, or a bug); the text is the diagnostics."""


@dataclass(frozen=True)
class SaveReport:
    """What :meth:`SkillLibrary.save` wrote."""

    source: Path
    xml: Path
    subtrees: int
    """``<BehaviorTree>`` elements in ``library.xml`` (taught trees plus the primitives they use)."""


@functools.lru_cache(maxsize=8)
def _imported_modules(imports: tuple[str, ...], base_dir: str) -> tuple[ir.Module, ...]:
    """The modules that ``import`` lines pull in (parsed once per process)."""
    sink = DiagnosticSink()
    text = "".join(f'import "{name}"\n' for name in imports)
    program = program_from_text(text, "<library imports>", sink, Path(base_dir))
    if program is None or sink.has_errors:
        raise LibraryError(sink.render())
    return program.modules[:-1]


@dataclass
class SkillLibrary:
    """The declarations a dialogue taught, on top of a world's standard library.

    ``decls`` holds taught skills, tasks and aliases in the order they were
    learned (a hand-edited file may add other declarations; they are kept).
    """

    imports: tuple[str, ...] = ("assembly",)
    decls: list[ir.Decl] = field(default_factory=list)
    directory: Path | None = None
    _scope: Scope | None = field(default=None, init=False, repr=False)

    # ---------------------------------------------------------------- loading

    @classmethod
    def open(cls, directory: Path | None, stdlib: str = "assembly") -> SkillLibrary:
        """The library saved in ``directory``, or a new one importing ``stdlib``."""
        if directory is not None and directory.is_dir():
            _remove_stale_temporaries(directory)
        if directory is None or not (directory / SOURCE_NAME).is_file():
            return cls(imports=(stdlib,), directory=directory)
        path = directory / SOURCE_NAME
        sink = DiagnosticSink()
        program = load_program(path, sink)
        if program is None or sink.has_errors:
            raise LibraryError(sink.render())
        check_program(program, sink)
        if sink.has_errors:
            raise LibraryError(sink.render())
        module = program.root_module
        imports = tuple(d.path for d in module.decls if isinstance(d, ir.Import))
        decls: list[ir.Decl] = [d for d in module.decls if not isinstance(d, ir.Import)]
        return cls(imports=imports or (stdlib,), decls=decls, directory=directory)

    # ---------------------------------------------------------------- queries

    @property
    def path(self) -> str:
        """The name diagnostics use for the library module."""
        return str(self.directory / SOURCE_NAME) if self.directory is not None else "<library>"

    def module(self, extra: Iterable[ir.Decl] = ()) -> ir.Module:
        """The library as one module (imports first), with ``extra`` declarations appended."""
        imports = tuple(ir.Import(name) for name in self.imports)
        return ir.Module(self.path, (*imports, *self.decls, *extra))

    def _base_dir(self) -> str:
        return str((self.directory or Path.cwd()).resolve())

    def program(self, extra: Iterable[ir.Decl] = ()) -> ir.Program:
        """The library module and everything it imports."""
        deps = _imported_modules(self.imports, self._base_dir())
        module = self.module(extra)
        return ir.Program((*deps, module), module.path)

    def check(self, extra: Iterable[ir.Decl] = ()) -> tuple[ir.Program, Scope]:
        """Type-check the library (plus ``extra``); raises LibraryError on an error."""
        program = self.program(extra)
        sink = DiagnosticSink()
        scope = check_program(program, sink)
        if sink.has_errors:
            raise LibraryError(sink.render())
        return program, scope

    @property
    def scope(self) -> Scope:
        """The scope of the checked library (cached until the next change)."""
        if self._scope is None:
            self._scope = self.check()[1]
        return self._scope

    def taught(self) -> list[ir.Skill]:
        """The skills and tasks of the library itself (not the imported primitives)."""
        return [d for d in self.decls if isinstance(d, ir.Skill)]

    def aliases(self) -> list[ir.Alias]:
        """The aliases of the library itself."""
        return [d for d in self.decls if isinstance(d, ir.Alias)]

    def definition(self, name: str) -> ir.Primitive | ir.Skill | None:
        """The primitive, skill or task ``name`` stands for (through aliases), or None."""
        return self.scope.definitions.get(self.scope.resolve_alias(name))

    def symbol_kind(self, name: str) -> str | None:
        """``object`` or ``location`` for a declared world symbol, else None."""
        decl = self.scope.symbols.get(name)
        return decl.kind if decl is not None else None

    def names(self) -> set[str]:
        """Every top-level name in scope (taught or imported)."""
        return self.scope.all_names()

    # ---------------------------------------------------------------- changes

    def add(self, decl: TaughtDecl) -> None:
        """Add a taught declaration; raises LibraryError (and keeps the old state) if it breaks."""
        before = list(self.decls)
        self.decls.append(decl)
        self._scope = None
        try:
            _ = self.scope
        except LibraryError:
            self.decls = before
            self._scope = None
            raise

    def merge_equal_skills(self) -> list[tuple[str, str]]:
        """Turn each taught skill equal to an earlier one (up to parameter names) into an alias.

        Uses :func:`skillc.compiler.passes.merge_subtrees.canonical_definition`
        (same parameter types in order, same body once parameters are numbered).
        Calls of the merged skill are rewritten to the kept one (keyword
        arguments renamed by position).  Returns ``(merged, kept)`` pairs.
        """
        from ...passes.merge_subtrees import canonical_definition

        first: dict[object, ir.Skill] = {}
        replaced: dict[str, ir.Skill] = {}
        for decl in self.decls:
            if isinstance(decl, ir.Skill):
                key = canonical_definition(decl)
                if key in first:
                    replaced[decl.name] = first[key]
                else:
                    first[key] = decl
        if not replaced:
            return []
        dups = {d.name: d for d in self.decls if isinstance(d, ir.Skill) and d.name in replaced}

        def rename(call: ir.Call) -> ir.Call:
            kept = replaced.get(call.name)
            if kept is None:
                return call
            mapping = {
                p.name: q.name for p, q in zip(dups[call.name].params, kept.params, strict=True)
            }
            args = tuple(
                a if a.keyword is None else dataclasses.replace(a, keyword=mapping[a.keyword])
                for a in call.args
            )
            return dataclasses.replace(call, name=kept.name, args=args)

        out: list[ir.Decl] = []
        for decl in self.decls:
            if isinstance(decl, ir.Skill) and decl.name in replaced:
                out.append(ir.Alias(decl.name, replaced[decl.name].name, origin=decl.origin))
            elif isinstance(decl, ir.Skill):
                out.append(dataclasses.replace(decl, body=_map_calls(decl.body, rename)))
            else:
                out.append(decl)
        self.decls = out
        self._scope = None
        return [(name, kept.name) for name, kept in replaced.items()]

    # ---------------------------------------------------------------- output

    def source(self) -> str:
        """``library.skill``: a header comment and the library in canonical form."""
        return HEADER + "\n" + format_module(self.module())

    def xml(self) -> str:
        """``library.xml``: every taught tree and the primitives it reaches; no main tree."""
        program, scope = self.check()
        return emit_xml(program, scope, None).decode("utf-8")

    def step_xml(self, stmt: ir.Call) -> str:
        """XML whose main tree :data:`STEP_TASK` runs one call (only what it reaches)."""
        step = ir.Skill(STEP_TASK, (), (stmt,), is_task=True, origin=stmt.origin)
        deps = _imported_modules(self.imports, self._base_dir())
        lib = self.module()
        step_module = ir.Module("<teaching step>", (step,))
        program = ir.Program((*deps, lib, step_module), step_module.path)
        sink = DiagnosticSink()
        scope = check_program(program, sink)
        if sink.has_errors:
            raise LibraryError(sink.render())
        return emit_xml(program, scope, STEP_TASK).decode("utf-8")

    def save(self) -> SaveReport:
        """Write ``library.skill`` then ``library.xml`` into :attr:`directory`, atomically."""
        from ...fileio import write_atomically

        if self.directory is None:
            raise LibraryError("the library has no directory to be saved in")
        source = self.source()
        xml = self.xml()
        self.directory.mkdir(parents=True, exist_ok=True)
        src_path = self.directory / SOURCE_NAME
        xml_path = self.directory / XML_NAME
        from ..interrupts import deferred

        with deferred():  # Ctrl-C waits until both files are written: they always match
            write_atomically(src_path, source.encode("utf-8"))
            write_atomically(xml_path, xml.encode("utf-8"))
            _fsync_directory(self.directory)
        return SaveReport(src_path, xml_path, xml.count("<BehaviorTree "))

    def subtree_count(self) -> int:
        """How many ``<BehaviorTree>`` elements ``library.xml`` holds."""
        return self.xml().count("<BehaviorTree ")


def _map_calls(body: ir.Body, fn: Callable[[ir.Call], ir.Call]) -> ir.Body:
    """``body`` with ``fn`` applied to every call inside it (nested bodies included)."""

    def visit(node: ir.Node) -> ir.Node:
        return fn(node) if isinstance(node, ir.Call) else node

    return tuple(cast(ir.Stmt, ir.transform(stmt, visit)) for stmt in body)


def _remove_stale_temporaries(directory: Path) -> None:
    """Delete temporary files that a process killed mid-save left behind."""
    for name in (SOURCE_NAME, XML_NAME):
        for stale in directory.glob(f".{name}.*.tmp"):
            stale.unlink(missing_ok=True)


def _fsync_directory(directory: Path) -> None:
    """Make the renames durable (best effort: not every platform can open a directory)."""
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
