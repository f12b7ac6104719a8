"""JointBERT (Chen et al., 2019) in torch, for training: one encoder, an intent head on [CLS],
a slot head per token.

Inference does not use this module: :mod:`.weights` reads the saved models into
numpy and :mod:`.bert` runs them, without torch or transformers.  Two forms on
disk, told apart by ``kind`` in ``nlu.json`` (see :mod:`.weights`):

* ``full`` — every weight (``model.safetensors``, ~88 MB), the encoder's config
  and the tokenizer: what a full fine-tune saves;
* ``lora`` — LoRA adapters (Hu et al., 2021) on the encoder's linear layers
  plus the few tensors trained outright (heads, LayerNorms), in fp16
  (``adapter.safetensors``, under 1 MB), merged into the pretrained encoder
  of the language's encoder package when loaded (W + B·A·alpha/r).

:func:`load` rebuilds the transformers model from such a directory (the
reference the numpy inference is tested against).  No pickles: safetensors and
JSON only.  Needs torch and transformers (the ``nlu`` extra); import it lazily.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")

from transformers import AutoTokenizer, BertConfig, BertModel
from transformers.utils import logging as hf_logging

from .bert import BertShape, JointBertArrays
from .lora import LORA, LoraSpec
from .weights import (
    ADAPTER_WEIGHTS,
    BERT_CONFIG,
    FORMAT,
    FULL,
    NLU_CONFIG,
    WEIGHTS,
    merge_adapter,
    read_meta,
    read_model,
)

hf_logging.set_verbosity_error()  # type: ignore[no-untyped-call]
hf_logging.disable_progress_bar()  # type: ignore[no-untyped-call]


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


def add_lora(model: JointBert, spec: LoraSpec) -> JointBert:
    """Wrap the encoder's target layers with trainable LoRA adapters (peft) and freeze the rest
    of the encoder except the parameters named by ``spec.trained``; the heads stay trainable."""
    try:
        from peft import LoraConfig, inject_adapter_in_model
    except ImportError as err:  # pragma: no cover - peft ships with the nlu extra
        from .api import NluUnavailable

        raise NluUnavailable("peft") from err
    config = LoraConfig(r=spec.r, lora_alpha=spec.alpha, lora_dropout=spec.dropout,
                        target_modules=list(spec.targets), bias="none")
    model.bert = inject_adapter_in_model(config, model.bert)  # type: ignore[assignment]
    for name, param in model.bert.named_parameters():
        param.requires_grad_("lora_" in name or any(t in name for t in spec.trained))
    return model


def adapter_state(model: JointBert) -> dict[str, torch.Tensor]:
    """What a LoRA model stores: ``<layer>.lora_A``/``.lora_B`` of every adapted layer and the
    other trained tensors under their names in the plain (unwrapped) JointBert, in fp16."""
    from peft.tuners.lora import LoraLayer

    state: dict[str, torch.Tensor] = {}
    for name, module in model.named_modules():
        if isinstance(module, LoraLayer):
            for part in ("lora_A", "lora_B"):
                weight = getattr(module, part)["default"].weight
                assert isinstance(weight, torch.Tensor)
                state[f"{name}.{part}"] = weight
    for name, param in model.named_parameters():
        if param.requires_grad and "lora_" not in name:
            state[name.replace(".base_layer.", ".")] = param
    return {k: v.detach().to(torch.float16).contiguous() for k, v in state.items()}


class TorchForward:
    """A torch JointBert as the parser's forward pass (:data:`.inference.Forward`): training
    evaluates the model it is training with the same parser as inference."""

    def __init__(self, model: JointBert) -> None:
        self.model = model

    def __call__(self, input_ids: np.ndarray, attention_mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        self.model.eval()
        with torch.no_grad():
            intent, slots = self.model(torch.from_numpy(input_ids), torch.from_numpy(attention_mask))
        return intent.numpy(), slots.numpy()


def as_arrays(model: JointBert, adapter: dict[str, torch.Tensor] | None = None,
              spec: LoraSpec | None = None) -> JointBertArrays:
    """`model` for numpy inference, as :func:`.weights.load_joint` rebuilds it from what
    :func:`save` writes: its plain weights, or, with the LoRA form's fp16 `adapter`, the
    frozen encoder with the adapter merged."""
    state = {k.replace(".base_layer.", "."): v.detach().float().numpy()
             for k, v in model.state_dict().items() if "lora_" not in k and v.is_floating_point()}
    if adapter is not None and spec is not None:
        state = merge_adapter(state, {k: v.numpy() for k, v in adapter.items()}, spec)
    return JointBertArrays(state, BertShape.from_config(model.config.to_dict()))


def save(model: JointBert, tokenizer: Any, directory: Path, meta: dict[str, Any],
         lora: LoraSpec | None = None, adapter: dict[str, torch.Tensor] | None = None) -> list[Path]:
    """Save a model directory; the files written.

    Full: every weight, the encoder's config, the label maps and the tokenizer files.
    LoRA: the adapter (fp16: `adapter`, else :func:`adapter_state` of `model`) and
    ``nlu.json`` only.  Files of the other form left in
    `directory` by an earlier run are removed so that the directory is never ambiguous.
    """
    from safetensors.torch import save_file

    directory.mkdir(parents=True, exist_ok=True)
    if lora is None:
        state = {k: v.detach().contiguous() for k, v in model.state_dict().items()}
        save_file(state, str(directory / WEIGHTS))
        model.config.to_json_file(str(directory / BERT_CONFIG))
        written = [directory / WEIGHTS, directory / BERT_CONFIG,
                   *(Path(p) for p in tokenizer.save_pretrained(str(directory)))]
        stale = [directory / ADAPTER_WEIGHTS]
        meta = {"kind": FULL, **meta}
    else:
        save_file(adapter if adapter is not None else adapter_state(model),
                  str(directory / ADAPTER_WEIGHTS))
        written = [directory / ADAPTER_WEIGHTS]
        stale = [directory / n for n in (WEIGHTS, BERT_CONFIG, "tokenizer.json",
                                         "tokenizer_config.json", "special_tokens_map.json",
                                         "vocab.txt")]
        meta = {"kind": LORA, "adapter": lora.as_json(), **meta}
    for path in stale:
        path.unlink(missing_ok=True)
    (directory / NLU_CONFIG).write_text(
        json.dumps({"format": FORMAT, **meta}, indent=2) + "\n", encoding="utf-8"
    )
    return [*written, directory / NLU_CONFIG]


def load(directory: Path, encoder_dir: Path | None = None) -> tuple[JointBert, Any, dict[str, Any]]:
    """The transformers JointBert, its transformers tokenizer and the metadata of a model
    directory: the same weights :func:`.weights.load_joint` reads for numpy inference, in
    torch modules (the reference that inference is tested against).
    """
    meta = read_meta(directory)
    stored = read_model(directory, meta, encoder_dir)
    model = JointBert(BertConfig.from_dict(stored.config), len(meta["intents"]), len(meta["slot_labels"]))
    missing, unexpected = model.load_state_dict(
        {k: torch.from_numpy(np.array(v)) for k, v in stored.state.items()}, strict=False)
    if missing or [k for k in unexpected if not k.endswith("position_ids")]:
        raise ValueError(f"{directory}: the weights do not fit the model ({(missing + unexpected)[:3]})")
    return model.eval(), load_tokenizer(stored.tokenizer_dir), meta


def trainable_names(model: nn.Module) -> Sequence[str]:
    """Names of the parameters that train (for logs and tests)."""
    return [n for n, p in model.named_parameters() if p.requires_grad]
