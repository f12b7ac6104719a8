"""BERT inference in numpy: the encoder, its pooler, and JointBERT's two heads.

What ``transformers.BertModel`` computes in eval mode for the encoders the NLU
uses (absolute positions, exact GELU, post-LayerNorm blocks), written out so
that parsing needs neither torch nor transformers: importing those takes
seconds, and a 6-layer, 384-wide encoder on a short sentence takes
milliseconds.  The weights are plain arrays named as in the saved models
(``embeddings.…``, ``encoder.layer.N.…``, ``pooler.dense.…``; see
:mod:`.weights`, which reads and merges them).  ``tests/nlu/test_nlu_numpy.py``
checks it against transformers.

Everything runs in float32, as torch does; GELU's ``erf`` is a rational
approximation (Numerical Recipes' ``erfcc``, error under 1e-7), within a unit
in the last place of torch's.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float32]

#: ``erfc(z) ≈ t·exp(-z² + P(t))``, t = 1/(1 + z/2): P's coefficients, highest power first.
_ERFC = tuple(np.float32(c) for c in (
    0.17087277, -0.82215223, 1.48851587, -1.13520398, 0.27886807, -0.18628806, 0.09678418,
    0.37409196, 1.00002368, -1.26551223,
))
_SQRT_HALF = np.float32(0.7071067811865476)


@functools.cache
def _blas_controller() -> Any:
    try:
        from threadpoolctl import ThreadpoolController
    except ImportError:  # optional: without it BLAS keeps its own thread count
        return None
    return ThreadpoolController()


@contextlib.contextmanager
def one_blas_thread() -> Iterator[None]:
    """Run numpy's matrix products on one thread (when threadpoolctl is installed).

    The matrices of a sentence are small: BLAS threads gain nothing on them, and on a
    busy machine waking them costs more than the whole sentence (0.5 s against 10 ms
    for a first parse on this project's 2 shared cores).
    """
    controller = _blas_controller()
    if controller is None:
        yield
        return
    with controller.limit(limits=1, user_api="blas"):
        yield


@dataclass(frozen=True)
class BertShape:
    """The sizes of an encoder (the fields of its ``config.json`` that inference needs)."""

    hidden: int
    layers: int
    heads: int
    eps: float = 1e-12

    @classmethod
    def from_config(cls, config: Mapping[str, Any]) -> BertShape:
        """From a transformers ``BertConfig`` JSON; refuses what this module does not compute."""
        act = config.get("hidden_act", "gelu")
        position = config.get("position_embedding_type", "absolute")
        if act != "gelu" or position != "absolute":
            raise ValueError(f"unsupported encoder (hidden_act {act!r}, position embeddings "
                             f"{position!r}): expected an exact-GELU BERT with absolute positions")
        shape = cls(int(config["hidden_size"]), int(config["num_hidden_layers"]),
                    int(config["num_attention_heads"]), float(config.get("layer_norm_eps", 1e-12)))
        if shape.hidden % shape.heads:
            raise ValueError(f"hidden size {shape.hidden} is not a multiple of {shape.heads} heads")
        return shape


def gelu(x: Array) -> Array:
    """``x·Φ(x)``, the exact GELU of BERT (the largest element-wise step of a block, so it
    works in place on few temporaries; `x` itself is not modified)."""
    z = np.abs(x)
    z *= _SQRT_HALF
    t = z * np.float32(0.5)
    t += np.float32(1.0)
    np.reciprocal(t, out=t)
    poly = t * _ERFC[0]
    poly += _ERFC[1]
    for coefficient in _ERFC[2:]:
        poly *= t
        poly += coefficient
    z *= z
    poly -= z
    np.exp(poly, out=poly)
    poly *= t  # erfc(|x|/√2)
    poly *= np.float32(0.5)  # Φ(-|x|)
    np.subtract(np.float32(1.0), poly, out=poly, where=x >= 0)  # Φ(x)
    poly *= x
    return poly


def layer_norm(x: Array, weight: Array, bias: Array, eps: float) -> Array:
    """LayerNorm over the last axis (biased variance, as torch)."""
    centred: Array = x - x.mean(axis=-1, keepdims=True)
    var = np.mean(np.square(centred), axis=-1, keepdims=True)
    centred /= np.sqrt(var + np.float32(eps))
    centred *= weight
    centred += bias
    return centred


def softmax(x: Array, axis: int = -1) -> Array:
    """Numerically stable softmax."""
    e: Array = np.exp(x - x.max(axis=axis, keepdims=True))
    e /= e.sum(axis=axis, keepdims=True)
    return e


class Linear:
    """``y = x·Wᵀ + b`` with W as stored (out, in)."""

    def __init__(self, weight: Array, bias: Array) -> None:
        # a transposed view, not a copy: BLAS multiplies by Wᵀ as it is
        self.weight_t = np.asarray(weight, dtype=np.float32).T
        self.bias = np.asarray(bias, dtype=np.float32)

    @classmethod
    def named(cls, state: Mapping[str, Array], name: str) -> Linear:
        return cls(state[f"{name}.weight"], state[f"{name}.bias"])

    def __call__(self, x: Array) -> Array:
        y = x @ self.weight_t
        y += self.bias
        return y


class Block:
    """One transformer block: self-attention and feed-forward, each with a residual and a
    LayerNorm after it."""

    def __init__(self, state: Mapping[str, Array], prefix: str, shape: BertShape) -> None:
        att = f"{prefix}attention."
        names = [f"{att}self.{n}" for n in ("query", "key", "value")]
        # one matrix product for the three projections
        self.qkv = Linear(np.concatenate([state[f"{n}.weight"] for n in names]),
                          np.concatenate([state[f"{n}.bias"] for n in names]))
        self.attention_out = Linear.named(state, f"{att}output.dense")
        self.attention_norm = (state[f"{att}output.LayerNorm.weight"],
                               state[f"{att}output.LayerNorm.bias"])
        self.intermediate = Linear.named(state, f"{prefix}intermediate.dense")
        self.output = Linear.named(state, f"{prefix}output.dense")
        self.output_norm = (state[f"{prefix}output.LayerNorm.weight"],
                            state[f"{prefix}output.LayerNorm.bias"])
        self.shape = shape

    def __call__(self, x: Array, mask_bias: Array) -> Array:
        """`x`: (batch, tokens, hidden); `mask_bias`: (batch, 1, 1, tokens), 0 or very negative."""
        batch, tokens, hidden = x.shape
        heads = self.shape.heads
        size = hidden // heads
        flat = x.reshape(batch * tokens, hidden)
        qkv = self.qkv(flat).reshape(batch, tokens, 3, heads, size).transpose(2, 0, 3, 1, 4)
        q, k, v = qkv[0], qkv[1], qkv[2]  # (batch, heads, tokens, size)
        scores = q @ k.transpose(0, 1, 3, 2)
        scores /= np.float32(np.sqrt(size))
        scores += mask_bias
        context = softmax(scores) @ v
        context = context.transpose(0, 2, 1, 3).reshape(batch * tokens, hidden)
        attended = self.attention_out(context)
        attended += flat
        attended = layer_norm(attended, *self.attention_norm, self.shape.eps)
        out = self.output(gelu(self.intermediate(attended)))
        out += attended
        return layer_norm(out, *self.output_norm, self.shape.eps).reshape(batch, tokens, hidden)


class BertEncoder:
    """A BERT encoder (and its pooler, when the weights have one).

    `state` holds the encoder's arrays under ``prefix`` (``""`` for a pretrained
    encoder's own file, ``"bert."`` inside a JointBERT).
    """

    def __init__(self, state: Mapping[str, Array], shape: BertShape, prefix: str = "") -> None:
        emb = f"{prefix}embeddings."
        self.shape = shape
        self.word = np.asarray(state[f"{emb}word_embeddings.weight"], dtype=np.float32)
        self.position = np.asarray(state[f"{emb}position_embeddings.weight"], dtype=np.float32)
        # the models are called without token_type_ids: every token is of type 0
        self.token_type = np.asarray(state[f"{emb}token_type_embeddings.weight"][0], dtype=np.float32)
        self.norm = (state[f"{emb}LayerNorm.weight"], state[f"{emb}LayerNorm.bias"])
        self.blocks = [Block(state, f"{prefix}encoder.layer.{i}.", shape) for i in range(shape.layers)]
        pooler = f"{prefix}pooler.dense"
        self.pooler = Linear.named(state, pooler) if f"{pooler}.weight" in state else None

    def hidden_states(self, input_ids: NDArray[np.int64], attention_mask: NDArray[np.int64]) -> list[Array]:
        """The embedding output and the output of every block: ``layers + 1`` arrays of
        (batch, tokens, hidden), as ``output_hidden_states=True`` gives them."""
        tokens = input_ids.shape[1]
        if tokens > len(self.position):
            raise ValueError(f"{tokens} tokens exceed the encoder's {len(self.position)} positions")
        x = self.word[input_ids]
        x += self.position[:tokens]
        x += self.token_type
        x = layer_norm(x, *self.norm, self.shape.eps)
        # masked keys get the most negative float (transformers' choice): exp underflows to 0
        mask_bias = np.where(attention_mask[:, None, None, :] > 0, np.float32(0.0),
                             np.finfo(np.float32).min).astype(np.float32)
        states = [x]
        with one_blas_thread():
            for block in self.blocks:
                x = block(x, mask_bias)
                states.append(x)
        return states

    def pooled(self, last: Array) -> Array:
        """BERT's pooler: tanh of a dense layer on the first ([CLS]) token."""
        if self.pooler is None:
            raise ValueError("these encoder weights have no pooler")
        return np.tanh(self.pooler(np.ascontiguousarray(last[:, 0])))


class JointBertArrays:
    """JointBERT (Chen et al., 2019) for inference: the encoder, an intent head on the
    pooled [CLS] and a slot head on every token."""

    def __init__(self, state: Mapping[str, Array], shape: BertShape) -> None:
        self.encoder = BertEncoder(state, shape, prefix="bert.")
        self.intent_head = Linear.named(state, "intent_head")
        self.slot_head = Linear.named(state, "slot_head")

    def __call__(self, input_ids: NDArray[np.int64], attention_mask: NDArray[np.int64]) -> tuple[Array, Array]:
        """Intent logits (batch, intents) and slot logits (batch, tokens, slots)."""
        last = self.encoder.hidden_states(input_ids, attention_mask)[-1]
        batch, tokens, hidden = last.shape
        slots = self.slot_head(last.reshape(batch * tokens, hidden)).reshape(batch, tokens, -1)
        return self.intent_head(self.encoder.pooled(last)), slots
