"""The trained parser: text in, :class:`~.api.Parse` out."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import torch

from . import model as jb
from .api import NluError, Parse, SlotSpan, slots_from_spans
from .encoding import MAX_LENGTH, decode_spans, tokenize, words_of
from .paths import default_model_dir, find_model_dir, shipped_model_dir


class JointBertParser:
    """A trained JointBERT with its tokenizer and label maps (`directory`: where it was loaded from)."""

    def __init__(self, model: jb.JointBert, tokenizer: Any, meta: dict[str, Any], device: str = "cpu",
                 directory: Path | None = None):
        self.directory = directory
        self.model = model.to(device)
        self.tokenizer = tokenizer
        self.meta = meta
        self.device = device
        self.intents: list[str] = list(meta["intents"])
        self.slot_labels: list[str] = list(meta["slot_labels"])
        self.max_length = int(meta.get("max_length", MAX_LENGTH))

    @classmethod
    def load(cls, model_dir: Path | None = None, *, device: str = "cpu",
             language: str = "en") -> JointBertParser:
        """Load a model directory written by `skillc nlu train`.

        Without `model_dir`: ``$SKILLC_HOME/nlu-model`` when it holds a model, else the
        model shipped with skillc for `language` (:func:`~.paths.find_model_dir`).
        """
        directory = find_model_dir(model_dir, language)
        if not (directory / jb.NLU_CONFIG).is_file():
            where = (f" (the default location; no model is shipped in {shipped_model_dir(language)})"
                     if model_dir is None and directory == default_model_dir() else "")
            raise NluError(f"no trained NLU model in {directory}{where}: run `skillc nlu train` first")
        try:
            model, tokenizer, meta = jb.load(directory)
        except (OSError, ValueError, KeyError, RuntimeError) as err:
            raise NluError(f"cannot load the NLU model in {directory}: {err}") from err
        return cls(model, tokenizer, meta, device, directory)

    def parse(self, text: str) -> Parse:
        """Intent and slots of one utterance."""
        return self.parse_many([text])[0]

    @torch.no_grad()
    def parse_many(self, texts: Sequence[str], batch_size: int = 64) -> list[Parse]:
        """Intent and slots of each text (blank text is ``unknown``)."""
        results: list[Parse] = []
        self.model.eval()
        for first in range(0, len(texts), batch_size):
            batch = list(texts[first : first + batch_size])
            safe = [t if t.strip() else "." for t in batch]
            enc = tokenize(self.tokenizer, safe, self.max_length)
            ids = torch.tensor(enc["input_ids"], device=self.device)
            mask = torch.tensor(enc["attention_mask"], device=self.device)
            intent_logits, slot_logits = self.model(ids, mask)
            probs = intent_logits.softmax(-1)
            slot_pred = slot_logits.argmax(-1).tolist()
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
                results.append(
                    Parse(
                        text,
                        self.intents[best],
                        slots_from_spans(spans),
                        round(float(probs[index, best]), 4),
                        spans,
                    )
                )
        return results
