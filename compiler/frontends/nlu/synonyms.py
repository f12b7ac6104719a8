"""Synonymous-skill detection (NL2BT §3.2, Fig. 5 and 6) on the PRETRAINED encoder.

An instruction t1 names an unknown skill (the span); t2 is t1 with the span
replaced by a library skill's name.  Each name is embedded in its sentence as
the mean of its sub-token vectors at one encoder layer (hidden state L: 0 is
the embedding output, L the output of block L), and the two are compared by
cosine similarity against a threshold.  NL2BT found the first layer best
(threshold 0.465); `calibrate` picks the layer and threshold by F1 on labelled
pairs and reports a mean-pooled-sentence baseline.

The encoder runs in numpy (:mod:`.bert`): no torch, no transformers.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .bert import Array, BertEncoder
from .language import Language, get_language
from .paths import default_synonyms_path, find_synonyms_path

#: NL2BT's choice (Fig. 6), used before any calibration.
PAPER_LAYER = 1
PAPER_THRESHOLD = 0.465
BASELINE = "sentence"  # mean-pooled last layer over the whole sentence


def find_span(text: str, span: str) -> tuple[int, int]:
    """Character range of `span` in `text` (exact first, then case-insensitive)."""
    index = text.find(span)
    if index < 0:
        index = text.lower().find(span.lower())
    if index < 0 or not span:
        raise ValueError(f"the skill span {span!r} does not occur in {text!r}")
    return index, index + len(span)


@dataclass
class Encoded:
    """Hidden states of a batch: (layers+1, batch, tokens, hidden), masks and offsets."""

    hidden: Array
    mask: NDArray[np.int64]
    offsets: list[list[tuple[int, int]]]


def cosine(a: Array, b: Array, eps: float = 1e-8) -> Array:
    """Cosine similarity along the last axis (``torch.nn.functional.cosine_similarity``)."""
    norms = np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1)
    result: Array = np.sum(a * b, axis=-1) / np.maximum(norms, np.float32(eps))
    return result


class BertSynonymModel:
    """Cosine similarity of skill names in context, from one layer of a pretrained BERT."""

    def __init__(
        self,
        encoder: BertEncoder,
        tokenizer: Any,
        language: Language,
        layer: int = PAPER_LAYER,
        threshold: float = PAPER_THRESHOLD,
    ) -> None:
        self.encoder = encoder
        self.tokenizer = tokenizer
        self.language = language
        self.layers = encoder.shape.layers
        if not 0 <= layer <= self.layers:
            raise ValueError(f"layer must be within 0..{self.layers}")
        self.layer = layer
        self.threshold = threshold

    @classmethod
    def load(
        cls,
        *,
        layer: int | None = None,
        threshold: float | None = None,
        calibration: Path | None = None,
        language: str = "en",
    ) -> BertSynonymModel:
        """The language's pretrained encoder with the calibrated (or NL2BT's) layer and threshold.

        The calibration is `calibration`, else ``$SKILLC_HOME/nlu-synonyms.json``, else the
        one shipped with skillc for the language (:func:`~.paths.find_synonyms_path`).
        """
        from .weights import load_pretrained

        lang = get_language(language)
        encoder, tokenizer = load_pretrained(lang.encoder_dir())
        saved = read_calibration(calibration, language)
        return cls(
            encoder,
            tokenizer,
            lang,
            layer=layer if layer is not None else int(saved.get("layer", PAPER_LAYER)),
            threshold=threshold if threshold is not None else float(saved.get("threshold", PAPER_THRESHOLD)),
        )

    # -- encoding ---------------------------------------------------------------

    def encode(self, texts: Sequence[str]) -> Encoded:
        """All hidden states of `texts`."""
        enc = self.tokenizer(list(texts), padding=True, truncation=True, max_length=128,
                             return_offsets_mapping=True)
        mask = np.asarray(enc["attention_mask"], dtype=np.int64)
        hidden = self.encoder.hidden_states(np.asarray(enc["input_ids"], dtype=np.int64), mask)
        offsets = [[(int(a), int(b)) for a, b in row] for row in enc["offset_mapping"]]
        return Encoded(np.stack(hidden), mask, offsets)

    @staticmethod
    def _token_indices(offsets: list[tuple[int, int]], start: int, end: int) -> list[int]:
        return [i for i, (a, b) in enumerate(offsets) if b > a and a < end and b > start]

    def span_vectors(self, enc: Encoded, row: int, start: int, end: int) -> Array:
        """(layers+1, hidden): the mean of the span's sub-token vectors at every layer."""
        idx = self._token_indices(enc.offsets[row], start, end)
        if not idx:
            raise ValueError("the span covers no token (too long a sentence?)")
        vectors: Array = enc.hidden[:, row, idx, :].mean(axis=1)
        return vectors

    @staticmethod
    def sentence_vector(enc: Encoded, row: int) -> Array:
        """Mean-pooled last layer (how all-MiniLM-L6-v2 embeds sentences)."""
        mask = enc.mask[row] > 0
        vector: Array = enc.hidden[-1, row, mask, :].mean(axis=0)
        return vector

    def _substituted(self, text: str, span: str, name: str) -> tuple[str, tuple[int, int]]:
        """t2: `text` with `span` replaced by the candidate's words, and where they are."""
        start, end = find_span(text, span)
        words = self.language.humanize(name)
        return text[:start] + words + text[end:], (start, start + len(words))

    def score_table(
        self, queries: Sequence[tuple[str, str, str]], batch_size: int = 64
    ) -> list[list[float]]:
        """For each (text, span, candidate): cosine at every layer 0..L, then the sentence baseline."""
        texts: list[str] = []
        ranges: list[tuple[int, int]] = []
        for text, span, candidate in queries:
            texts.append(text)
            ranges.append(find_span(text, span))
            t2, where = self._substituted(text, span, candidate)
            texts.append(t2)
            ranges.append(where)
        rows: list[list[float]] = []
        step = batch_size - batch_size % 2 or 2
        for first in range(0, len(texts), step):
            enc = self.encode(texts[first : first + step])
            for row in range(0, min(step, len(texts) - first), 2):
                a = self.span_vectors(enc, row, *ranges[first + row])
                b = self.span_vectors(enc, row + 1, *ranges[first + row + 1])
                layers = [float(x) for x in cosine(a, b)]
                sentence = float(cosine(self.sentence_vector(enc, row), self.sentence_vector(enc, row + 1)))
                rows.append([*layers, sentence])
        return rows

    def all_layer_scores(self, text: str, span: str, candidates: Sequence[str]) -> list[list[float]]:
        """Per candidate: cosine at every layer 0..L, then the sentence baseline."""
        return self.score_table([(text, span, c) for c in candidates])

    # -- the SynonymModel protocol ---------------------------------------------------

    def scores(self, text: str, span: str, candidates: Iterable[str]) -> dict[str, float]:
        """Cosine similarity (at ``self.layer``) of the span with each candidate name."""
        names = list(dict.fromkeys(candidates))
        if not names:
            return {}
        rows = self.all_layer_scores(text, span, names)
        return {name: round(row[self.layer], 4) for name, row in zip(names, rows, strict=True)}

    def match(self, text: str, span: str, candidates: Iterable[str]) -> str | None:
        """The best-scoring candidate at or above the threshold, else None."""
        scores = self.scores(text, span, candidates)
        if not scores:
            return None
        best = max(scores, key=lambda n: scores[n])
        return best if scores[best] >= self.threshold else None


# ---------------------------------------------------------------------------
# Calibration


@dataclass(frozen=True)
class Pair:
    """A labelled pair: is `candidate` a synonym of `span` as used in `text`?"""

    text: str
    span: str
    candidate: str
    label: bool


def read_pairs(path: Path) -> list[Pair]:
    """Tab-separated ``instruction, span, candidate, label`` (``#`` comments, optional header)."""
    pairs = []
    with path.open(encoding="utf-8", newline="") as handle:
        for number, row in enumerate(csv.reader(handle, delimiter="\t"), 1):
            if not row or row[0].startswith("#") or row[0].strip().lower() == "instruction":
                continue
            if len(row) != 4 or row[3].strip() not in ("0", "1"):
                raise ValueError(f"{path}:{number}: expected 4 tab-separated fields ending in 0/1")
            text, span, candidate, label = (c.strip() for c in row)
            find_span(text, span)
            pairs.append(Pair(text, span, candidate, label == "1"))
    return pairs


def best_threshold(scores: Sequence[float], labels: Sequence[bool]) -> tuple[float, float]:
    """(threshold, F1) maximising F1 of ``score >= threshold``; the middle of the best plateau."""
    values = sorted(set(scores))
    cuts = [values[0] - 1e-3] + [(a + b) / 2 for a, b in pairwise(values)]
    cuts.append(values[-1] + 1e-3)
    results = [f1_at(scores, labels, c) for c in cuts]
    top = max(results)
    best = [i for i, r in enumerate(results) if r == top]
    # the widest run of consecutive best cuts, then its middle
    runs: list[list[int]] = []
    for i in best:
        if runs and runs[-1][-1] == i - 1:
            runs[-1].append(i)
        else:
            runs.append([i])
    run = max(runs, key=len)
    # every threshold between the run's first and last cut gives the best F1
    return round((cuts[run[0]] + cuts[run[-1]]) / 2, 4), top


def f1_at(scores: Sequence[float], labels: Sequence[bool], threshold: float) -> float:
    """F1 of predicting a synonym when the score reaches `threshold`."""
    tp = sum(1 for s, y in zip(scores, labels, strict=True) if s >= threshold and y)
    fp = sum(1 for s, y in zip(scores, labels, strict=True) if s >= threshold and not y)
    fn = sum(1 for s, y in zip(scores, labels, strict=True) if s < threshold and y)
    return 2 * tp / (2 * tp + fp + fn) if tp else 0.0


@dataclass
class Calibration:
    """F1 per layer (and for the sentence baseline) and the chosen layer/threshold."""

    rows: list[dict[str, Any]] = field(default_factory=list)
    layer: int = PAPER_LAYER
    threshold: float = PAPER_THRESHOLD
    f1: float = 0.0
    cv_f1: float = 0.0
    pairs: int = 0

    def as_json(self) -> dict[str, Any]:
        return {"layer": self.layer, "threshold": self.threshold, "f1": round(self.f1, 4),
                "cv_f1": round(self.cv_f1, 4), "pairs": self.pairs, "per_layer": self.rows}


GRID = [round(0.05 * i, 2) for i in range(4, 20)]  # 0.20 … 0.95, for the Fig. 6 curves


def _cv_f1(scores: Sequence[float], labels: Sequence[bool], folds: int = 5) -> float:
    """F1 of thresholds chosen on the other folds (pairs dealt round-robin)."""
    tp = fp = fn = 0
    for k in range(folds):
        train = [(s, y) for i, (s, y) in enumerate(zip(scores, labels, strict=True)) if i % folds != k]
        test = [(s, y) for i, (s, y) in enumerate(zip(scores, labels, strict=True)) if i % folds == k]
        t, _ = best_threshold([s for s, _ in train], [y for _, y in train])
        tp += sum(1 for s, y in test if s >= t and y)
        fp += sum(1 for s, y in test if s >= t and not y)
        fn += sum(1 for s, y in test if s < t and y)
    return 2 * tp / (2 * tp + fp + fn) if tp else 0.0


def precision_recall(scores: Sequence[float], labels: Sequence[bool], threshold: float) -> tuple[float, float]:
    """Precision and recall of ``score >= threshold``."""
    tp = sum(1 for s, y in zip(scores, labels, strict=True) if s >= threshold and y)
    predicted = sum(1 for s in scores if s >= threshold)
    positive = sum(labels)
    return (tp / predicted if predicted else 0.0), (tp / positive if positive else 0.0)


def top1_accuracy(pairs: Sequence[Pair], scores: Sequence[float]) -> float:
    """How often the best-scoring candidate of a sentence is a synonym (what `match` returns
    first), over the sentences that have both synonyms and non-synonyms."""
    groups: dict[tuple[str, str], list[tuple[float, bool]]] = {}
    for pair, score in zip(pairs, scores, strict=True):
        groups.setdefault((pair.text, pair.span), []).append((score, pair.label))
    useful = [g for g in groups.values() if any(y for _, y in g) and not all(y for _, y in g)]
    if not useful:
        return 0.0
    return sum(max(g)[1] for g in useful) / len(useful)


def calibrate(model: BertSynonymModel, pairs: Sequence[Pair]) -> Calibration:
    """Score every pair at every layer; choose the layer and threshold of the best F1.

    Ties go to the layer whose F1 stays high over the widest range of thresholds
    (NL2BT's reason for layer 1), then to the lower layer.
    """
    if not pairs or all(p.label for p in pairs) or not any(p.label for p in pairs):
        raise ValueError("calibration needs synonym and non-synonym pairs")
    table = model.score_table([(p.text, p.span, p.candidate) for p in pairs])
    labels = [p.label for p in pairs]
    names = [str(i) for i in range(model.layers + 1)] + [BASELINE]
    cal = Calibration(pairs=len(pairs))
    best_key: tuple[float, int, int] | None = None
    for column, name in enumerate(names):
        scores = [row[column] for row in table]
        threshold, score = best_threshold(scores, labels)
        curve = {f"{t:.2f}": round(f1_at(scores, labels, t), 4) for t in GRID}
        wide = sum(1 for v in curve.values() if v >= score - 0.05)
        cv = _cv_f1(scores, labels)
        precision, recall = precision_recall(scores, labels, threshold)
        cal.rows.append({"layer": name, "threshold": threshold, "f1": round(score, 4),
                         "precision": round(precision, 4), "recall": round(recall, 4),
                         "cv_f1": round(cv, 4), "top1": round(top1_accuracy(pairs, scores), 4),
                         "f1_at_paper_threshold":
                         round(f1_at(scores, labels, PAPER_THRESHOLD), 4), "curve": curve})
        if name == BASELINE:
            continue
        key = (round(score, 4), wide, -column)
        if best_key is None or key > best_key:
            best_key = key
            cal.layer, cal.threshold, cal.f1, cal.cv_f1 = column, threshold, score, cv
    return cal


def read_calibration(path: Path | None = None, language: str = "en") -> dict[str, Any]:
    """The saved layer and threshold (``{}`` when there is none).

    Without `path`: the user's calibration, else the one shipped with skillc.  From a
    logistic calibration (:mod:`.calibrated`): the cosine model's layer and threshold.
    """
    target = path or find_synonyms_path(language)
    if target is None:
        return {}
    if not target.is_file():
        raise FileNotFoundError(f"no synonym calibration at {path}")
    data = json.loads(target.read_text(encoding="utf-8"))
    if data.get("kind") == "logistic" and "cosine" in data:
        data = data["cosine"]  # the cosine model's own choice (:mod:`.calibrated`)
    return {"layer": int(data["layer"]), "threshold": float(data["threshold"])}


def write_calibration(cal: Calibration, path: Path | None = None) -> Path:
    """Save the chosen layer and threshold (and the table) as JSON."""
    target = path or default_synonyms_path()
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(json.dumps(cal.as_json(), indent=2) + "\n", encoding="utf-8")
    return target

