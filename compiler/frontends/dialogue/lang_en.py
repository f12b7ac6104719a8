"""English language data for teaching the 3C-assembly cell by dialogue.

The lexicon maps what a user may call a thing (slot values as the NLU
returns them, after :meth:`Language.normalise`: lower case, no articles) to
the world symbols declared in ``stdlib_skills/assembly.skill``.  It is the
NLU's own English vocabulary (``frontends/nlu/lang/en/lexicon.py``: the
words its parser was trained on) plus the phrases below; primitives are
recognised with the NLU's ``canonical_skill`` (same seam), then with the
phrase tables here.  Nothing else in the dialogue front end knows English.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from ..nlu.lang.en import lexicon as nlu_lexicon
from ..nlu.lang.en.skills import canonical_skill
from .language import Language, PrimitivePhrases, Replies

ARTICLES = frozenset({"the", "a", "an", "please", "this", "that", "its", "then", "now"})
"""Words dropped from slot values and skill names."""


def _normal(phrase: str) -> str:
    """The lexicon's key form (what :meth:`Language.normalise` makes of a slot value)."""
    return Language.normalise_words(phrase, ARTICLES)


def _table(*sources: Mapping[str, Iterable[str]]) -> dict[str, str]:
    """Phrase → symbol; the first source to name a phrase wins."""
    table: dict[str, str] = {}
    for groups in sources:
        for symbol, phrases in groups.items():
            table.setdefault(_normal(symbol), symbol)
            for phrase in phrases:
                table.setdefault(_normal(phrase), symbol)
    return table


SYMBOLS = _table(
    {
        "front_camera": (
            "front camera",
            "front camera module",
            "camera",
            "camera module",
            "front facing camera",
            "selfie camera",
            "front cam",
        ),
        "ffc": (
            "ffc",
            "f f c",
            "flexible flat cable",
            "flat flexible cable",
            "flexible cable",
            "flex cable",
            "flat cable",
            "ribbon cable",
            "cable",
            "ffc cable",
        ),
        "sim_card": ("sim card", "sim", "simcard", "card", "sim chip"),
        "material_box": (
            "material box",
            "materials box",
            "box",
            "parts box",
            "material tray",
            "feeder box",
        ),
        "platform": ("platform", "staging platform", "staging area", "work platform", "stage"),
        "phone": ("phone", "handset", "mobile phone", "smartphone", "phone body", "cellphone"),
        "camera_slot": (
            "camera slot",
            "front camera slot",
            "camera pocket",
            "camera socket",
            "camera seat",
            "camera holder",
        ),
        "ffc_connector": (
            "ffc connector",
            "connector",
            "cable connector",
            "flexible flat cable connector",
            "flat cable connector",
            "flex cable connector",
            "ffc socket",
            "ffc slot",
        ),
        "sim_slot": ("sim slot", "sim card slot", "card slot", "sim socket", "sim card socket"),
    },
    nlu_lexicon.OBJECTS,
    nlu_lexicon.LOCATIONS,
)
"""Normalised phrase → world symbol of the assembly cell."""

DIRECTIONS = _table(nlu_lexicon.DIRECTIONS) | {
    "forward": "forward",
    "forwards": "forward",
    "ahead": "forward",
    "front": "forward",
    "backward": "backward",
    "backwards": "backward",
    "back": "backward",
    "up": "up",
    "upward": "up",
    "upwards": "up",
    "down": "down",
    "downward": "down",
    "downwards": "down",
    "left": "left",
    "leftward": "left",
    "leftwards": "left",
    "right": "right",
    "rightward": "right",
    "rightwards": "right",
}
"""Normalised phrase → member of the ``Direction`` enum."""

_OPEN = (
    "open pump",
    "turn on pump",
    "switch on pump",
    "turn pump on",
    "switch pump on",
    "start pump",
    "activate pump",
    "pump on",
    "open suction",
    "turn on suction",
    "start suction",
    "open vacuum",
    "turn on vacuum",
    "suck",
    "suck up",
    "open valve",
)
_CLOSE = (
    "close pump",
    "turn off pump",
    "switch off pump",
    "turn pump off",
    "switch pump off",
    "stop pump",
    "deactivate pump",
    "pump off",
    "close suction",
    "turn off suction",
    "stop suction",
    "close vacuum",
    "turn off vacuum",
    "release",
    "let go",
    "close valve",
)

PRIMITIVES = PrimitivePhrases(
    move_to=frozenset(
        {
            "move to",
            "go to",
            "move",
            "go",
            "move over to",
            "go over to",
            "move towards",
            "move toward",
            "head to",
            "reach",
            "approach",
            "move above",
            "go above",
            "move onto",
            "move over",
            "go over",
        }
    ),
    move=frozenset({"move", "go", "push", "step", "shift", "nudge", "slide"}),
    fixed={**dict.fromkeys(_OPEN, "OpenPump"), **dict.fromkeys(_CLOSE, "ClosePump")},
    names={
        "MoveTo": "move to",
        "Move": "move",
        "OpenPump": "open the pump",
        "ClosePump": "close the pump",
    },
)

REPLIES = Replies(
    learn="I haven't learned the {skill} skill, you can start teaching me now",
    call="Executing the {skill} skill.",
    completion="{skill} is learned.",
    confirm="Synonymous skills detected: {skill} and {candidate}. Do you mean {candidate}?",
    answer="OK,",
    unknown="Sorry, I don't understand.",
)
"""NL2BT Table 1, word for word."""

ENGLISH = Language(
    code="en",
    symbols=SYMBOLS,
    directions=DIRECTIONS,
    primitives=PRIMITIVES,
    replies=REPLIES,
    articles=ARTICLES,
    canonical=canonical_skill,
)
