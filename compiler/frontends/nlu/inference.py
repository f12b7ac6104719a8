"""The trained parser: text in, :class:`~.api.Parse` out.

Runs in numpy (:mod:`.bert`), with the tokenizer of the ``tokenizers`` library:
no torch, no transformers.  Training hands it its torch model through the
same :data:`Forward` signature (``model.TorchForward``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .api import NluError, Parse, SlotSpan, slots_from_spans
from .bert import softmax
from .encoding import MAX_LENGTH, decode_spans, tokenize, words_of
from .paths import MODEL_FILE, default_model_dir, find_model_dir, shipped_model_dir

#: A JointBERT forward pass: (input ids, attention mask) → (intent logits, slot logits).
Forward = Callable[[NDArray[np.int64], NDArray[np.int64]], tuple[NDArray[Any], NDArray[Any]]]


class JointBertParser:
    """A trained JointBERT with its tokenizer and label maps (`directory`: where it was loaded from).

    `model` is the forward pass (:class:`~.bert.JointBertArrays` when loaded from disk);
    `tokenizer` is called like a transformers tokenizer (:mod:`.tokenizer`).
    """

    def __init__(self, model: Forward, tokenizer: Any, meta: dict[str, Any],
                 directory: Path | None = None):
        self.directory = directory
        self.model = model
        self.tokenizer = tokenizer
        self.meta = meta
        self.intents: list[str] = list(meta["intents"])
        self.slot_labels: list[str] = list(meta["slot_labels"])
        self.max_length = int(meta.get("max_length", MAX_LENGTH))

    @classmethod
    def load(cls, model_dir: Path | None = None, *, language: str = "en") -> JointBertParser:
        """Load a model directory written by `skillc nlu train`.

        Without `model_dir`: ``$SKILLC_HOME/nlu-model`` when it holds a model, else the
        model shipped with skillc for `language` (:func:`~.paths.find_model_dir`).
        """
        from .weights import load_joint

        directory = find_model_dir(model_dir, language)
        if not (directory / MODEL_FILE).is_file():
            where = (f" (the default location; no model is shipped in {shipped_model_dir(language)})"
                     if model_dir is None and directory == default_model_dir() else "")
            raise NluError(f"no trained NLU model in {directory}{where}: run `skillc nlu train` first")
        try:
            model, tokenizer, meta = load_joint(directory)
        except (OSError, ValueError, KeyError) as err:
            raise NluError(f"cannot load the NLU model in {directory}: {err}") from err
        return cls(model, tokenizer, meta, directory)

    def parse(self, text: str) -> Parse:
        """Intent and slots of one utterance."""
        return self.parse_many([text])[0]

    def parse_many(self, texts: Sequence[str], batch_size: int = 64) -> list[Parse]:
        """Intent and slots of each text (blank text is ``unknown``), in the order given.

        Batches group texts of similar length (less padding to compute); padding
        does not change a text's result (its keys are masked out).
        """
        order = sorted(range(len(texts)), key=lambda i: len(texts[i]))
        results: dict[int, Parse] = {}
        for first in range(0, len(order), batch_size):
            chosen = order[first : first + batch_size]
            for index, parse in zip(chosen, self._parse_batch([texts[i] for i in chosen]), strict=True):
                results[index] = parse
        return [results[i] for i in range(len(texts))]

    def _parse_batch(self, batch: Sequence[str]) -> list[Parse]:
        safe = [t if t.strip() else "." for t in batch]
        enc = tokenize(self.tokenizer, safe, self.max_length)
        ids = np.asarray(enc["input_ids"], dtype=np.int64)
        mask = np.asarray(enc["attention_mask"], dtype=np.int64)
        intent_logits, slot_logits = self.model(ids, mask)
        probs = softmax(np.asarray(intent_logits, dtype=np.float32))
        slot_pred = np.asarray(slot_logits).argmax(-1).tolist()
        results: list[Parse] = []
        for index, text in enumerate(batch):
            if not text.strip():
                results.append(Parse(text, "unknown", {}, 1.0))
                continue
            words = words_of(enc, index)
            labels = [self.slot_labels[slot_pred[index][w.token]] for w in words]
            spans = tuple(
                SlotSpan(label, s, e, text[s:e]) for label, s, e in decode_spans(text, words, labels)
            )
            best = int(probs[index].argmax())
            results.append(Parse(text, self.intents[best], slots_from_spans(spans),
                                 round(float(probs[index, best]), 4), spans))
        return results
