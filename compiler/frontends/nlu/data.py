"""The labelled data set: generated utterances with an intent and character-level slots.

The generator is language-independent: a :class:`~.language.Language` draws
utterances as labelled segments; this module adds typos, joins the segments
into text with exact character spans, removes duplicates and splits the set
deterministically (stratified by intent) into train, dev and test.  Word-level
BIO tags are derived from the spans, so the same data serves any tokenizer.

No torch here: ``skillc nlu data`` runs on the base install.
"""

from __future__ import annotations

import json
import random
import re
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .api import INTENTS, SLOTS
from .language import Language, Segment, get_language

SPLITS = ("train", "dev", "test")
#: The number of utterances of NL2BT's data set.
DEFAULT_SIZE = 8015
SPLIT_SHARES = (0.8, 0.1, 0.1)


@dataclass(frozen=True)
class Span:
    """A slot over ``text[start:end]``."""

    label: str
    start: int
    end: int


@dataclass(frozen=True)
class Example:
    """One labelled utterance."""

    text: str
    intent: str
    spans: tuple[Span, ...] = ()

    def slots(self) -> dict[str, str]:
        """The first value of each slot, as the Parse API reports them."""
        found: dict[str, str] = {}
        for span in self.spans:
            found.setdefault(span.label, self.text[span.start : span.end])
        return found

    def to_json(self, language: Language | None = None) -> dict[str, Any]:
        """A JSONL record: text, intent, slots (with offsets), words and BIO tags."""
        words, tags = word_tags(self, language or get_language())
        return {
            "text": self.text,
            "intent": self.intent,
            "slots": [
                {
                    "label": s.label,
                    "start": s.start,
                    "end": s.end,
                    "value": self.text[s.start : s.end],
                }
                for s in self.spans
            ],
            "words": words,
            "tags": tags,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Example:
        """Read a record written by :meth:`to_json` (words and tags are ignored)."""
        text = str(data["text"])
        spans = []
        for slot in data.get("slots", []):
            span = Span(str(slot["label"]), int(slot["start"]), int(slot["end"]))
            if not 0 <= span.start < span.end <= len(text):
                raise ValueError(f"slot {slot} outside {text!r}")
            spans.append(span)
        return cls(text, str(data["intent"]), tuple(spans))


@dataclass
class Dataset:
    """The three splits."""

    train: list[Example] = field(default_factory=list)
    dev: list[Example] = field(default_factory=list)
    test: list[Example] = field(default_factory=list)

    def split(self, name: str) -> list[Example]:
        """One split by name."""
        if name not in SPLITS:
            raise ValueError(f"unknown split {name!r}; expected one of {', '.join(SPLITS)}")
        return list(getattr(self, name))

    def __len__(self) -> int:
        return len(self.train) + len(self.dev) + len(self.test)


# ---------------------------------------------------------------------------
# Rendering segments into text


def render(segments: Iterable[Segment], language: Language) -> tuple[str, tuple[Span, ...]]:
    """Join segments with the language's spacing; adjacent segments of one label merge."""
    text = ""
    spans: list[Span] = []
    prev_label: str | None = None
    for piece, label in segments:
        if not piece:
            continue
        sep = language.separator(text, piece) if text else ""
        start = len(text) + len(sep)
        text += sep + piece
        if label is not None:
            if spans and prev_label == label and spans[-1].end == start - len(sep):
                spans[-1] = Span(label, spans[-1].start, len(text))
            else:
                spans.append(Span(label, start, len(text)))
        prev_label = label
    return text, tuple(spans)


def word_spans(text: str, language: Language) -> list[tuple[int, int]]:
    """Character ranges of the words the tagger labels."""
    return [(m.start(), m.end()) for m in re.finditer(language.word_pattern, text)]


def bio_for_words(words: list[tuple[int, int]], spans: Iterable[Span]) -> list[str]:
    """The BIO tag of each word (character range) given the slot spans."""
    tags = ["O"] * len(words)
    for span in spans:
        first = True
        for index, (start, end) in enumerate(words):
            if start >= span.start and end <= span.end:
                tags[index] = ("B-" if first else "I-") + span.label
                first = False
    return tags


def word_tags(example: Example, language: Language) -> tuple[list[str], list[str]]:
    """Words and their BIO tags."""
    ranges = word_spans(example.text, language)
    return [example.text[s:e] for s, e in ranges], bio_for_words(ranges, example.spans)


def slot_labels() -> list[str]:
    """The BIO label set: O, then B-/I- of every slot."""
    return ["O", *[f"{p}-{s}" for s in SLOTS for p in ("B", "I")]]


# ---------------------------------------------------------------------------
# Noise


def add_typos(rng: random.Random, segments: list[Segment], language: Language) -> list[Segment]:
    """One or two seeded character edits (drop, swap, repeat, neighbour key) in words."""
    neighbours = language.keyboard_neighbours
    if not neighbours:
        return segments
    segments = list(segments)
    for _ in range(1 if rng.random() < 0.75 else 2):
        candidates = [
            (i, m)
            for i, (piece, _label) in enumerate(segments)
            for m in re.finditer(r"[A-Za-z]{3,}", piece)
        ]
        if not candidates:
            break
        index, match = rng.choice(candidates)
        word = match.group()
        pos = rng.randrange(1, len(word))  # keep the first letter: people rarely miss it
        kind = rng.choice(("drop", "swap", "repeat", "neighbour"))
        if kind == "drop" and len(word) > 3:
            new = word[:pos] + word[pos + 1 :]
        elif kind == "swap" and pos < len(word) - 1:
            new = word[:pos] + word[pos + 1] + word[pos] + word[pos + 2 :]
        elif kind == "repeat":
            new = word[: pos + 1] + word[pos:]
        else:
            letter = word[pos].lower()
            keys = neighbours.get(letter, "")
            if not keys:
                continue
            sub = rng.choice(keys)
            new = word[:pos] + (sub.upper() if word[pos].isupper() else sub) + word[pos + 1 :]
        piece, label = segments[index]
        segments[index] = (piece[: match.start()] + new + piece[match.end() :], label)
    return segments


# ---------------------------------------------------------------------------
# Generation


def sample_example(rng: random.Random, language: Language, intent: str) -> Example:
    """One utterance of `intent`, decorated and possibly with typos."""
    segments = language.sample(rng, intent)
    segments = language.decorate(rng, segments, intent)
    if rng.random() < language.typo_rate:
        segments = add_typos(rng, segments, language)
    text, spans = render(segments, language)
    return Example(text, intent, spans)


def iter_examples(seed: int, language: Language) -> Iterator[Example]:
    """An endless, seeded stream of unique utterances (intents drawn by weight)."""
    rng = random.Random(f"skillc-nlu-{language.code}-{seed}")
    intents = list(language.intent_weights)
    weights = [language.intent_weights[i] for i in intents]
    seen: set[str] = set()
    while True:
        intent = rng.choices(intents, weights)[0]
        example = sample_example(rng, language, intent)
        key = example.text.strip()
        if not key or key in seen:
            continue
        seen.add(key)
        yield example


def generate(seed: int = 0, size: int = DEFAULT_SIZE, language: str | Language = "en") -> Dataset:
    """`size` unique utterances split 80/10/10 by intent; the same seed gives the same set."""
    lang = get_language(language) if isinstance(language, str) else language
    if size < 30:
        raise ValueError("size must be at least 30")
    stream = iter_examples(seed, lang)
    examples = [next(stream) for _ in range(size)]
    by_intent: dict[str, list[Example]] = {}
    for example in examples:
        by_intent.setdefault(example.intent, []).append(example)
    dataset = Dataset()
    rng = random.Random(f"skillc-nlu-split-{seed}")
    for intent in sorted(by_intent, key=INTENTS.index):
        group = by_intent[intent]
        rng.shuffle(group)
        n_dev = round(len(group) * SPLIT_SHARES[1])
        n_test = round(len(group) * SPLIT_SHARES[2])
        dataset.test += group[:n_test]
        dataset.dev += group[n_test : n_test + n_dev]
        dataset.train += group[n_test + n_dev :]
    for part in (dataset.train, dataset.dev, dataset.test):
        rng.shuffle(part)
    return dataset


# ---------------------------------------------------------------------------
# Files


def write_dataset(dataset: Dataset, directory: Path, language: str | Language = "en") -> None:
    """Write ``train.jsonl``, ``dev.jsonl`` and ``test.jsonl`` into `directory`."""
    lang = get_language(language) if isinstance(language, str) else language
    directory.mkdir(parents=True, exist_ok=True)
    for name in SPLITS:
        lines = [json.dumps(e.to_json(lang), ensure_ascii=False) for e in dataset.split(name)]
        (directory / f"{name}.jsonl").write_text("\n".join(lines) + "\n", encoding="utf-8")


def read_examples(path: Path) -> list[Example]:
    """Read one JSONL file of examples (blank lines and ``#`` comments are skipped)."""
    examples = []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        try:
            examples.append(Example.from_json(json.loads(line)))
        except (ValueError, KeyError, TypeError) as err:
            raise ValueError(f"{path}:{number}: {err}") from err
    return examples


def read_dataset(directory: Path) -> Dataset:
    """Read the three splits written by :func:`write_dataset`."""
    missing = [n for n in SPLITS if not (directory / f"{n}.jsonl").is_file()]
    if missing:
        raise FileNotFoundError(f"{directory} has no {', '.join(m + '.jsonl' for m in missing)}")
    return Dataset(*(read_examples(directory / f"{n}.jsonl") for n in SPLITS))


def load_or_generate(data_dir: Path | None, seed: int = 0, language: str = "en") -> Dataset:
    """The splits in `data_dir`, or freshly generated ones from `seed`."""
    return read_dataset(data_dir) if data_dir is not None else generate(seed, language=language)
