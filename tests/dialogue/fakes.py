"""A rule-based stand-in for the NLU parser and synonym model (dialogue-logic tests only).

The shipped ``skillc teach`` always uses the trained JointBERT parser; these
fakes implement the same protocol so that stage II, BT-Generation and the
session can be tested quickly and deterministically.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field

COMPLETION = re.compile(
    r"^(that'?s it|that is it|done|finished|you have (learned|learnt|successfully)\b.*)$"
)
AFFIRM = re.compile(r"^(yes|yeah|yep|right|correct|sure)\b")
DENY = re.compile(r"^(no|nope|not really|wrong)\b")
DIRECTIONS = ("forwards", "forward", "backwards", "backward", "back", "up", "down", "left", "right")


@dataclass(frozen=True)
class FakeParse:
    """Same fields as ``skillc.compiler.frontends.nlu.Parse``."""

    text: str
    intent: str
    slots: dict[str, str]


class FakeParser:
    """Regex patterns covering the scripted test dialogues."""

    def parse(self, text: str) -> FakeParse:
        t = text.strip()
        low = t.lower().rstrip(".!")
        if COMPLETION.match(low):
            m = re.match(
                r"you have (?:learned|learnt|successfully) (?:to )?(\w+)(?: the (.+))?", low
            )
            slots: dict[str, str] = {}
            if m:
                slots["skill"] = m.group(1)
                if m.group(2):
                    slots["object"] = m.group(2)
            return FakeParse(t, "completion", slots)
        if AFFIRM.match(low):
            return FakeParse(t, "affirm", {})
        if DENY.match(low):
            return FakeParse(t, "deny", {})
        body = re.sub(r"^please\s+", "", t.rstrip(".!"), flags=re.I)
        m = re.match(r"^(open|close) the pump$", body, re.I)
        if m:
            return FakeParse(t, "instruction", {"skill": m.group(0)})
        m = re.match(
            r"^(move|go|push|turn)\s+(?:the (.+?) )?(" + "|".join(DIRECTIONS) + r")$", body, re.I
        )
        if m:
            slots = {"skill": m.group(1), "direction": m.group(3)}
            if m.group(2):
                slots["object"] = m.group(2)
            return FakeParse(t, "instruction", slots)
        m = re.match(r"^(move to|go to|travel to) the (.+)$", body, re.I)
        if m:
            return FakeParse(t, "instruction", {"skill": m.group(1), "destination": m.group(2)})
        m = re.match(r"^(\w+(?: up)?) the (.+?) (?:to|into|onto|over to) the (.+)$", body, re.I)
        if m:
            return FakeParse(
                t,
                "instruction",
                {"skill": m.group(1), "object": m.group(2), "destination": m.group(3)},
            )
        m = re.match(r"^(\w+) the (.+)$", body, re.I)
        if m:
            return FakeParse(t, "instruction", {"skill": m.group(1), "object": m.group(2)})
        return FakeParse(t, "unknown", {})


@dataclass
class FakeSynonyms:
    """Synonym 'model' from a fixed table of pairs (score 0.9, else 0.1)."""

    pairs: set[frozenset[str]] = field(
        default_factory=lambda: {
            frozenset({"relocate", "transfer"}),
            frozenset({"carry", "transfer"}),
            frozenset({"install", "assemble"}),
            frozenset({"transport", "transfer"}),
            frozenset({"send", "transfer"}),
        }
    )
    threshold: float = 0.5
    calls: list[tuple[str, str, tuple[str, ...]]] = field(default_factory=list)

    def scores(self, text: str, span: str, candidates: Iterable[str]) -> dict[str, float]:
        cands = tuple(candidates)
        self.calls.append((text, span, cands))
        return {c: 0.9 if frozenset({span.lower(), c}) in self.pairs else 0.1 for c in cands}

    def match(self, text: str, span: str, candidates: Iterable[str]) -> str | None:
        scores = self.scores(text, span, candidates)
        best = max(scores, key=lambda c: scores[c], default=None)
        return best if best is not None and scores[best] >= self.threshold else None
