"""Span F1 as seqeval/conlleval count it, threshold search, skill names."""

from __future__ import annotations

import pytest
from skillc.compiler.frontends.nlu.api import Parse, SlotSpan
from skillc.compiler.frontends.nlu.data import Example, Span
from skillc.compiler.frontends.nlu.lang.en.skills import canonical_skill, humanize
from skillc.compiler.frontends.nlu.metrics import bio_spans, evaluate, f1


def test_bio_spans_like_conlleval() -> None:
    tags = ["B-skill", "I-skill", "O", "B-object", "I-object", "I-destination", "O", "I-object"]
    assert bio_spans(tags) == {("skill", 0, 2), ("object", 3, 5), ("destination", 5, 6), ("object", 7, 8)}
    assert bio_spans(["B-x", "B-x"]) == {("x", 0, 1), ("x", 1, 2)}
    assert bio_spans([]) == set()


def test_f1() -> None:
    assert f1(0, 0, 0) == (0.0, 0.0, 0.0)
    assert f1(1, 1, 1)[2] == pytest.approx(0.5)


def test_evaluate_exact_spans() -> None:
    gold = [Example("move to the box", "instruction", (Span("skill", 0, 4), Span("destination", 12, 15))),
            Example("yes", "affirm")]
    parses = [Parse("move to the box", "instruction", {}, 1.0,
                    (SlotSpan("skill", 0, 7, "move to"), SlotSpan("destination", 12, 15, "box"))),
              Parse("yes", "affirm", {})]
    report = evaluate(gold, parses)
    assert report.intent_accuracy == 1.0
    assert report.slot_f1 == pytest.approx(0.5)
    assert report.sentence_accuracy == 0.5


def test_humanize() -> None:
    assert humanize("OpenPump") == "open pump"
    assert humanize("MoveTo") == "move to"
    assert humanize("sim_card_assembly") == "sim card assembly"
    assert humanize("transfer") == "transfer"


@pytest.mark.parametrize(
    ("skill", "slots", "expected"),
    [
        ("turn the vacuum on", {}, "OpenPump"),
        ("switch off the suction", {}, "ClosePump"),
        ("let go", {}, "ClosePump"),
        ("move", {"direction": "up"}, "Move"),
        ("", {"direction": "left"}, "Move"),
        ("go", {"destination": "platform"}, "MoveTo"),
        ("carry", {"object": "ffc", "destination": "platform"}, "transfer"),
        ("assemble", {"object": "sim card"}, None),
    ],
)
def test_canonical_skill(skill: str, slots: dict[str, str], expected: str | None) -> None:
    assert canonical_skill(skill, slots) == expected


def test_best_threshold() -> None:
    pytest.importorskip("torch")
    from skillc.compiler.frontends.nlu.synonyms import best_threshold, f1_at

    scores = [0.9, 0.8, 0.7, 0.3, 0.2, 0.1]
    labels = [True, True, True, False, False, False]
    threshold, score = best_threshold(scores, labels)
    assert score == 1.0 and 0.3 < threshold < 0.7
    assert f1_at(scores, labels, threshold) == 1.0
