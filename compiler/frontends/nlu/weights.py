"""Model directories on disk, read for inference without torch: safetensors into numpy.

Two forms, told apart by ``kind`` in ``nlu.json`` (``model.py`` writes them):

* ``full`` — every JointBERT weight (``model.safetensors``), the encoder's
  config (``bert_config.json``) and the tokenizer files;
* ``lora`` — fp16 LoRA adapters and the other trained tensors
  (``adapter.safetensors``), merged here into the language's pretrained
  encoder (W ← W + B·A·alpha/r, in float32), whose config and tokenizer are
  read from its package; its weights must be the ones the adapter was trained
  on (size and SHA-256, recorded in ``nlu.json``).

No pickles: safetensors and JSON only.
"""

from __future__ import annotations

import functools
import hashlib
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray
from safetensors.numpy import load_file

from .bert import Array, BertEncoder, BertShape, JointBertArrays, one_blas_thread
from .lora import LORA, LoraSpec
from .paths import MODEL_FILE
from .tokenizer import WordPieceTokenizer, load_tokenizer

WEIGHTS = "model.safetensors"
ADAPTER_WEIGHTS = "adapter.safetensors"
BERT_CONFIG = "bert_config.json"
ENCODER_CONFIG = "config.json"
NLU_CONFIG = MODEL_FILE
FORMAT = 1
FULL = "full"
#: Where a JointBERT keeps its encoder's weights (a pretrained encoder's file has no prefix).
ENCODER_PREFIX = "bert."
HEADS = ("intent_head.", "slot_head.")


def read_meta(directory: Path) -> dict[str, Any]:
    """``nlu.json`` of a model directory (format checked)."""
    meta: dict[str, Any] = json.loads((directory / NLU_CONFIG).read_text(encoding="utf-8"))
    if meta.get("format") != FORMAT:
        raise ValueError(f"{directory}: unsupported model format {meta.get('format')!r}")
    return meta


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


def check_encoder(encoder_dir: Path, recorded: Any) -> None:
    """Raise ValueError unless `encoder_dir` holds the weights `recorded` in ``nlu.json``."""
    expected = recorded.get("fingerprint") if isinstance(recorded, dict) else None
    if not expected:
        return
    weights = encoder_dir / str(expected.get("weights", WEIGHTS))
    if not weights.is_file() or weights.stat().st_size != expected.get("bytes"):
        raise ValueError(f"the pretrained encoder in {encoder_dir} is not the one the adapter "
                         f"was trained on ({recorded.get('name', 'its package')}); "
                         "`skillc nlu train` trains a model for the installed one")
    if "sha256" in expected and _sha256_of(weights) != expected["sha256"]:
        raise ValueError(f"the pretrained encoder in {encoder_dir} differs from the one the "
                         "adapter was trained on (SHA-256 of its weights); `skillc nlu train` "
                         "trains a model for the installed one")


def _sha256_of(path: Path) -> str:
    stat = path.stat()
    return _cached_sha256(str(path.resolve()), stat.st_size, stat.st_mtime_ns)


@functools.lru_cache(maxsize=4)
def _cached_sha256(path: str, _size: int, _mtime: int) -> str:
    return file_sha256(Path(path))


def read_config(path: Path) -> dict[str, Any]:
    """A transformers ``BertConfig`` JSON file."""
    config: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    return config


def read_encoder(encoder_dir: Path) -> dict[str, Array]:
    """The pretrained encoder's weights (read once per process; the arrays are read-only)."""
    path = encoder_dir / WEIGHTS
    stat = path.stat()
    return _read_weights(str(path.resolve()), stat.st_size, stat.st_mtime_ns)


@functools.lru_cache(maxsize=2)
def _read_weights(path: str, _size: int, _mtime: int) -> dict[str, Array]:
    state = load_file(path)
    for array in state.values():
        array.flags.writeable = False
    return state


def merge_adapter(base: Mapping[str, Array], adapter: Mapping[str, NDArray[Any]], spec: LoraSpec) -> dict[str, Array]:
    """The JointBERT weights: `base` (names with the ``bert.`` prefix) with each adapted layer's
    ``W + (B·A)·alpha/r`` and the adapter's other tensors (LayerNorms, heads) in place of the
    base's.  `base` is not modified."""
    state = dict(base)
    done: set[str] = set()
    with one_blas_thread():
        _merge_into(state, adapter, spec, done)
    if set(adapter) - done:
        raise ValueError(f"unused adapter tensors: {sorted(set(adapter) - done)[:3]}")
    return state


def _merge_into(state: dict[str, Array], adapter: Mapping[str, NDArray[Any]], spec: LoraSpec,
                done: set[str]) -> None:
    for key in sorted(adapter):
        if key.endswith(".lora_A"):
            layer = key[: -len(".lora_A")]
            a = np.asarray(adapter[key], dtype=np.float32)
            b = np.asarray(adapter[f"{layer}.lora_B"], dtype=np.float32)
            weight = state.get(f"{layer}.weight")
            if weight is None or weight.shape != (b.shape[0], a.shape[1]):
                raise ValueError(f"adapter layer {layer} does not fit the encoder")
            delta = b @ a
            delta *= np.float32(spec.scaling)
            state[f"{layer}.weight"] = weight + delta
            done.update((key, f"{layer}.lora_B"))
        elif not key.endswith(".lora_B"):
            value = np.asarray(adapter[key], dtype=np.float32)
            old = state.get(key)
            # the heads are the adapter's own; everything else replaces a base tensor
            fits = old.shape == value.shape if old is not None else key.startswith(HEADS)
            if not fits:
                raise ValueError(f"adapter tensor {key} does not fit the model")
            state[key] = value
            done.add(key)


class Stored(NamedTuple):
    """What a model directory holds, read: the JointBERT weights (merged for the LoRA form),
    the encoder's config (``BertConfig`` JSON) and the directory of its tokenizer."""

    state: dict[str, Array]
    config: dict[str, Any]
    tokenizer_dir: Path


def read_model(directory: Path, meta: Mapping[str, Any], encoder_dir: Path | None = None) -> Stored:
    """The weights, encoder config and tokenizer directory of a model directory
    (`meta`: its ``nlu.json``; `encoder_dir`: the pretrained encoder a LoRA model is
    merged into, default the language's)."""
    if meta.get("kind", FULL) == FULL:
        state = {k: np.asarray(v, dtype=np.float32) for k, v in load_file(str(directory / WEIGHTS)).items()
                 if np.issubdtype(v.dtype, np.floating)}
        return Stored(state, read_config(directory / BERT_CONFIG), directory)
    if meta["kind"] != LORA:
        raise ValueError(f"{directory}: unknown model kind {meta['kind']!r}")
    base_dir = encoder_dir or _language_encoder(str(meta.get("language", "en")))
    check_encoder(base_dir, meta.get("encoder", {}))
    base = {ENCODER_PREFIX + k: v for k, v in read_encoder(base_dir).items()}
    adapter = load_file(str(directory / ADAPTER_WEIGHTS))
    state = merge_adapter(base, adapter, LoraSpec.from_json(meta["adapter"]))
    return Stored(state, read_config(base_dir / ENCODER_CONFIG), base_dir)


def load_joint(directory: Path, encoder_dir: Path | None = None) -> tuple[JointBertArrays, WordPieceTokenizer, dict[str, Any]]:
    """Model, tokenizer and metadata of a model directory, for inference."""
    meta = read_meta(directory)
    stored = read_model(directory, meta, encoder_dir)
    model = JointBertArrays(stored.state, BertShape.from_config(stored.config))
    return model, load_tokenizer(stored.tokenizer_dir), meta


def load_pretrained(encoder_dir: Path) -> tuple[BertEncoder, WordPieceTokenizer]:
    """The pretrained encoder as it is (no pooler needed) and its tokenizer."""
    shape = BertShape.from_config(read_config(encoder_dir / ENCODER_CONFIG))
    return BertEncoder(read_encoder(encoder_dir), shape), load_tokenizer(encoder_dir)


def _language_encoder(code: str) -> Path:
    from .language import get_language

    return get_language(code).encoder_dir()
