"""The pass manager: the passes in order, and the loop that runs them to a fixpoint.

Like sqlglot's ``optimizer.optimize``: ``PASSES`` lists every pass once, in
the order they run; :func:`optimize` runs the ones enabled at the requested
level, in that order, again and again until a whole round changes nothing
(each pass returns the very same object when it has nothing to do, so the
test is ``is``).  A pass that takes keyword arguments (``keep``) gets them
from :func:`optimize`, by name.
"""

from __future__ import annotations

import inspect
import sys
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import PurePath

from .. import ir
from ..backends.skill_source import format_module
from .dead_branches import dead_branches
from .drop_unused import drop_unused
from .errors import PassUnavailable as PassUnavailable  # re-exported; errors.py says why
from .flatten import flatten
from .merge_subtrees import merge_subtrees
from .minimize_conditions import minimize_conditions, require_pyeda
from .rewrite import log

PassFunction = Callable[..., ir.Program]


@dataclass(frozen=True)
class Pass:
    """One pass: its function (named like its module), the level that enables it, a summary.

    ``requires``, when given, raises :class:`PassUnavailable` if a package the
    pass needs is missing; :func:`optimize` calls it before running anything.
    """

    function: PassFunction
    level: int
    summary: str
    requires: Callable[[], None] | None = None
    options: frozenset[str] = field(init=False)

    def __post_init__(self) -> None:
        params = inspect.signature(self.function).parameters.values()
        names = frozenset(p.name for p in params if p.kind is inspect.Parameter.KEYWORD_ONLY)
        object.__setattr__(self, "options", names)

    @property
    def name(self) -> str:
        """The pass's name, as ``--dump-ir-after`` takes it."""
        return self.function.__name__


PASSES: tuple[Pass, ...] = (
    Pass(minimize_conditions, 2, "minimise conditions with Espresso (checked with pyeda)",
         requires=require_pyeda),
    Pass(dead_branches, 1, "fold constants, drop unreachable statements and no-op decorators"),
    Pass(flatten, 1, "splice nested sequences/fallbacks and nested and/or"),
    Pass(merge_subtrees, 2, "share repeated blocks and equal skills as one subtree"),
    Pass(drop_unused, 1, "drop definitions, aliases and leaves no task reaches"),
)
"""Every pass, in the order a round runs them."""

PASS_NAMES: tuple[str, ...] = tuple(p.name for p in PASSES)
LEVELS = (0, 1, 2)
"""``-O0`` runs nothing (the XML mirrors the source), ``-O1`` the cheap structural passes,
``-O2`` all."""
MAX_ROUNDS = 10
"""Rounds before the loop stops even without a fixpoint (a note is logged)."""


def passes_at(level: int) -> tuple[Pass, ...]:
    """The passes that ``-O<level>`` runs, in order."""
    return tuple(p for p in PASSES if p.level <= level)


def require_level(level: int) -> None:
    """Raise :class:`PassUnavailable` when a pass of ``-O<level>`` lacks a package it needs."""
    for p in passes_at(level):
        if p.requires is not None:
            p.requires()


def _to_stderr(text: str) -> None:
    sys.stderr.write(text)


def dump_program(program: ir.Program, header: str) -> str:
    """The program as `.skill` source, one section per module, under a ``#`` header."""
    parts = [f"# ---- {header}\n"]
    for module in program.modules:
        parts.append(f"# ---- module {PurePath(module.path).name}\n")
        parts.append(format_module(module))
    return "".join(parts)


def optimize(
    program: ir.Program,
    level: int,
    dump_after: str | None = None,
    *,
    keep: Iterable[str] = (),
    on_dump: Callable[[str], None] | None = None,
) -> ir.Program:
    """Run the passes of ``level`` on a checked program until nothing changes.

    ``keep`` names definitions that must survive as they are (the ``--main``
    tree).  With ``dump_after``, the program is printed as `.skill` source
    after every run of that pass (one per round), through ``on_dump``
    (default: standard error).  Raises :class:`PassUnavailable` before any
    pass runs when one of them needs a package that is not installed.
    """
    if level not in LEVELS:
        raise ValueError(f"optimisation level must be one of {LEVELS}, not {level}")
    if dump_after is not None and dump_after not in PASS_NAMES:
        raise ValueError(f"unknown pass `{dump_after}`; passes: {', '.join(PASS_NAMES)}")
    require_level(level)
    dump = on_dump if on_dump is not None else _to_stderr
    options = {"keep": frozenset(keep)}
    enabled = passes_at(level)
    for round_number in range(1, MAX_ROUNDS + 1):
        start = program
        for p in enabled:
            before = program
            program = p.function(program, **{k: v for k, v in options.items() if k in p.options})
            if p.name == dump_after:
                state = "" if program is not before else ", unchanged"
                dump(dump_program(program, f"after {p.name} (round {round_number}{state})"))
        if program is start:
            return program
    log.info("optimize: no fixpoint after %d rounds; keeping the last program", MAX_ROUNDS)
    return program
