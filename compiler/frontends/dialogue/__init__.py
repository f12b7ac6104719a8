"""Dialogue → IR: NL2BT processing stage II and BT-Generation.

An utterance goes through the NLU (stage I, :mod:`skillc.compiler.frontends.nlu`),
then :mod:`.stage2` (look the skill up: Learn / Call / Confirm Synonym /
Completion / Answer / UNK), then :mod:`.generation` (NL2BT Algorithm 1 with a
stack, producing IR skills with parameters).  :mod:`.language` is the seam
for a natural language and :mod:`.lang_en` its English data.  This package
only translates; the teaching REPL, the sessions that run each instruction
in a world and the library store are an application
(:mod:`skillc.compiler.apps.teach`).  See ``docs/teaching.md``.
"""

from __future__ import annotations

from .generation import BTGeneration, Frame, generalise
from .language import Language, Replies
from .stage2 import (
    Act,
    Context,
    Decision,
    Instruction,
    LibraryView,
    PendingSynonym,
    bind,
    decide,
)


def get_language(code: str) -> Language:
    """The language registered under ``code`` (raises KeyError listing the known ones)."""
    # Imported here: the language data (and the NLU lexicon it reuses) loads only when asked
    # for.  The language modules import .language, never this package: no cycle.
    from .lang_en import ENGLISH

    languages = {ENGLISH.code: ENGLISH}
    try:
        return languages[code]
    except KeyError:
        raise KeyError(f"no dialogue language {code!r}; known: {', '.join(languages)}") from None


__all__ = [
    "Act",
    "BTGeneration",
    "Context",
    "Decision",
    "Frame",
    "Instruction",
    "Language",
    "LibraryView",
    "PendingSynonym",
    "Replies",
    "bind",
    "decide",
    "generalise",
    "get_language",
]
