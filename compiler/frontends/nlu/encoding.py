"""From text to model inputs: tokenization with offsets, word boundaries, label alignment.

Labels go on the first sub-token of each word (JointBERT); the other
sub-tokens and the special tokens get ``IGNORE``.  Words are the encoder's
pre-tokenizer words, recovered from ``word_ids`` and character offsets, so
slot values can be cut from the original text.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .data import Example, Span

IGNORE = -100
MAX_LENGTH = 64


@dataclass(frozen=True)
class Word:
    """One word: the index of its first token and its character range."""

    token: int
    start: int
    end: int


def words_of(encoding: Any, index: int) -> list[Word]:
    """The words of the `index`-th text of a batch encoding with offsets (a
    :class:`~.tokenizer.TokenBatch`, or transformers' ``BatchEncoding`` in training)."""
    word_ids = encoding.word_ids(index)
    offsets = encoding["offset_mapping"][index]
    words: list[Word] = []
    last: int | None = None
    for token, word_id in enumerate(word_ids):
        if word_id is None:
            continue
        start, end = (int(x) for x in offsets[token])
        if word_id != last:
            words.append(Word(token, start, end))
            last = word_id
        else:
            words[-1] = Word(words[-1].token, words[-1].start, end)
    return words


def word_labels(words: Sequence[Word], spans: Sequence[Span]) -> list[str]:
    """BIO label of each word."""
    labels = ["O"] * len(words)
    for span in spans:
        first = True
        for index, word in enumerate(words):
            if word.start >= span.start and word.end <= span.end:
                labels[index] = ("B-" if first else "I-") + span.label
                first = False
    return labels


def tokenize(tokenizer: Any, texts: Sequence[str], max_length: int = MAX_LENGTH) -> Any:
    """A padded batch with offsets (as Python lists; the caller makes tensors)."""
    return tokenizer(
        list(texts),
        padding=True,
        truncation=True,
        max_length=max_length,
        return_offsets_mapping=True,
    )


def align(
    tokenizer: Any,
    examples: Sequence[Example],
    intent_ids: dict[str, int],
    slot_ids: dict[str, int],
    max_length: int = MAX_LENGTH,
) -> dict[str, list[Any]]:
    """Token ids, attention masks, intent ids and per-token slot ids (IGNORE off first sub-tokens)."""
    enc = tokenize(tokenizer, [e.text for e in examples], max_length)
    slot_rows = []
    for index, example in enumerate(examples):
        row = [IGNORE] * len(enc["input_ids"][index])
        words = words_of(enc, index)
        for word, label in zip(words, word_labels(words, example.spans), strict=True):
            row[word.token] = slot_ids[label]
        slot_rows.append(row)
    return {
        "input_ids": enc["input_ids"],
        "attention_mask": enc["attention_mask"],
        "intent": [intent_ids[e.intent] for e in examples],
        "slots": slot_rows,
    }


def decode_spans(text: str, words: Sequence[Word], labels: Sequence[str]) -> list[tuple[str, int, int]]:
    """Slot spans (label, start, end) in `text` from word BIO labels (lenient: a stray I- opens)."""
    spans: list[tuple[str, int, int]] = []
    current: str | None = None
    for word, label in zip(words, labels, strict=True):
        prefix, _, name = label.partition("-")
        if prefix == "I" and name == current:
            spans[-1] = (name, spans[-1][1], word.end)
        elif prefix in ("B", "I"):
            spans.append((name, word.start, word.end))
            current = name
        else:
            current = None
    return spans
