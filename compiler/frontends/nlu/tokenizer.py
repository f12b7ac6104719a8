"""The encoder's WordPiece tokenizer, straight from the ``tokenizers`` library.

transformers' fast BERT tokenizer is this same Rust tokenizer read from the same
``tokenizer.json``; using it directly spares inference the import of
transformers.  :class:`WordPieceTokenizer` is called like a transformers
tokenizer (``tok(texts, padding=True, truncation=True, max_length=…,
return_offsets_mapping=True)``) and returns a :class:`TokenBatch` that
:mod:`.encoding` reads as it reads transformers' ``BatchEncoding``
(``batch["input_ids"]``, ``batch["offset_mapping"]``, ``batch.word_ids(i)``).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tokenizers import Encoding, Tokenizer

TOKENIZER_FILE = "tokenizer.json"
VOCAB_FILE = "vocab.txt"


class TokenBatch:
    """A batch of encodings, padded to the longest."""

    def __init__(self, encodings: Sequence[Encoding]) -> None:
        self.encodings = list(encodings)
        self._columns: dict[str, list[Any]] = {
            "input_ids": [e.ids for e in self.encodings],
            "attention_mask": [e.attention_mask for e in self.encodings],
            "offset_mapping": [e.offsets for e in self.encodings],
        }

    def __getitem__(self, key: str) -> list[Any]:
        return self._columns[key]

    def __len__(self) -> int:
        return len(self.encodings)

    def word_ids(self, index: int) -> list[int | None]:
        """The word of each token of the `index`-th text (None for special tokens and padding)."""
        return list(self.encodings[index].word_ids)


class WordPieceTokenizer:
    """A BERT tokenizer (normaliser, pre-tokenizer, WordPiece, [CLS] … [SEP])."""

    def __init__(self, tokenizer: Tokenizer) -> None:
        self.tokenizer = tokenizer
        self.tokenizer.no_truncation()
        self.tokenizer.no_padding()
        pad = tokenizer.token_to_id("[PAD]")
        self.pad_id = 0 if pad is None else pad

    @classmethod
    def load(cls, directory: Path) -> WordPieceTokenizer:
        """``tokenizer.json`` of `directory`, else a BERT tokenizer over its ``vocab.txt``."""
        path = directory / TOKENIZER_FILE
        if path.is_file():
            return cls(Tokenizer.from_file(str(path)))
        vocab = directory / VOCAB_FILE
        if not vocab.is_file():
            raise ValueError(f"no {TOKENIZER_FILE} or {VOCAB_FILE} in {directory}")
        from tokenizers.implementations import BertWordPieceTokenizer  # type: ignore[attr-defined]

        settings: dict[str, Any] = {}
        config = directory / "tokenizer_config.json"
        if config.is_file():
            settings = json.loads(config.read_text(encoding="utf-8"))
        word_piece = BertWordPieceTokenizer(
            str(vocab), lowercase=bool(settings.get("do_lower_case", True)),
            strip_accents=settings.get("strip_accents"),
            handle_chinese_chars=bool(settings.get("tokenize_chinese_chars", True)),
        )
        return cls(word_piece._tokenizer)

    def __call__(self, texts: Sequence[str], *, padding: bool = True, truncation: bool = True,
                 max_length: int = 512, return_offsets_mapping: bool = True) -> TokenBatch:
        """Encode `texts` with the special tokens, cut to `max_length` tokens and padded to
        the longest (the arguments mirror transformers'; offsets are always returned)."""
        del return_offsets_mapping
        tok = self.tokenizer
        if truncation:
            tok.enable_truncation(max_length)
        else:
            tok.no_truncation()
        if padding:
            tok.enable_padding(pad_id=self.pad_id, pad_token=tok.id_to_token(self.pad_id) or "[PAD]")
        else:
            tok.no_padding()
        return TokenBatch(tok.encode_batch(list(texts)))


def load_tokenizer(directory: Path) -> WordPieceTokenizer:
    """The tokenizer stored in `directory` (an encoder package or a full model directory)."""
    return WordPieceTokenizer.load(directory)
