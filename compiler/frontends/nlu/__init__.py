"""Natural-language understanding for teaching by dialogue (NL2BT, processing stage I).

JointBERT intent detection and slot filling on a pretrained MiniLM encoder,
a generator for the 3C-assembly training data, and the synonymous-skill module.
Importing this package needs no numpy or torch.  :func:`load_parser` and
:func:`load_synonym_model` need numpy, tokenizers and safetensors (the model runs
in numpy, :mod:`.bert`); only training imports torch and transformers.  See
``docs/nlu.md``.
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
    require_extra,
)
from .loading import load_parser, load_synonym_model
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
