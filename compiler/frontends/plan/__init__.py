"""LLM answers → IR: a planner's answer is *data*, parsed by the real `.skill` parser.

An answer (the text a language model returned) must hold one ``task plan { … }``
in the skill language, optionally inside a fenced code block and optionally
preceded by ``import`` lines.  :func:`parse_answer` enforces, before anything
is loaded:

* a size limit (:data:`MAX_ANSWER_CHARS`) on the answer and on the plan;
* only the library's own imports (any other ``import`` is refused *unread*: no
  file or URL that the answer names is ever opened);
* exactly one declaration besides imports: the task ``plan`` (an answer cannot
  declare leaves, symbols or skills, so it cannot widen the library).

Nothing here evaluates the answer: no ``eval``, ``exec`` or ``pickle`` (a test
greps this package and ``skillc.compiler.apps.plan`` for them).  Positions in
the diagnostics are the plan's lines, plus the character offset of the plan
inside the answer and the JSON pointer of the answer in the transcript.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field

from ... import ir
from ...diagnostics import DiagnosticSink
from ..source import parse_module

MAX_ANSWER_CHARS = 16_000
"""Longer answers are refused without being parsed."""
MAX_PLAN_CALLS = 64
"""A plan with more steps than this is refused (a runaway generation)."""
PLAN_TASK = "plan"
ANSWER_POINTER = "/choices/0/message/content"
"""Where the answer lies in an OpenAI-style response (the transcripts' JSON pointer)."""

_FENCE = re.compile(r"```[A-Za-z0-9_+-]*[ \t]*\n(.*?)```", re.DOTALL)


@dataclass(frozen=True, slots=True)
class Problem:
    """One reason an answer is not a plan, in source terms."""

    message: str
    line: int = 0
    col: int = 0
    offset: int = 0
    """Character offset into the answer (0 when the problem is the whole answer)."""

    def as_json(self) -> dict[str, object]:
        """A JSON-ready dict, with the answer's JSON pointer."""
        return {
            "message": self.message,
            "line": self.line,
            "col": self.col,
            "pointer": ANSWER_POINTER,
            "offset": self.offset,
        }

    def render(self) -> str:
        """``line L: message`` (or the message alone)."""
        return f"line {self.line}: {self.message}" if self.line else self.message


@dataclass
class ParsedAnswer:
    """The plan source cut out of an answer, its module, and what was wrong with it."""

    source: str
    offset: int
    module: ir.Module | None = None
    problems: list[Problem] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """True when the answer is a well-formed plan (not yet type-checked)."""
        return self.module is not None and not self.problems

    @property
    def task(self) -> ir.Skill | None:
        """The ``task plan``, when there is one."""
        if self.module is None:
            return None
        for decl in self.module.decls:
            if isinstance(decl, ir.Skill) and decl.name == PLAN_TASK:
                return decl
        return None


def extract_plan(answer: str) -> tuple[str, int]:
    """The plan text in ``answer`` and its offset: the fenced block holding ``task``, else all."""
    for match in _FENCE.finditer(answer):
        if "task" in match.group(1):
            return match.group(1), match.start(1)
    start = answer.find("import ")
    task = answer.find("task ")
    if task < 0:
        return answer, 0
    begin = start if 0 <= start < task else task
    return answer[begin:], begin


def line_offset(text: str, line: int, col: int) -> int:
    """The character offset of 1-based ``line``/``col`` in ``text``."""
    if line <= 0:
        return 0
    lines = text.splitlines(keepends=True)
    return sum(len(t) for t in lines[: line - 1]) + max(col - 1, 0)


def parse_answer(answer: str, allowed_imports: Iterable[str], shown: str = "<plan>") -> ParsedAnswer:
    """Cut the plan out of ``answer``, parse it, and refuse what a plan may not contain."""
    if len(answer) > MAX_ANSWER_CHARS:
        parsed = ParsedAnswer("", 0)
        parsed.problems.append(
            Problem(f"the answer is {len(answer)} characters; the limit is {MAX_ANSWER_CHARS}")
        )
        return parsed
    source, offset = extract_plan(answer)
    parsed = ParsedAnswer(source, offset)
    sink = DiagnosticSink()
    module = parse_module(source, shown, sink)
    for diag in sink.diagnostics:
        parsed.problems.append(_problem(diag.message, diag.origin, source, offset))
    if module is None:
        return parsed
    allowed = set(allowed_imports)
    tasks = 0
    for decl in module.decls:
        where = decl.origin
        if isinstance(decl, ir.Import):
            if decl.path not in allowed:
                parsed.problems.append(_problem(
                    f'import "{decl.path}" is refused: a plan may import only the library '
                    f"({', '.join(sorted(allowed))})", where, source, offset))
        elif isinstance(decl, ir.Skill) and decl.is_task and decl.name == PLAN_TASK:
            tasks += 1
            calls = sum(1 for _ in ir.calls_of(decl))
            if calls > MAX_PLAN_CALLS:
                parsed.problems.append(_problem(
                    f"the plan has {calls} calls; the limit is {MAX_PLAN_CALLS}", where, source,
                    offset))
        else:
            name = getattr(decl, "name", type(decl).__name__)
            parsed.problems.append(_problem(
                f"`{name}`: a plan may only contain `task {PLAN_TASK} {{ … }}`, not other "
                "declarations", where, source, offset))
    if tasks != 1:
        parsed.problems.append(Problem(
            f"the answer must hold exactly one `task {PLAN_TASK} {{ … }}` (found {tasks})"))
    parsed.module = module
    return parsed


def _problem(message: str, origin: ir.Origin | None, source: str, offset: int) -> Problem:
    line = origin.line if origin is not None else 0
    col = origin.col if origin is not None else 0
    return Problem(message, line, col, offset + line_offset(source, line, col))


def with_imports(module: ir.Module, imports: Iterable[str]) -> ir.Module:
    """``module`` with its imports replaced by ``imports`` (the library, in order)."""
    body = tuple(d for d in module.decls if not isinstance(d, ir.Import))
    return ir.Module(module.path, (*(ir.Import(name) for name in imports), *body))
