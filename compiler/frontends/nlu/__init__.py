"""Natural-language understanding for teaching by dialogue (NL2BT, processing stage I).

JointBERT intent detection and slot filling on a pretrained MiniLM encoder,
a generator for the 3C-assembly training data, and the synonymous-skill module.
Importing this package needs no torch; :func:`load_parser` and
:func:`load_synonym_model` do.  See ``docs/nlu.md``.
"""

from __future__ import annotations

from .api import (
    INSTALL_HINT,
    INTENTS,
    SLOTS,
    NluError,
    NluUnavailable,
    Parse,
    Parser,
    SlotSpan,
    SynonymModel,
    load_parser,
    load_synonym_model,
    require_extra,
)
from .paths import default_model_dir, default_synonyms_path, skillc_home

__all__ = [
    "INSTALL_HINT",
    "INTENTS",
    "SLOTS",
    "NluError",
    "NluUnavailable",
    "Parse",
    "Parser",
    "SlotSpan",
    "SynonymModel",
    "default_model_dir",
    "default_synonyms_path",
    "load_parser",
    "load_synonym_model",
    "require_extra",
    "skillc_home",
]
