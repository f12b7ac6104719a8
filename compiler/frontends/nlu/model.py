"""JointBERT (Chen et al., 2019): one encoder, an intent head on [CLS], a slot head per token.

Needs torch and transformers (the ``nlu`` extra); import it lazily.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import torch
from torch import nn

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")

from transformers import AutoTokenizer, BertConfig, BertModel
from transformers.utils import logging as hf_logging

hf_logging.set_verbosity_error()  # type: ignore[no-untyped-call]
hf_logging.disable_progress_bar()  # type: ignore[no-untyped-call]

WEIGHTS = "model.safetensors"
BERT_CONFIG = "bert_config.json"
NLU_CONFIG = "nlu.json"
FORMAT = 1


class JointBert(nn.Module):
    """BERT encoder + intent classifier on the pooled [CLS] + slot classifier per token."""

    def __init__(self, config: BertConfig, n_intents: int, n_slots: int, dropout: float = 0.1):
        super().__init__()
        self.config = config
        self.bert = BertModel(config, add_pooling_layer=True)
        self.dropout = nn.Dropout(dropout)
        self.intent_head = nn.Linear(config.hidden_size, n_intents)
        self.slot_head = nn.Linear(config.hidden_size, n_slots)

    @classmethod
    def from_encoder(cls, encoder_dir: Path, n_intents: int, n_slots: int) -> JointBert:
        """Start from a pretrained encoder (weights read from disk only)."""
        encoder = BertModel.from_pretrained(
            str(encoder_dir), local_files_only=True, add_pooling_layer=True
        )
        model = cls(encoder.config, n_intents, n_slots)
        model.bert = encoder
        return model

    def forward(
        self, input_ids: torch.Tensor, attention_mask: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Intent logits (batch, intents) and slot logits (batch, tokens, slots)."""
        out = self.bert(input_ids=input_ids, attention_mask=attention_mask)
        pooled = out.pooler_output
        intent_logits = self.intent_head(self.dropout(pooled))
        slot_logits = self.slot_head(self.dropout(out.last_hidden_state))
        return intent_logits, slot_logits


def joint_loss(
    intent_logits: torch.Tensor,
    slot_logits: torch.Tensor,
    intents: torch.Tensor,
    slots: torch.Tensor,
    slot_weight: float = 1.0,
) -> torch.Tensor:
    """Cross-entropy of the intent plus `slot_weight` × cross-entropy of the labelled tokens."""
    intent_loss = nn.functional.cross_entropy(intent_logits, intents)
    slot_loss = nn.functional.cross_entropy(
        slot_logits.reshape(-1, slot_logits.shape[-1]), slots.reshape(-1), ignore_index=-100
    )
    return intent_loss + slot_weight * slot_loss


def load_tokenizer(directory: Path) -> Any:
    """The fast tokenizer stored in `directory` (never downloads)."""
    return AutoTokenizer.from_pretrained(str(directory), local_files_only=True)


def save(model: JointBert, tokenizer: Any, directory: Path, meta: dict[str, Any]) -> None:
    """Weights, the encoder's config, the label maps and the tokenizer files."""
    from safetensors.torch import save_file

    directory.mkdir(parents=True, exist_ok=True)
    state = {k: v.detach().contiguous() for k, v in model.state_dict().items()}
    save_file(state, str(directory / WEIGHTS))
    model.config.to_json_file(str(directory / BERT_CONFIG))
    tokenizer.save_pretrained(str(directory))
    (directory / NLU_CONFIG).write_text(
        json.dumps({"format": FORMAT, **meta}, indent=2) + "\n", encoding="utf-8"
    )


def load(directory: Path) -> tuple[JointBert, Any, dict[str, Any]]:
    """Model (eval mode), tokenizer and metadata saved by :func:`save`."""
    from safetensors.torch import load_file

    meta = json.loads((directory / NLU_CONFIG).read_text(encoding="utf-8"))
    if meta.get("format") != FORMAT:
        raise ValueError(f"{directory}: unsupported model format {meta.get('format')!r}")
    config = BertConfig.from_json_file(str(directory / BERT_CONFIG))
    model = JointBert(config, len(meta["intents"]), len(meta["slot_labels"]))
    model.load_state_dict(load_file(str(directory / WEIGHTS)))
    model.eval()
    return model, load_tokenizer(directory), meta
