"""The one seam between the NLU and a natural language.

Everything language-specific — vocabularies and templates of the data
generator, how words are spaced and split, keyboard typos, the pretrained
encoder (and its tokenizer), the synonym pairs and the hand-written
robustness set — hangs off a :class:`Language`.  Adding a language is a new
``lang/<code>/`` package that defines ``LANGUAGE``; no other code changes.
"""

from __future__ import annotations

import importlib
import random
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

#: A piece of an utterance and its slot label (None: outside every slot).
Segment = tuple[str, str | None]


@dataclass(frozen=True)
class Language:
    """What the NLU needs to know about one natural language.

    Attributes:
        code: ISO code, also the package name under ``lang/``.
        name: human-readable name.
        encoder_dir: returns the directory of the pretrained BERT encoder and its
            tokenizer (config.json, model.safetensors, tokenizer files).
        sample: draws one utterance of an intent as labelled segments.
        decorate: adds fillers, politeness, punctuation and case changes.
        intent_weights: how often the generator draws each intent.
        separator: the text between two segments (a space in English, "" in Chinese).
        word_pattern: a regex whose matches are the words the tagger labels
            (it must agree with the encoder's pre-tokenizer).
        keyboard_neighbours: letters and the keys next to them, for typos.
        typo_rate: the share of utterances that get character edits.
        humanize: turns a library skill name (``OpenPump``) into words (``open pump``).
        canonical_skill: maps a parsed skill phrase (and its other slots) to a
            library skill of the assembly cell, or None.
        data_dir: where ``pairs.tsv`` and ``robustness.jsonl`` live, and the
            ``model/`` directory of the trained model shipped with skillc (if any).
        encoder_name: how model metadata names the pretrained encoder (never a path:
            the directory is resolved with `encoder_dir` when a model loads).
    """

    code: str
    name: str
    encoder_dir: Callable[[], Path]
    sample: Callable[[random.Random, str], list[Segment]]
    decorate: Callable[[random.Random, list[Segment], str], list[Segment]]
    intent_weights: Mapping[str, float]
    separator: Callable[[str, str], str]
    word_pattern: str
    keyboard_neighbours: Mapping[str, str] = field(default_factory=dict)
    typo_rate: float = 0.0
    humanize: Callable[[str], str] = str
    canonical_skill: Callable[[str, Mapping[str, str]], str | None] = lambda _s, _o: None
    data_dir: Path = Path()
    encoder_name: str = "pretrained encoder"

    @property
    def synonym_pairs(self) -> Path:
        """The labelled pairs `skillc nlu calibrate-synonyms` uses by default."""
        return self.data_dir / "pairs.tsv"

    @property
    def robustness_set(self) -> Path:
        """Hand-written utterances the generator does not produce, with their labels."""
        return self.data_dir / "robustness.jsonl"

    @property
    def shipped_model(self) -> Path:
        """The trained model that ships with skillc (LoRA adapters on `encoder_dir`),
        used when the user has trained none; the directory may not exist."""
        return self.data_dir / "model"

    @property
    def shipped_synonyms(self) -> Path:
        """The synonym calibration (layer, threshold) shipped next to the model."""
        return self.shipped_model / "nlu-synonyms.json"


def get_language(code: str = "en") -> Language:
    """The :class:`Language` defined by ``lang/<code>/__init__.py`` as ``LANGUAGE``."""
    if not code.isidentifier():
        raise ValueError(f"bad language code {code!r}")
    try:
        module = importlib.import_module(f"{__package__}.lang.{code}")
    except ModuleNotFoundError as err:
        raise ValueError(f"no NLU language {code!r} (expected lang/{code}/)") from err
    language = getattr(module, "LANGUAGE", None)
    if not isinstance(language, Language):
        raise ValueError(f"lang/{code}/ defines no LANGUAGE")
    return language
