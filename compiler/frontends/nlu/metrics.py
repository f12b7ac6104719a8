"""Scores of a parser on labelled examples: intent accuracy, slot span F1, sentence accuracy.

Slot F1 is the seqeval/conlleval measure: a predicted slot counts only when
its label and its exact extent (here: character offsets, which coincide with
word boundaries) match a gold slot; micro-averaged over all slots.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from .api import Parse
from .data import Example

SpanKey = tuple[str, int, int]


def bio_spans(tags: Sequence[str]) -> set[SpanKey]:
    """conlleval chunks of a BIO sequence: (label, first, last+1) word indices.

    An ``I-x`` that does not continue an ``x`` chunk starts a new one, as in conlleval.
    """
    spans: set[SpanKey] = set()
    label: str | None = None
    start = 0
    for index, tag in enumerate([*tags, "O"]):
        prefix, _, name = tag.partition("-")
        continues = prefix == "I" and name == label
        if label is not None and not continues:
            spans.add((label, start, index))
            label = None
        if prefix in ("B", "I") and not continues:
            label, start = name, index
    return spans


def f1(tp: int, fp: int, fn: int) -> tuple[float, float, float]:
    """Precision, recall and F1 from counts (0 where undefined)."""
    precision = tp / (tp + fp) if tp + fp else 0.0
    recall = tp / (tp + fn) if tp + fn else 0.0
    score = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
    return precision, recall, score


@dataclass
class Report:
    """Evaluation figures of one split."""

    n: int = 0
    intent_correct: int = 0
    sentence_correct: int = 0
    tp: Counter[str] = field(default_factory=Counter)
    fp: Counter[str] = field(default_factory=Counter)
    fn: Counter[str] = field(default_factory=Counter)
    confusion: Counter[tuple[str, str]] = field(default_factory=Counter)
    errors: list[tuple[Example, Parse]] = field(default_factory=list)

    @property
    def intent_accuracy(self) -> float:
        return self.intent_correct / self.n if self.n else 0.0

    @property
    def sentence_accuracy(self) -> float:
        return self.sentence_correct / self.n if self.n else 0.0

    @property
    def slot_f1(self) -> float:
        return f1(sum(self.tp.values()), sum(self.fp.values()), sum(self.fn.values()))[2]

    def slot_prf(self, label: str | None = None) -> tuple[float, float, float]:
        """Precision, recall, F1 of one slot label (all labels when None)."""
        if label is None:
            return f1(sum(self.tp.values()), sum(self.fp.values()), sum(self.fn.values()))
        return f1(self.tp[label], self.fp[label], self.fn[label])

    def as_json(self) -> dict[str, Any]:
        labels = sorted(set(self.tp) | set(self.fp) | set(self.fn))
        return {
            "n": self.n,
            "intent_accuracy": round(self.intent_accuracy, 4),
            "slot_f1": round(self.slot_f1, 4),
            "sentence_accuracy": round(self.sentence_accuracy, 4),
            "slot_f1_by_label": {lab: round(self.slot_prf(lab)[2], 4) for lab in labels},
        }


def evaluate(examples: Sequence[Example], parses: Iterable[Parse], keep_errors: int = 50) -> Report:
    """Compare parses with the gold examples (same order)."""
    report = Report()
    for example, parse in zip(examples, parses, strict=True):
        report.n += 1
        gold = {(s.label, s.start, s.end) for s in example.spans}
        pred = {(s.label, s.start, s.end) for s in parse.spans}
        for label, *_ in gold & pred:
            report.tp[label] += 1
        for label, *_ in pred - gold:
            report.fp[label] += 1
        for label, *_ in gold - pred:
            report.fn[label] += 1
        intent_ok = parse.intent == example.intent
        report.intent_correct += intent_ok
        report.confusion[(example.intent, parse.intent)] += 1
        if intent_ok and gold == pred:
            report.sentence_correct += 1
        elif len(report.errors) < keep_errors:
            report.errors.append((example, parse))
    return report
