"""The numpy inference (bert.py, tokenizer.py, weights.py) computes what transformers computes.

Reference: the same weights in transformers' ``BertModel`` (``model.load``) and
transformers' tokenizer, on the hand-written utterances (robustness set, synonym
pairs, example dialogues) and a sample of generated ones.  Also: parsing and the
synonym module run with torch, transformers and peft unimportable.
"""

from __future__ import annotations

import csv
import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from skillc.compiler.frontends.nlu.language import get_language

from .conftest import needs_inference, needs_torch

ROOT = Path(__file__).resolve().parents[2]
LANGUAGE = get_language("en")
TOLERANCE = 1e-4
NO_TORCH = ("torch", "transformers", "peft")


def _hand_written() -> list[str]:
    """Every utterance a person wrote: the robustness set, the synonym pairs, the dialogues."""
    texts = [json.loads(line)["text"] for line in LANGUAGE.robustness_set.read_text().splitlines()
             if line.strip() and not line.startswith("#")]
    with LANGUAGE.synonym_pairs.open(encoding="utf-8", newline="") as handle:
        texts += [row[0] for row in csv.reader(handle, delimiter="\t")
                  if len(row) == 4 and not row[0].startswith("#") and row[0] != "instruction"]
    for script in sorted((ROOT / "examples" / "dialogues").rglob("*.txt")):
        for line in script.read_text(encoding="utf-8").splitlines():
            utterance = line.split("#", 1)[0].strip()
            if utterance:
                texts.append(utterance)
    return list(dict.fromkeys(texts))


def _generated(n: int = 320) -> list[str]:
    """Every k-th utterance of the shipped model's data (all splits, all intents)."""
    from skillc.compiler.frontends.nlu.data import generate

    data = generate(0)
    texts = [e.text for e in (*data.train, *data.dev, *data.test)]
    return texts[:: max(1, len(texts) // n)]


@pytest.fixture(scope="module")
def utterances() -> list[str]:
    return _hand_written() + _generated()


def _batches(texts: list[str], size: int = 64) -> list[list[str]]:
    return [texts[i : i + size] for i in range(0, len(texts), size)]


def test_gelu_is_the_exact_one() -> None:
    np = pytest.importorskip("numpy")
    from skillc.compiler.frontends.nlu.bert import gelu

    x = np.linspace(-12, 12, 24001, dtype=np.float32)
    exact = np.array([v * 0.5 * (1 + math.erf(v / math.sqrt(2))) for v in x.astype(float)])
    assert np.abs(gelu(x.copy()) - exact).max() < 1e-6


@needs_torch
def test_the_tokenizer_is_transformers(utterances: list[str]) -> None:
    """Same ids, masks, offsets and words as transformers' fast tokenizer."""
    from skillc.compiler.frontends.nlu import model, tokenizer

    reference = model.load_tokenizer(LANGUAGE.encoder_dir())
    ours = tokenizer.load_tokenizer(LANGUAGE.encoder_dir())
    for batch in _batches([*utterances, "", "x" * 300, "über-naïve CAFÉ 東京 🙂"]):
        for max_length in (64, 128):
            a = reference(batch, padding=True, truncation=True, max_length=max_length,
                          return_offsets_mapping=True)
            b = ours(batch, padding=True, truncation=True, max_length=max_length)
            assert a["input_ids"] == b["input_ids"]
            assert a["attention_mask"] == b["attention_mask"]
            assert [[tuple(o) for o in row] for row in a["offset_mapping"]] == b["offset_mapping"]
            assert all(a.word_ids(i) == b.word_ids(i) for i in range(len(batch)))


@needs_inference
def test_the_vocab_file_alone_tokenizes_alike(tmp_path: Path) -> None:
    """Without tokenizer.json, a BERT tokenizer over vocab.txt (and tokenizer_config.json)."""
    import shutil

    from skillc.compiler.frontends.nlu.tokenizer import load_tokenizer

    for name in ("vocab.txt", "tokenizer_config.json"):
        shutil.copy(LANGUAGE.encoder_dir() / name, tmp_path / name)
    texts = _hand_written()
    full, vocab_only = load_tokenizer(LANGUAGE.encoder_dir()), load_tokenizer(tmp_path)
    a, b = full(texts), vocab_only(texts)
    assert a["input_ids"] == b["input_ids"] and a["offset_mapping"] == b["offset_mapping"]


def _compare(reference: Any, ours: Any, tokenizer: Any, texts: list[str], max_length: int) -> None:
    """Logits, predictions and every hidden state of the JointBERT `reference` (torch) and
    `ours` (numpy), on real tokens."""
    import numpy as np
    import torch

    for batch in _batches(texts):
        enc = tokenizer(batch, padding=True, truncation=True, max_length=max_length)
        ids = np.asarray(enc["input_ids"], dtype=np.int64)
        mask = np.asarray(enc["attention_mask"], dtype=np.int64)
        real = mask.astype(bool)
        with torch.no_grad():
            intent, slots = (t.numpy() for t in reference(torch.from_numpy(ids), torch.from_numpy(mask)))
            hidden = reference.bert(input_ids=torch.from_numpy(ids), attention_mask=torch.from_numpy(mask),
                                    output_hidden_states=True).hidden_states
        our_intent, our_slots = ours(ids, mask)
        assert np.abs(intent - our_intent).max() < TOLERANCE
        assert np.abs(slots - our_slots)[real].max() < TOLERANCE
        assert (intent.argmax(-1) == our_intent.argmax(-1)).all()
        assert (slots.argmax(-1) == our_slots.argmax(-1))[real].all()
        ours_hidden = ours.encoder.hidden_states(ids, mask)
        assert len(hidden) == len(ours_hidden)
        for theirs, mine in zip(hidden, ours_hidden, strict=True):
            assert np.abs(theirs.numpy() - mine)[real].max() < TOLERANCE


@needs_torch
def test_the_shipped_model_computes_what_transformers_computes(utterances: list[str]) -> None:
    from skillc.compiler.frontends.nlu import model, weights

    reference, _, _ = model.load(LANGUAGE.shipped_model)
    ours, tokenizer, meta = weights.load_joint(LANGUAGE.shipped_model)
    _compare(reference, ours, tokenizer, utterances, int(meta["max_length"]))


@needs_torch
def test_a_full_model_computes_what_transformers_computes(tiny_model: Path) -> None:
    from skillc.compiler.frontends.nlu import model, weights

    reference, _, _ = model.load(tiny_model)
    ours, tokenizer, meta = weights.load_joint(tiny_model)
    _compare(reference, ours, tokenizer, _hand_written()[:128], int(meta["max_length"]))


@needs_torch
def test_the_parses_are_those_of_the_transformers_model(utterances: list[str]) -> None:
    """The same Parse (intent, slots, spans, confidence to 1e-4) as the parser on torch."""
    from skillc.compiler.frontends.nlu import load_parser, model
    from skillc.compiler.frontends.nlu.inference import JointBertParser

    reference_model, reference_tokenizer, meta = model.load(LANGUAGE.shipped_model)
    reference = JointBertParser(model.TorchForward(reference_model), reference_tokenizer, meta)
    ours = load_parser(LANGUAGE.shipped_model)
    texts = [*utterances, "", "   "]
    for a, b in zip(reference.parse_many(texts), ours.parse_many(texts), strict=True):
        assert (a.intent, a.slots, a.spans) == (b.intent, b.slots, b.spans)
        assert abs(a.confidence - b.confidence) <= TOLERANCE


@needs_torch
def test_the_synonym_encoder_is_the_pretrained_bert() -> None:
    """Hidden states of the pretrained encoder (every layer, as the synonym module reads
    them) and the synonym scores of the shipped pairs."""
    import numpy as np
    import torch
    from skillc.compiler.frontends.nlu.synonyms import BertSynonymModel, find_span, read_pairs
    from transformers import BertModel

    syn = BertSynonymModel.load()
    reference = BertModel.from_pretrained(str(LANGUAGE.encoder_dir()), local_files_only=True,
                                          add_pooling_layer=False).eval()
    texts = _hand_written()
    for batch in _batches(texts):
        enc = syn.tokenizer(batch, padding=True, truncation=True, max_length=128)
        ids = np.asarray(enc["input_ids"], dtype=np.int64)
        mask = np.asarray(enc["attention_mask"], dtype=np.int64)
        with torch.no_grad():
            hidden = reference(input_ids=torch.from_numpy(ids), attention_mask=torch.from_numpy(mask),
                               output_hidden_states=True).hidden_states
        real = mask.astype(bool)
        for theirs, mine in zip(hidden, syn.encoder.hidden_states(ids, mask), strict=True):
            assert np.abs(theirs.numpy() - mine)[real].max() < TOLERANCE
    cos = torch.nn.functional.cosine_similarity
    pairs = read_pairs(LANGUAGE.synonym_pairs)[::5]
    table = syn.score_table([(p.text, p.span, p.candidate) for p in pairs])
    for pair, row in zip(pairs, table, strict=True):
        t2, where = syn._substituted(pair.text, pair.span, pair.candidate)
        enc = syn.tokenizer([pair.text, t2], padding=True, truncation=True, max_length=128)
        mask = torch.tensor(enc["attention_mask"])
        with torch.no_grad():
            states = torch.stack(reference(input_ids=torch.tensor(enc["input_ids"]), attention_mask=mask,
                                           output_hidden_states=True).hidden_states)
        spans = []
        for r, (start, end) in enumerate([find_span(pair.text, pair.span), where]):
            spans.append(states[:, r, syn._token_indices(enc["offset_mapping"][r], start, end)].mean(dim=1))
        sentences = [states[-1, r, mask[r].bool()].mean(dim=0) for r in (0, 1)]
        expected = [*cos(spans[0], spans[1], dim=-1).tolist(), float(cos(*sentences, dim=0))]
        assert np.abs(np.array(expected) - np.array(row)).max() < TOLERANCE


def _skillc(args: list[str], home: Path, hide: tuple[str, ...] = NO_TORCH) -> subprocess.CompletedProcess[str]:
    """`skillc ARGS` with `hide` unimportable; prints, on stderr's last line, which of torch,
    transformers, peft and numpy were imported."""
    code = (
        "import sys, json\n"
        + "".join(f"sys.modules[{m!r}] = None\n" for m in hide)
        + "from skillc.compiler.apps.cli import main\n"
        "sys.argv = ['skillc'] + sys.argv[1:]\n"
        "try:\n    main()\nfinally:\n"
        "    heavy = [m for m in ('torch', 'transformers', 'peft', 'numpy') if sys.modules.get(m)]\n"
        "    print(json.dumps(heavy), file=sys.stderr)\n"
    )
    env = {**os.environ, "SKILLC_HOME": str(home)}
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          env=env, timeout=180)


@needs_inference
def test_parse_and_synonym_need_no_torch(tmp_path: Path) -> None:
    """`skillc nlu parse` / `synonym` with torch, transformers and peft unimportable: the
    answers on stdout, the status line on stderr."""
    run = _skillc(["nlu", "parse", "pick up the sim card"], tmp_path)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout) == {"text": "pick up the sim card", "intent": "instruction",
                                      "slots": {"skill": "pick up", "object": "sim card"}}
    assert run.stderr.splitlines()[0] == "loading the language model…"
    run = _skillc(["nlu", "synonym", "grab the sim card", "--skill", "grab",
                   "--candidate", "pick", "--candidate", "push"], tmp_path)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["match"] == "pick"
    assert "loading the language model…" in run.stderr


def test_nlu_help_imports_neither_numpy_nor_torch(tmp_path: Path) -> None:
    run = _skillc(["nlu", "--help"], tmp_path, hide=())
    assert run.returncode == 0 and "parse" in run.stdout
    assert json.loads(run.stderr.splitlines()[-1]) == []
