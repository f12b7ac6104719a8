"""The public, stable types of the natural-language front end (NL2BT stage I).

The parse result, the parser and synonym-model protocols, the errors, and
the check for the ``nlu`` extra.  Nothing here imports numpy or torch, and nothing here
imports another module of the package: the implementations (``inference``,
``synonyms``, ``model``) import this module, and :mod:`.loading` loads them.

>>> from skillc.compiler.frontends.nlu import load_parser          # doctest: +SKIP
>>> parser = load_parser()          # ~/.skillc/nlu-model if trained, else the shipped model
>>> parser.parse("transfer the FFC to the platform")
Parse(text='transfer the FFC to the platform', intent='instruction',
      slots={'skill': 'transfer', 'object': 'FFC', 'destination': 'platform'}, ...)
>>> syn = load_synonym_model()
>>> syn.match("grab the sim card", "grab", ["pick", "push"])
'pick'
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol

Intent = Literal["instruction", "completion", "affirm", "deny", "unknown"]
SlotName = Literal["skill", "object", "destination", "direction"]

#: Every intent the parser can return, in the order of the model's label map.
INTENTS: tuple[str, ...] = ("instruction", "completion", "affirm", "deny", "unknown")
#: Every slot the parser can fill.
SLOTS: tuple[str, ...] = ("skill", "object", "destination", "direction")

INSTALL_HINT = "install the nlu extra: pip install 'skillc[nlu]'"


class NluError(Exception):
    """A problem the user can fix (no trained model, a broken model directory, …)."""


class NluUnavailable(NluError):
    """A package of the `nlu` extra is not installed."""

    def __init__(self, missing: str) -> None:
        super().__init__(f"{INSTALL_HINT} ({missing} is missing)")
        self.missing = missing


@dataclass(frozen=True)
class SlotSpan:
    """One slot as it occurs in the text: ``text[start:end] == value``."""

    label: str
    start: int
    end: int
    value: str


@dataclass(frozen=True)
class Parse:
    """The result of stage I: the intent and the slots of one utterance.

    ``slots`` maps a slot name to the text the user wrote (the original
    substring, case and typos kept); a slot that does not occur is absent.
    When a slot occurs twice, ``slots`` holds the first and ``spans`` all.
    """

    text: str
    intent: str
    slots: dict[str, str]
    confidence: float = 1.0
    spans: tuple[SlotSpan, ...] = field(default=(), compare=False)

    def as_json(self) -> dict[str, Any]:
        """The object `skillc nlu parse` prints: text, intent, slots."""
        return {"text": self.text, "intent": self.intent, "slots": dict(self.slots)}


class Parser(Protocol):
    """Intent detection and slot filling (a fine-tuned JointBERT)."""

    def parse(self, text: str) -> Parse:
        """Parse one utterance."""
        ...

    def parse_many(self, texts: Sequence[str]) -> list[Parse]:
        """Parse a batch of utterances (faster than one by one)."""
        ...


class SynonymModel(Protocol):
    """Synonymous-skill detection from a low layer of the pretrained encoder."""

    layer: int
    threshold: float

    def scores(self, text: str, span: str, candidates: Iterable[str]) -> dict[str, float]:
        """Cosine similarity of `span` (inside `text`) with each candidate skill name.

        Each candidate replaces `span` in `text`; both are embedded in context
        (mean of the span's sub-token vectors at ``layer``).
        """
        ...

    def match(self, text: str, span: str, candidates: Iterable[str]) -> str | None:
        """The best candidate whose score reaches ``threshold``, else None."""
        ...


#: What parsing and the synonym module need (numpy inference; no torch).
INFERENCE_MODULES: tuple[str, ...] = ("numpy", "tokenizers", "safetensors")
#: What `skillc nlu train` needs besides (peft too for the adapter form, checked when used).
TRAINING_MODULES: tuple[str, ...] = ("torch", "transformers")


def require_extra(modules: Sequence[str] = INFERENCE_MODULES) -> None:
    """Raise :class:`NluUnavailable` unless `modules` (default: what inference needs) import."""
    for module in modules:
        try:
            __import__(module)
        except ImportError as err:
            raise NluUnavailable(module) from err


def slots_from_spans(spans: Iterable[SlotSpan]) -> dict[str, str]:
    """The `slots` mapping of a Parse: the first span of each label."""
    slots: dict[str, str] = {}
    for span in spans:
        slots.setdefault(span.label, span.value)
    return slots


def parse_from_json(data: Mapping[str, Any]) -> Parse:
    """Rebuild a Parse from :meth:`Parse.as_json` output."""
    return Parse(str(data["text"]), str(data["intent"]), dict(data.get("slots", {})))
