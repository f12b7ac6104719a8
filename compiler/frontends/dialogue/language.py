"""The language seam of the teaching dialogue: what stage II needs to know about a language.

Stage I (the NLU, ``frontends/nlu``) turns an utterance into an intent and
slots *as the user wrote them*.  Everything after that is language-free
except three things, which a :class:`Language` holds:

* the **lexicon**: slot text → world symbol (``"flexible flat cable"`` →
  ``ffc``) and direction (``"forwards"`` → ``forward``);
* the **primitive phrases**: which instructions are the world's primitive
  skills (``"open the pump"`` → ``OpenPump()``, ``"move to X"`` →
  ``MoveTo(X)``) and the phrase each primitive is known by (the synonym
  module compares an unknown skill name with it);
* the **reply templates** of NL2BT Table 1.

Another language is another module like :mod:`.lang_en`, registered in
:func:`skillc.compiler.frontends.dialogue.get_language` (the package, which
imports the language modules; this module imports none of them).
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Replies:
    """The agent's reply templates (NL2BT Table 1); ``{skill}``/``{candidate}`` are filled in."""

    learn: str
    call: str
    completion: str
    confirm: str
    answer: str
    unknown: str
    accepted: str = "{skill} means {candidate}."
    """A synonym sure enough to take without asking (a calibrated probability above the band)."""


@dataclass(frozen=True)
class PrimitivePhrases:
    """How a language names the world's primitive skills.

    ``move_to``: skill phrases that mean ``MoveTo(target)`` when the
    instruction names one target (object or destination) and no direction;
    ``move``: phrases that mean ``Move(direction)`` with a direction and no
    target; ``fixed``: whole command phrases (skill words plus any object words
    that are not a world symbol, articles dropped) → a primitive without
    arguments, e.g. ``"open pump"`` → ``OpenPump``.  ``names``: the phrase each
    primitive is known by, for replies and for the synonym module.
    """

    move_to: frozenset[str]
    move: frozenset[str]
    fixed: Mapping[str, str]
    names: Mapping[str, str]


@dataclass(frozen=True)
class Language:
    """Everything stage II and BT-Generation need to know about one language."""

    code: str
    symbols: Mapping[str, str]
    """Normalised phrase → world symbol (the world's ``object``/``location`` names)."""
    directions: Mapping[str, str]
    """Normalised phrase → member of the world's ``Direction`` enum."""
    primitives: PrimitivePhrases
    replies: Replies
    articles: frozenset[str]
    """Words dropped when a phrase is normalised or turned into an identifier."""
    canonical: Callable[[str, Mapping[str, str]], str | None] | None = field(
        default=None, compare=False
    )
    """The NLU's ``canonical_skill(skill, slots)``: the primitive a parsed phrase names, if clear."""
    identifier: Callable[[str], str] | None = field(default=None, compare=False)
    """Optional override of :func:`ascii_identifier` (for scripts without Latin letters)."""

    @staticmethod
    def normalise_words(text: str, articles: frozenset[str]) -> str:
        """Lower case, punctuation and hyphens to spaces, ``articles`` dropped, spaces collapsed."""
        lowered = unicodedata.normalize("NFKC", text).casefold()
        words = re.sub(r"[^\w\s]|_", " ", lowered).split()
        return " ".join(w for w in words if w not in articles)

    def normalise(self, text: str) -> str:
        """Lower case, punctuation and hyphens to spaces, articles dropped, spaces collapsed."""
        return self.normalise_words(text, self.articles)

    def symbol(self, text: str) -> str | None:
        """The world symbol a slot value names, or None."""
        phrase = self.normalise(text)
        if phrase in self.symbols:
            return self.symbols[phrase]
        joined = phrase.replace(" ", "_")
        return joined if joined in self.symbols.values() else None

    def direction(self, text: str) -> str | None:
        """The direction a slot value names, or None."""
        phrase = self.normalise(text)
        if phrase in self.directions:
            return self.directions[phrase]
        return phrase if phrase in self.directions.values() else None

    def to_identifier(self, phrase: str) -> str:
        """An identifier for a skill phrase (see :func:`ascii_identifier`)."""
        if self.identifier is not None:
            return self.identifier(phrase)
        return ascii_identifier(self.normalise(phrase))


def ascii_identifier(phrase: str) -> str:
    """``"move over to"`` → ``move_over_to``: ASCII letters, digits and underscores.

    Accents are stripped (``"déplacer"`` → ``deplacer``); a phrase with no Latin
    letter or digit at all gets a stable hash name (``skill_3f2a91c4``); a
    leading digit gets an ``s_`` prefix.
    """
    import hashlib

    ascii_text = unicodedata.normalize("NFKD", phrase).encode("ascii", "ignore").decode()
    words = re.findall(r"[A-Za-z0-9]+", ascii_text.lower())
    if not words:
        digest = hashlib.sha1(phrase.encode("utf-8")).hexdigest()[:8]
        return f"skill_{digest}"
    name = "_".join(words)
    return f"s_{name}" if name[0].isdigit() else name
