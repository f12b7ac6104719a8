"""English names of library skills: humanising identifiers, recognising the stdlib skills."""

from __future__ import annotations

import re
from collections.abc import Mapping

from .lexicon import MOVE_DIR_VERBS, MOVE_TO_VERBS, PUMP_NOUNS, TRANSFER_VERBS


def humanize(name: str) -> str:
    """``OpenPump`` → ``open pump``, ``sim_card_assembly`` → ``sim card assembly``."""
    spaced = re.sub(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", " ", name)
    return " ".join(spaced.replace("_", " ").replace("-", " ").split()).lower()


_ON = {"open", "on", "start", "activate", "enable", "engage", "up", "run", "suck", "sucking",
       "apply", "begin", "trigger", "use", "kick", "grab"}
_OFF = {"close", "off", "stop", "deactivate", "disable", "disengage", "down", "cut", "release",
        "end", "let", "drop", "kill"}
_PUMP = {w for noun in PUMP_NOUNS for w in noun.split()} | {"suck", "sucking", "suction"}
_MOVE_TO = {v.split()[0] for v, _p in MOVE_TO_VERBS}
_MOVE_DIR = {v.split()[0] for v in MOVE_DIR_VERBS}
_TRANSFER = {v.split()[0] for v, _p in TRANSFER_VERBS} | {"hand"}


def canonical_skill(skill: str, slots: Mapping[str, str]) -> str | None:
    """The stdlib skill of the assembly cell a parsed phrase names, if it is clear.

    ``OpenPump``/``ClosePump`` for pump phrases, ``transfer`` for a carrying verb with
    an object and a destination, ``MoveTo`` for a motion verb with a destination,
    ``Move`` for a motion verb (or none) with a direction; otherwise None (a new skill,
    or a synonym for the synonym module to find).
    """
    words = re.findall(r"[a-z]+", skill.lower())
    if set(words) & _PUMP or words in (["let", "go"], ["release"], ["release", "it"]):
        on, off = bool(set(words) & _ON), bool(set(words) & _OFF)
        if on != off:
            return "OpenPump" if on else "ClosePump"
        return None
    head = words[0] if words else ""
    if "direction" in slots and (not head or head in _MOVE_DIR):
        return "Move"
    if "destination" in slots and "object" in slots and head in _TRANSFER:
        return "transfer"
    if "destination" in slots and "object" not in slots and head in _MOVE_TO:
        return "MoveTo"
    return None
