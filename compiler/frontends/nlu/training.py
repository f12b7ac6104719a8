"""Training JointBERT on the generated data (CPU, a few minutes).

Two forms: a full fine-tune of the encoder (``TrainConfig.adapter = None``) or
LoRA adapters on the frozen pretrained encoder (``TrainConfig.adapter`` a
:class:`~.lora.LoraSpec`; needs peft), which saves a model of under 1 MB.
"""

from __future__ import annotations

import math
import os
import random
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import torch

from .api import INTENTS
from .data import Dataset, Example, slot_labels
from .encoding import IGNORE, MAX_LENGTH, align
from .inference import JointBertParser
from .language import get_language
from .lora import LoraSpec
from .metrics import Report, evaluate
from .model import (
    JointBert,
    TorchForward,
    adapter_state,
    add_lora,
    as_arrays,
    joint_loss,
    load_tokenizer,
)
from .model import save as save_model
from .tokenizer import load_tokenizer as load_inference_tokenizer
from .weights import encoder_fingerprint


@dataclass
class TrainConfig:
    """Hyper-parameters (JointBERT's, scaled for a small encoder on a CPU).

    `lr` is the encoder's learning rate: of all its weights in a full fine-tune,
    of the adapters (and LayerNorms) with `adapter`.  The defaults are those of
    the full fine-tune; `skillc nlu train` uses ``lora.ADAPTER_DEFAULTS`` (3 epochs,
    lr and head_lr 2e-3) for the adapter form.
    """

    epochs: int = 2
    batch_size: int = 32
    lr: float = 1.5e-4
    head_lr: float = 1e-3
    weight_decay: float = 0.01
    warmup: float = 0.06
    slot_weight: float = 1.0
    max_length: int = MAX_LENGTH
    seed: int = 0
    max_steps: int | None = None  # stop early (tests)
    threads: int | None = None  # default: see pick_threads
    freeze_word_embeddings: bool = True  # keeps unseen words and typos near their pretrained vectors
    adapter: LoraSpec | None = None  # LoRA on the frozen encoder instead of a full fine-tune


@dataclass
class TrainResult:
    """What a run produced."""

    model_dir: Path
    seconds: float
    dev: Report
    test: Report | None
    history: list[dict[str, float]] = field(default_factory=list)


def seed_everything(seed: int) -> None:
    """Python, torch (and numpy when present) seeds; deterministic kernels where possible."""
    random.seed(seed)
    torch.manual_seed(seed)
    try:
        import numpy

        numpy.random.seed(seed)
    except ImportError:  # pragma: no cover - numpy ships with the extra
        pass
    torch.use_deterministic_algorithms(True, warn_only=True)


def pick_threads() -> int:
    """Torch threads: all cores on an idle machine, one on a busy one.

    On a shared machine OpenMP threads wait for each other at every barrier, and
    one thread is measurably faster than two that share their cores with other jobs.
    """
    cores = os.cpu_count() or 1
    try:
        load = os.getloadavg()[0]
    except OSError:  # pragma: no cover - not on Windows
        return cores
    return max(1, min(cores, int(cores - load + 0.5)))


def _batches(examples: Sequence[Example], size: int, rng: random.Random) -> list[list[Example]]:
    """Shuffled batches.  (Sorting by length saves padding but groups the short answers
    and the long instructions into separate batches, which measurably hurt intent accuracy.)"""
    order = list(examples)
    rng.shuffle(order)
    return [order[i : i + size] for i in range(0, len(order), size)]


def _tensors(batch: dict[str, list[Any]]) -> dict[str, torch.Tensor]:
    return {k: torch.tensor(v) for k, v in batch.items()}


def train(
    dataset: Dataset,
    out_dir: Path,
    config: TrainConfig | None = None,
    *,
    language: str = "en",
    encoder: Path | Any | None = None,
    progress: bool = True,
    evaluate_test: bool = True,
    data_info: dict[str, Any] | None = None,
    log: Callable[[str], None] = print,
) -> TrainResult:
    """Fine-tune on ``dataset.train``, keep the epoch best on dev, save to `out_dir`.

    `encoder` is a pretrained encoder directory (default: the language's), or a
    ``transformers.BertConfig`` for a randomly initialised encoder (tests); the
    tokenizer always comes from the language's encoder directory.
    """
    from tqdm.auto import tqdm
    from transformers import BertConfig, get_linear_schedule_with_warmup

    cfg = config or TrainConfig()
    seed_everything(cfg.seed)
    torch.set_num_threads(cfg.threads or pick_threads())
    lang = get_language(language)
    tokenizer = load_tokenizer(lang.encoder_dir())
    intents = list(INTENTS)
    labels = slot_labels()
    intent_ids = {n: i for i, n in enumerate(intents)}
    slot_ids = {n: i for i, n in enumerate(labels)}
    label_maps = {"intents": intents, "slot_labels": labels, "max_length": cfg.max_length}

    if isinstance(encoder, BertConfig):
        model = JointBert(encoder, len(intents), len(labels))
        encoder_name = "random-init"
    else:
        encoder_dir = Path(encoder) if encoder is not None else lang.encoder_dir()
        model = JointBert.from_encoder(encoder_dir, len(intents), len(labels))
        encoder_name = lang.encoder_name if encoder is None else encoder_dir.name
    encoder_info: dict[str, Any] = {"name": encoder_name}
    if cfg.adapter is not None:
        if not isinstance(encoder, BertConfig):
            encoder_info["fingerprint"] = encoder_fingerprint(encoder_dir)
        add_lora(model, cfg.adapter)

    if cfg.freeze_word_embeddings:
        model.bert.embeddings.word_embeddings.weight.requires_grad_(False)
    trainable = [(n, p) for n, p in model.named_parameters() if p.requires_grad]
    heads = [p for n, p in trainable if not n.startswith("bert.")]
    decay = [p for n, p in trainable if n.startswith("bert.") and p.ndim > 1]
    no_decay = [p for n, p in trainable if n.startswith("bert.") and p.ndim <= 1]
    n_trainable = sum(p.numel() for _, p in trainable)
    optimizer = torch.optim.AdamW(
        [
            {"params": decay, "lr": cfg.lr, "weight_decay": cfg.weight_decay},
            {"params": no_decay, "lr": cfg.lr, "weight_decay": 0.0},
            {"params": heads, "lr": cfg.head_lr, "weight_decay": 0.0},
        ]
    )
    steps_per_epoch = math.ceil(len(dataset.train) / cfg.batch_size)
    total = steps_per_epoch * cfg.epochs
    if cfg.max_steps is not None:
        total = min(total, cfg.max_steps)
    scheduler = get_linear_schedule_with_warmup(  # type: ignore[no-untyped-call]
        optimizer, int(cfg.warmup * total), total
    )

    rng = random.Random(cfg.seed)
    start = time.perf_counter()
    history: list[dict[str, float]] = []
    best_score, best_state = -1.0, None
    step = 0
    bar = tqdm(total=total, desc="training", unit="step", disable=not progress, leave=False)
    for epoch in range(cfg.epochs):
        model.train()
        running = 0.0
        for batch_examples in _batches(dataset.train, cfg.batch_size, rng):
            if step >= total:
                break
            batch = _tensors(align(tokenizer, batch_examples, intent_ids, slot_ids, cfg.max_length))
            intent_logits, slot_logits = model(batch["input_ids"], batch["attention_mask"])
            loss = joint_loss(intent_logits, slot_logits, batch["intent"], batch["slots"], cfg.slot_weight)
            loss.backward()  # type: ignore[no-untyped-call]
            torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
            optimizer.step()
            scheduler.step()
            optimizer.zero_grad(set_to_none=True)
            step += 1
            running = 0.9 * running + 0.1 * loss.item() if step > 1 else loss.item()
            bar.update(1)
            bar.set_postfix(epoch=epoch + 1, loss=f"{running:.3f}")
        model.eval()
        parser = JointBertParser(TorchForward(model), tokenizer, label_maps)
        dev = evaluate(dataset.dev, parser.parse_many([e.text for e in dataset.dev]))
        score = dev.sentence_accuracy + dev.intent_accuracy + dev.slot_f1
        history.append({"epoch": epoch + 1, "loss": round(running, 4), **{
            k: v for k, v in dev.as_json().items() if isinstance(v, float)}})
        if progress:
            bar.write(
                f"epoch {epoch + 1}: loss {running:.3f}  dev intent {dev.intent_accuracy:.4f}"
                f"  slot F1 {dev.slot_f1:.4f}  sentence {dev.sentence_accuracy:.4f}"
            )
        if score > best_score:
            best_score = score
            best_state = {k: v.detach().clone() for k, v in model.state_dict().items()}
        if step >= total:
            break
    bar.close()
    seconds = time.perf_counter() - start
    if best_state is not None:
        model.load_state_dict(best_state)
    model.eval()
    # from here on: the model as inference loads it (numpy; the fp16 adapter merged)
    adapter = adapter_state(model) if cfg.adapter is not None else None
    parser = JointBertParser(as_arrays(model, adapter, cfg.adapter),
                             load_inference_tokenizer(lang.encoder_dir()), label_maps)
    dev = evaluate(dataset.dev, parser.parse_many([e.text for e in dataset.dev]))
    test = evaluate(dataset.test, parser.parse_many([e.text for e in dataset.test])) if evaluate_test else None
    meta = {
        "language": lang.code,
        "encoder": encoder_info,
        "intents": intents,
        "slot_labels": labels,
        "max_length": cfg.max_length,
        "train": {
            "epochs": cfg.epochs, "steps": step, "batch_size": cfg.batch_size, "lr": cfg.lr,
            "head_lr": cfg.head_lr, "seed": cfg.seed, "trainable_parameters": n_trainable,
            "seconds": round(seconds, 1), "torch": torch.__version__,
            "threads": torch.get_num_threads(),
            "examples": len(dataset.train),
        },
        "data": data_info or {},
        "history": history,
        "metrics": {"dev": dev.as_json(), **({"test": test.as_json()} if test else {})},
    }
    save_model(model, tokenizer, out_dir, meta, lora=cfg.adapter, adapter=adapter)
    return TrainResult(out_dir, seconds, dev, test, history)


__all__ = ["IGNORE", "TrainConfig", "TrainResult", "seed_everything", "train"]
