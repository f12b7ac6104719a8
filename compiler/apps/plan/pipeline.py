"""Decider → Critic → repairs: one instruction to a checked plan.

Round 0 asks the backend for a plan; each later round (at most
``max_repairs``) sends the Critic's diagnostics back.  The answer is parsed
by :func:`skillc.compiler.frontends.plan.parse_answer` (data only), its
imports are replaced by the library's, then it is type-checked, dry-run in
the scripted world and, with a world, run there with the goal check.
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ... import api, ir
from ...backends.skill_source import format_module
from ...frontends.plan import ParsedAnswer, Problem, parse_answer, with_imports
from ...frontends.plan.grammar import PlanJSONError, plan_from_json, plan_grammar, plan_schema
from ...typecheck import Scope
from . import critic
from .backends import Backend, BackendError, Request
from .prompt import DEFAULT_BUDGET, build_messages, compact_prompt


class PlanError(Exception):
    """The library cannot be used (it does not check); the message is the diagnostics."""


@dataclass
class Library:
    """The library files a plan imports, and their checked scope."""

    files: tuple[Path, ...]
    scope: Scope

    @property
    def imports(self) -> tuple[str, ...]:
        """The import names a plan uses (the files' stems; their folders are searched)."""
        return tuple(f.stem for f in self.files)

    @property
    def include(self) -> tuple[Path, ...]:
        """The folders to search for those imports."""
        return tuple(dict.fromkeys(f.resolve().parent for f in self.files))

    @classmethod
    def load(cls, files: Sequence[Path]) -> Library:
        """Check the library files together (raises PlanError)."""
        text = "".join(f'import "{f.stem}"\n' for f in files)
        include = tuple(dict.fromkeys(f.resolve().parent for f in files))
        for f in files:
            if not f.is_file():
                raise PlanError(f"{f}: error: no such library file")
        result = api.check_text(text, "<library>", include=include)
        if not result.ok or result.scope is None:
            raise PlanError(result.render())
        return cls(tuple(files), result.scope)


@dataclass
class Outcome:
    """What ``skillc plan`` found; :meth:`summary` is the last stdout line."""

    instruction: str
    source: str | None = None
    xml: str | None = None
    valid: bool = False
    typechecked: bool = False
    repairs: int = 0
    dry_run: bool = False
    goal: bool | None = None
    tokens: int = 0
    seconds: float = 0.0
    problems: list[Problem] = field(default_factory=list)
    detail: str = ""

    def summary(self) -> dict[str, Any]:
        """The JSON summary of the issue: valid, typechecked, repairs, dry_run, goal…"""
        return {
            "instruction": self.instruction,
            "valid": self.valid,
            "typechecked": self.typechecked,
            "repairs": self.repairs,
            "dry_run": self.dry_run,
            "goal": self.goal,
            "tokens": self.tokens,
            "seconds": round(self.seconds, 3),
        }

    @property
    def ok(self) -> bool:
        """A checked plan exists (and its goal passed, when one was asked for)."""
        return self.typechecked and self.dry_run and self.goal is not False


def _render(problems: Sequence[Problem]) -> str:
    return "\n".join(f"- {p.render()}" for p in problems) or "- (no detail)"


def plan(
    instruction: str,
    library: Library,
    backend: Backend,
    *,
    world: str | None = None,
    goal: str | None = None,
    seed: int = 0,
    options: Mapping[str, Any] | None = None,
    max_repairs: int = 3,
    structured: bool = True,
    budget: int = DEFAULT_BUDGET,
    scene: str | None = None,
) -> Outcome:
    """Ask, check and repair until a plan passes the Critic or the repairs run out."""
    start = time.perf_counter()
    out = Outcome(instruction)
    schema = plan_schema(library.scope) if structured else None
    grammar = plan_grammar(library.scope, library.imports)
    if scene is None and world is not None:
        scene = critic.scene_text(world, seed, options)
    feedback: list[tuple[str, str]] = []
    for round_ in range(max_repairs + 1):
        out.repairs = round_
        messages = build_messages(instruction, library.scope, library.imports, scene, feedback,
                                  budget)
        try:
            request = Request(instruction, round_, messages, schema, grammar,
                              compact_prompt(instruction, library.scope, scene, feedback))
            completion = backend.complete(request)
        except BackendError as exc:
            out.problems = [Problem(f"the {backend.name} backend failed: {exc}")]
            break
        out.tokens += completion.tokens
        answer = completion.text
        problems = _check(out, answer, completion.structured, library, world, goal, seed, options)
        if not problems:
            break
        out.problems = problems
        feedback.append((answer, _render(problems)))
    out.seconds = time.perf_counter() - start
    return out


def _check(
    out: Outcome, answer: str, structured: bool, library: Library, world: str | None,
    goal: str | None, seed: int, options: Mapping[str, Any] | None,
) -> list[Problem]:
    """Run the Critic's stages over one answer, filling ``out``; the problems ([] = passed)."""
    out.valid = out.typechecked = out.dry_run = False
    out.goal = None if goal is None else False
    text = answer
    if structured:
        try:
            text = plan_from_json(answer, library.imports)
        except PlanJSONError as exc:
            return [Problem(str(exc))]
    parsed: ParsedAnswer = parse_answer(text, library.imports)
    if not parsed.ok or parsed.module is None:
        return parsed.problems
    out.valid = True
    out.source = format_module(with_imports(parsed.module, library.imports)).rstrip("\n") + "\n"
    # check the model's own text, so that lines in the diagnostics are the lines it wrote:
    # missing library imports go in front of its first line (no line moves)
    have = {d.path for d in parsed.module.decls if isinstance(d, ir.Import)}
    prefix = "".join(f'import "{name}" ' for name in library.imports if name not in have)
    source = prefix + parsed.source
    verdict = critic.typecheck(source, library.include, parsed.offset - len(prefix))
    if not verdict.ok or verdict.xml is None:
        return verdict.problems
    out.typechecked = True
    out.xml = verdict.xml
    dry = critic.dry_run(verdict.xml, source)
    if not dry.ok:
        return dry.problems
    out.dry_run = True
    out.detail = f"dry run: {dry.detail}"
    if world is not None:
        run = critic.execute(verdict.xml, source, world, seed, goal, options)
        out.detail += f"; {world}: {run.detail}"
        if goal is not None:
            out.goal = run.ok
        if not run.ok:
            return run.problems
    return []


def source_for(outcome_source: str, library: Library, output: Path) -> str:
    """The plan's text with each import written relative to ``output``'s folder."""
    lines = outcome_source.splitlines(keepends=True)
    base = output.resolve().parent
    out = []
    names = {f.stem: f for f in library.files}
    for line in lines:
        stripped = line.strip()
        if stripped.startswith('import "') and stripped.endswith('"'):
            name = stripped[len('import "'):-1]
            if name in names:
                rel = os.path.relpath(names[name].resolve().with_suffix(""), base)
                line = f'import "{Path(rel).as_posix()}"\n'
        out.append(line)
    return "".join(out)
