"""The optimiser: IR → IR passes, one module per pass, run by :mod:`.manager`.

``optimize(program, level)`` runs the passes that ``-O<level>`` enables, in
the order of :data:`PASSES`, until a round changes nothing.  See
``docs/optimiser.md``.
"""

from __future__ import annotations

from .manager import (
    LEVELS,
    MAX_ROUNDS,
    PASS_NAMES,
    PASSES,
    Pass,
    PassUnavailable,
    dump_program,
    optimize,
    passes_at,
    require_level,
)

__all__ = [
    "LEVELS",
    "MAX_ROUNDS",
    "PASSES",
    "PASS_NAMES",
    "Pass",
    "PassUnavailable",
    "dump_program",
    "optimize",
    "passes_at",
    "require_level",
]
