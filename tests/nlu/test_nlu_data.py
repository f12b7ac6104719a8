"""The generated data set: deterministic, varied, correctly labelled; no torch needed."""

from __future__ import annotations

import json
import re
from collections import Counter
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.cli import cli
from skillc.compiler.frontends.nlu import INTENTS, SLOTS
from skillc.compiler.frontends.nlu.data import (
    DEFAULT_SIZE,
    Example,
    bio_for_words,
    generate,
    read_dataset,
    render,
    word_spans,
    write_dataset,
)
from skillc.compiler.frontends.nlu.language import get_language
from skillc.compiler.frontends.nlu.metrics import bio_spans

EN = get_language("en")


@pytest.fixture(scope="module")
def dataset():  # type: ignore[no-untyped-def]
    return generate(seed=0)


def test_size_and_splits(dataset) -> None:  # type: ignore[no-untyped-def]
    assert len(dataset) == DEFAULT_SIZE == 8015
    assert 0.78 < len(dataset.train) / len(dataset) < 0.82
    texts = [e.text for e in dataset.train + dataset.dev + dataset.test]
    assert len(set(texts)) == len(texts), "an utterance occurs in two places"
    for split in (dataset.train, dataset.dev, dataset.test):
        assert {e.intent for e in split} == set(INTENTS)


def test_deterministic() -> None:
    a, b = generate(seed=5, size=300), generate(seed=5, size=300)
    assert a.train == b.train and a.dev == b.dev and a.test == b.test
    assert generate(seed=6, size=300).train != a.train


def test_spans_are_words_and_slots_are_known(dataset) -> None:  # type: ignore[no-untyped-def]
    for example in dataset.train:
        words = word_spans(example.text, EN)
        starts, ends = {s for s, _ in words}, {e for _, e in words}
        for span in example.spans:
            assert span.label in SLOTS
            assert span.start in starts and span.end in ends, (example.text, span)
            assert example.text[span.start : span.end].strip() == example.text[span.start : span.end]
        tags = bio_for_words(words, example.spans)
        assert len(bio_spans(tags)) == len(example.spans)


def test_lexical_variety(dataset) -> None:  # type: ignore[no-untyped-def]
    instructions = [e for e in dataset.train if e.intent == "instruction"]
    skills = Counter(e.slots().get("skill", "").lower() for e in instructions)
    objects = {e.slots().get("object", "").lower() for e in instructions}
    assert len(skills) > 400, "skill names must vary (new verbs, nonce words, inflections)"
    assert len(objects) > 150
    lower = " ".join(e.text.lower() for e in dataset.train)
    for phrase in ("flexible flat cable", "ribbon cable", "sim tray card", "vacuum", "suction",
                   "please", "um", "okay", "cm", "step 1:"):
        assert phrase in lower, phrase
    assert any(e.text.isupper() for e in dataset.train)
    assert any(re.search(r"\d", e.text) for e in instructions)
    # the slots of other intents: only completions may name the skill just taught
    for e in dataset.train:
        if e.intent in ("affirm", "deny", "unknown"):
            assert not e.spans, e


def test_typos_are_seeded() -> None:
    import random

    from skillc.compiler.frontends.nlu.data import add_typos

    segments = [("transfer", "skill"), ("the", None), ("ribbon cable", "object")]
    one = add_typos(random.Random(1), list(segments), EN)
    assert one == add_typos(random.Random(1), list(segments), EN)
    assert one != segments


def test_render_merges_and_attaches_punctuation() -> None:
    text, spans = render([("turn", "skill"), ("the pump", "skill"), ("on", "skill"), (",", None),
                          ("please", None), ("!", None)], EN)
    assert text == "turn the pump on, please!"
    assert [(s.label, text[s.start : s.end]) for s in spans] == [("skill", "turn the pump on")]


def test_jsonl_round_trip(tmp_path: Path) -> None:
    data = generate(seed=1, size=120)
    write_dataset(data, tmp_path)
    back = read_dataset(tmp_path)
    assert back.train == data.train and back.test == data.test
    record = json.loads((tmp_path / "train.jsonl").read_text().splitlines()[0])
    assert set(record) == {"text", "intent", "slots", "words", "tags"}
    assert len(record["words"]) == len(record["tags"])
    for slot in record["slots"]:
        assert record["text"][slot["start"] : slot["end"]] == slot["value"]


def test_from_json_rejects_bad_offsets() -> None:
    with pytest.raises(ValueError):
        Example.from_json({"text": "go up", "intent": "instruction",
                           "slots": [{"label": "direction", "start": 3, "end": 9}]})


def test_cli_data(tmp_path: Path) -> None:
    out = tmp_path / "d"
    result = CliRunner().invoke(cli, ["nlu", "data", "--seed", "0", "--size", "200", "-o", str(out)])
    assert result.exit_code == 0, result.output
    counts = [int(n) for n in re.findall(r"jsonl: (\d+) utterances", result.output)]
    assert sum(counts) == 200 and counts[0] > 150
    again = tmp_path / "e"
    CliRunner().invoke(cli, ["nlu", "data", "--seed", "0", "--size", "200", "-o", str(again)])
    assert (out / "test.jsonl").read_bytes() == (again / "test.jsonl").read_bytes()


def test_robustness_set_is_well_formed() -> None:
    rows = [json.loads(line) for line in EN.robustness_set.read_text().splitlines()
            if line.strip() and not line.startswith("#")]
    assert len(rows) >= 30
    for row in rows:
        assert row["intent"] in INTENTS
        assert set(row["slots"]) <= set(SLOTS)
        for value in row["slots"].values():
            assert value in row["text"]
    generated = {e.text.lower() for e in generate(seed=0).train}
    assert not [r["text"] for r in rows if r["text"].lower() in generated]


def test_pairs_file() -> None:
    pytest.importorskip("torch")
    from skillc.compiler.frontends.nlu.synonyms import read_pairs

    pairs = read_pairs(EN.synonym_pairs)
    assert len(pairs) >= 150
    assert 0.3 < sum(p.label for p in pairs) / len(pairs) < 0.7
