"""JointBERT (Chen et al., 2019): one encoder, an intent head on [CLS], a slot head per token.

Two forms on disk, told apart by ``kind`` in ``nlu.json``:

* ``full`` — every weight (``model.safetensors``, ~88 MB), the encoder's config
  and the tokenizer: what a full fine-tune saves;
* ``lora`` — LoRA adapters (Hu et al., 2021) on the encoder's linear layers
  plus the few tensors trained outright (heads, LayerNorms), in fp16
  (``adapter.safetensors``, under 1 MB).  The pretrained encoder, its config and
  its tokenizer are read from the language's encoder package at load time
  and the adapters are merged into it (W + B·A·alpha/r), so inference needs
  neither peft nor the training code.

No pickles: safetensors and JSON only.  Needs torch and transformers (the
``nlu`` extra); import it lazily.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import torch
from torch import nn

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")

from transformers import AutoTokenizer, BertConfig, BertModel
from transformers.utils import logging as hf_logging

from .lora import LORA, LoraSpec
from .paths import MODEL_FILE

hf_logging.set_verbosity_error()  # type: ignore[no-untyped-call]
hf_logging.disable_progress_bar()  # type: ignore[no-untyped-call]

WEIGHTS = "model.safetensors"
ADAPTER_WEIGHTS = "adapter.safetensors"
BERT_CONFIG = "bert_config.json"
NLU_CONFIG = MODEL_FILE
FORMAT = 1
FULL = "full"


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


def merge_adapter(model: JointBert, state: dict[str, torch.Tensor], spec: LoraSpec) -> None:
    """Merge a stored adapter into a plain JointBert on the pretrained encoder, in place."""
    params = dict(model.named_parameters())
    done: set[str] = set()
    with torch.no_grad():
        for key in sorted(state):
            if key.endswith(".lora_A"):
                layer = key[: -len(".lora_A")]
                a, b = state[key].float(), state[f"{layer}.lora_B"].float()
                weight = params.get(f"{layer}.weight")
                if weight is None or weight.shape != (b.shape[0], a.shape[1]):
                    raise ValueError(f"adapter layer {layer} does not fit the encoder")
                weight.add_((b @ a) * spec.scaling)
                done.update((key, f"{layer}.lora_B"))
            elif not key.endswith(".lora_B"):
                param = params.get(key)
                if param is None or param.shape != state[key].shape:
                    raise ValueError(f"adapter tensor {key} does not fit the model")
                param.copy_(state[key].float())
                done.add(key)
    if set(state) - done:
        raise ValueError(f"unused adapter tensors: {sorted(set(state) - done)[:3]}")


def file_sha256(path: Path) -> str:
    """Hex SHA-256 of a file (the pretrained weights a LoRA model was trained on)."""
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def encoder_fingerprint(encoder_dir: Path) -> dict[str, Any]:
    """Size and SHA-256 of the pretrained weights (checked when a LoRA model loads)."""
    weights = encoder_dir / WEIGHTS
    return {"weights": WEIGHTS, "bytes": weights.stat().st_size, "sha256": file_sha256(weights)}


def merged_copy(model: JointBert, state: dict[str, torch.Tensor], spec: LoraSpec) -> JointBert:
    """A plain JointBert with the (fp16) adapter `state` merged into `model`'s frozen encoder
    weights: the model :func:`load` rebuilds from disk."""
    plain = JointBert(model.config, model.intent_head.out_features, model.slot_head.out_features)
    base = {k.replace(".base_layer.", "."): v for k, v in model.state_dict().items() if "lora_" not in k}
    plain.load_state_dict(base)
    merge_adapter(plain, state, spec)
    return plain.eval()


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


def read_meta(directory: Path) -> dict[str, Any]:
    """``nlu.json`` of a model directory (format checked)."""
    meta: dict[str, Any] = json.loads((directory / NLU_CONFIG).read_text(encoding="utf-8"))
    if meta.get("format") != FORMAT:
        raise ValueError(f"{directory}: unsupported model format {meta.get('format')!r}")
    return meta


def load(directory: Path, encoder_dir: Path | None = None) -> tuple[JointBert, Any, dict[str, Any]]:
    """Model (eval mode), tokenizer and metadata saved by :func:`save`.

    A LoRA model is merged into the pretrained encoder of its language
    (`encoder_dir`, default: the language's ``encoder_dir()``), which must be the
    one it was trained on (size and SHA-256 of the weights are checked).
    """
    from safetensors.torch import load_file

    meta = read_meta(directory)
    n_intents, n_slots = len(meta["intents"]), len(meta["slot_labels"])
    if meta.get("kind", FULL) == FULL:
        config = BertConfig.from_json_file(str(directory / BERT_CONFIG))
        model = JointBert(config, n_intents, n_slots)
        model.load_state_dict(load_file(str(directory / WEIGHTS)))
        tokenizer = load_tokenizer(directory)
    elif meta["kind"] == LORA:
        from .language import get_language

        base = encoder_dir or get_language(str(meta.get("language", "en"))).encoder_dir()
        _check_encoder(base, meta.get("encoder", {}))
        spec = LoraSpec.from_json(meta["adapter"])
        model = JointBert.from_encoder(base, n_intents, n_slots)
        merge_adapter(model, load_file(str(directory / ADAPTER_WEIGHTS)), spec)
        tokenizer = load_tokenizer(base)
    else:
        raise ValueError(f"{directory}: unknown model kind {meta['kind']!r}")
    model.eval()
    return model, tokenizer, meta


def _check_encoder(encoder_dir: Path, recorded: Any) -> None:
    expected = recorded.get("fingerprint") if isinstance(recorded, dict) else None
    if not expected:
        return
    weights = encoder_dir / str(expected.get("weights", WEIGHTS))
    if not weights.is_file() or weights.stat().st_size != expected.get("bytes"):
        raise ValueError(f"the pretrained encoder in {encoder_dir} is not the one the adapter "
                         f"was trained on ({recorded.get('name', 'its package')}); "
                         "`skillc nlu train` trains a model for the installed one")
    if "sha256" in expected and file_sha256(weights) != expected["sha256"]:
        raise ValueError(f"the pretrained encoder in {encoder_dir} differs from the one the "
                         "adapter was trained on (SHA-256 of its weights); `skillc nlu train` "
                         "trains a model for the installed one")


def trainable_names(model: nn.Module) -> Sequence[str]:
    """Names of the parameters that train (for logs and tests)."""
    return [n for n, p in model.named_parameters() if p.requires_grad]
