"""English utterance templates for the 3C-assembly teaching dialogue.

:func:`sample` draws one utterance of an intent as labelled segments;
:func:`decorate` adds politeness, fillers, punctuation and case changes.
Slot conventions (the parser learns them, the dialogue relies on them):

* ``skill`` is the verb phrase without its arguments: ``move`` in "move to the
  box", ``pick up`` in "pick up the card", and for the pump skills, which take no
  argument, the whole phrase: ``turn the vacuum on``.  Unknown verbs are skills too.
* ``object`` is the thing acted on, ``destination`` where it (or the arm) goes,
  ``direction`` one of up/down/left/right/forward/backward as written; articles,
  the arm ("the gripper") and sources ("from the box") stay outside every slot.
"""

from __future__ import annotations

import random
import re
from collections.abc import Callable

from ...language import Segment
from .lexicon import (
    ADJECTIVES,
    AFFIRM,
    AFFIRM_TAILS,
    AMOUNTS,
    COMMON_WORDS,
    COMPLETION,
    COMPLETION_PREFIXES,
    COMPLETION_SUFFIXES,
    DENY,
    DENY_TAILS,
    DIRECTIONS,
    EFFECTORS,
    FILLER_PREFIXES,
    INSTRUCTION_PREFIXES,
    INSTRUCTION_SUFFIXES,
    LOCATIONS,
    MOVE_DIR_VERBS,
    MOVE_TO_VERBS,
    NEW_LOCATIONS,
    NEW_OBJECTS,
    NEW_SKILL_VERBS,
    NUMBER_WORDS,
    OBJECTS,
    OTHER_PREFIXES,
    OTHER_SUFFIXES,
    PUMP_NOUNS,
    PUMP_OFF_PHRASES,
    PUMP_OFF_VERBS,
    PUMP_ON_PHRASES,
    PUMP_ON_VERBS,
    PUMP_SPLIT_OFF,
    PUMP_SPLIT_ON,
    SIDE_DIRECTIONS,
    SKILL_NOUNS,
    TRANSFER_VERBS,
    UNITS,
    UNKNOWN,
    UNKNOWN_DOMAIN_TEMPLATES,
    UNKNOWN_NOISE,
)

R = random.Random

# ---------------------------------------------------------------------------
# Inflection


_IRREGULAR_PP = {
    "put": "put", "take": "taken", "bring": "brought", "set": "set", "get": "got",
    "hold": "held", "do": "done", "go": "gone", "make": "made", "lay": "laid",
    "send": "sent", "cut": "cut", "spin": "spun", "build": "built", "stick": "stuck",
    "hang": "hung", "throw": "thrown", "catch": "caught", "find": "found", "run": "run",
    "come": "come", "drive": "driven", "fly": "flown", "grind": "ground", "shake": "shaken",
    "sweep": "swept", "tell": "told", "mix": "mixed", "fix": "fixed", "wrap": "wrapped",
}
_DOUBLE = {
    "stop", "plug", "grab", "drop", "flip", "snap", "clip", "tap", "strip", "trim", "wrap",
    "spin", "pin", "ship", "step", "jog", "cut", "set", "put", "get", "run", "stir", "scan",
    "tip", "rub", "nab", "dip", "grip", "sip", "zap", "chop", "mop", "pat", "knot",
}


def _inflect_word(verb: str, suffix: str) -> str:
    if suffix == "ing":
        if verb.endswith("ie"):
            return verb[:-2] + "ying"
        if verb in _DOUBLE:
            return verb + verb[-1] + "ing"
        if verb.endswith("e") and not verb.endswith(("ee", "ye", "oe")):
            return verb[:-1] + "ing"
        return verb + "ing"
    if verb in _IRREGULAR_PP:
        return _IRREGULAR_PP[verb]
    if verb in _DOUBLE:
        return verb + verb[-1] + "ed"
    if verb.endswith("e"):
        return verb + "d"
    if verb.endswith("y") and verb[-2:-1] not in "aeiou":
        return verb[:-1] + "ied"
    return verb + "ed"


def inflect(phrase: str, form: str) -> str:
    """``ing`` or ``pp`` (past participle) of a verb phrase; the first word inflects."""
    first, _, rest = phrase.partition(" ")
    word = _inflect_word(first, form)
    return f"{word} {rest}" if rest else word


# ---------------------------------------------------------------------------
# Templates: "{name}" is filled from the parts, everything else is outside every slot


def fill(template: str, parts: dict[str, list[Segment]]) -> list[Segment]:
    """Expand a template into segments."""
    out: list[Segment] = []
    for piece in re.split(r"(\{\w+\})", template):
        if piece.startswith("{") and piece.endswith("}"):
            out.extend(parts[piece[1:-1]])
        elif piece.strip():
            out.extend((word, None) for word in piece.split())
    return out


def _o(text: str) -> list[Segment]:
    text = " ".join(text.split())
    return [(text, None)] if text else []


def _slot(text: str, label: str) -> list[Segment]:
    return [(text, label)]


def _det(rng: R, article: float = 0.78) -> list[Segment]:
    if rng.random() < article:
        return _o("the")
    return _o(rng.choice(["", "", "that", "this", "your", "our", "the same", "the new"]))


def _known_object(rng: R) -> str:
    return rng.choice(OBJECTS[rng.choice(list(OBJECTS))])


def _any_object(rng: R, new: float = 0.3) -> str:
    return rng.choice(NEW_OBJECTS) if rng.random() < new else _known_object(rng)


def _location(rng: R, new: float = 0.2, objects: float = 0.2) -> str:
    r = rng.random()
    if r < new:
        return rng.choice(NEW_LOCATIONS)
    if r < new + objects:
        return _known_object(rng)
    return rng.choice(LOCATIONS[rng.choice(list(LOCATIONS))])


def _destination_np(rng: R, **kw: float) -> list[Segment]:
    return _det(rng) + _slot(_location(rng, **kw), "destination")


def _object_np(rng: R, new: float = 0.3) -> list[Segment]:
    return _det(rng) + _slot(_any_object(rng, new), "object")


def _direction(rng: R) -> tuple[str, list[Segment]]:
    key = rng.choice(list(DIRECTIONS))
    word = rng.choice(DIRECTIONS[key])
    if key in SIDE_DIRECTIONS and rng.random() < 0.45:
        lead = rng.choice(["to the", "to the", "towards the", "over to the", "to your"])
        return key, _o(lead) + _slot(word, "direction")
    if key == "forward" and rng.random() < 0.1:
        return key, _o("to the") + _slot("front", "direction")
    if rng.random() < 0.08:
        return key, _o("in the") + _slot(word, "direction") + _o("direction")
    return key, _slot(word, "direction")


def _amount(rng: R) -> str:
    r = rng.random()
    if r < 0.5:
        return rng.choice(AMOUNTS)
    number = rng.choice(NUMBER_WORDS) if rng.random() < 0.3 else str(
        rng.choice([1, 2, 3, 4, 5, 10, 15, 20, 0.5, 1.5, 2.5, 25, 50, 100])
    )
    unit = rng.choice(UNITS)
    if unit in ("cm", "mm") and rng.random() < 0.3:
        return f"{number}{unit}"
    return ("by " if rng.random() < 0.15 else "") + f"{number} {unit}"


def _effector(rng: R) -> str:
    return rng.choice(["the", "the", "your", "my"]) + " " + rng.choice(EFFECTORS)


def _nonce_verb(rng: R) -> str:
    """A made-up verb: the skill slot must not depend on knowing the word."""
    onsets = ["b", "bl", "br", "d", "dr", "f", "fl", "g", "gr", "k", "kl", "m", "n", "p",
              "pl", "pr", "s", "sk", "sl", "sn", "st", "t", "tr", "v", "z", "sh", "ch", "w"]
    vowels = ["a", "e", "i", "o", "u", "oo", "ea", "ai"]
    codas = ["", "b", "ck", "d", "g", "k", "m", "n", "nk", "p", "rf", "rt", "sh", "t", "x", "zz"]
    word = "".join(rng.choice(onsets) + rng.choice(vowels) for _ in range(rng.choice([1, 1, 2])))
    return word + rng.choice(codas)


def _new_verb(rng: R) -> str:
    return _nonce_verb(rng) if rng.random() < 0.12 else rng.choice(NEW_SKILL_VERBS)


def _skill(verb: str) -> list[Segment]:
    return _slot(verb, "skill")


# ---------------------------------------------------------------------------
# Instructions


def _move_to(rng: R) -> list[Segment]:
    verb, preps = rng.choice(MOVE_TO_VERBS)
    prep = rng.choice(preps)
    dest = _destination_np(rng)
    parts = {"v": _skill(verb), "p": _o(prep), "d": dest, "e": _o(_effector(rng)),
             "ving": _skill(inflect(verb, "ing"))}
    templates = [
        "{v} {p} {d}", "{v} {p} {d}", "{v} {p} {d}", "{v} {e} {p} {d}",
        "{v} {p} {d} now", "{v} straight {p} {d}", "{v} {p} where {d} is",
        "{p} {d}, {v} there", "{d}: {v} {p} it", "{v} {p} {d} with {e}",
        "would you mind {ving} {p} {d}", "start {ving} {p} {d}",
        "I want {e} to {v} {p} {d}", "let {e} {v} {p} {d}",
    ]
    if verb in {"move", "go", "head"} and prep:
        templates += ["{p} {d}", "over {p} {d}", "{p} {d} next", "now {p} {d}"]
    if not prep:
        templates = [t for t in templates if not t.startswith("{p}")] or ["{v} {d}"]
    return fill(rng.choice(templates), parts)


def _move_dir(rng: R) -> list[Segment]:
    verb = rng.choice(MOVE_DIR_VERBS)
    _key, direction = _direction(rng)
    amount = _amount(rng)
    parts = {"v": _skill(verb), "dir": direction, "a": _o(amount), "e": _o(_effector(rng)),
             "o": _object_np(rng, new=0.2), "ving": _skill(inflect(verb, "ing"))}
    templates = [
        "{v} {dir}", "{v} {dir}", "{v} {dir} {a}", "{v} {dir} {a}", "{v} {a} {dir}",
        "{v} {e} {dir}", "{v} {e} {dir} {a}", "{v} {e} {a} {dir}",
        "{v} {dir} a little", "{v} {dir} again", "{v} further {dir}", "{v} {o} {dir}",
        "{v} {o} {dir} {a}", "{v} it {dir}", "{v} it {dir} {a}", "{dir} {a}", "{a} {dir}",
        "{dir}, {a}", "{v} {dir} now",
        "would you mind {ving} {dir}", "{v} {dir} until you touch it",
        "{v} {dir} and stop", "{v} just {a} {dir}", "{v} {dir} for {a}",
    ]
    if verb.endswith(" it"):
        templates = [t for t in templates if "{o}" not in t and " it " not in t]
    if _key != "right":  # a bare "right" is an answer, not a motion
        templates += ["{dir}", "{dir} please"]
    return fill(rng.choice(templates), parts)


def _pump(rng: R, on: bool) -> list[Segment]:
    noun = rng.choice(PUMP_NOUNS)
    det = rng.choice(["the ", "the ", "the ", "", "your ", "the ", "that "])
    r = rng.random()
    if r < 0.55:
        verb = rng.choice(PUMP_ON_VERBS if on else PUMP_OFF_VERBS)
        phrase = f"{verb} {det}{noun}"
    elif r < 0.82:
        phrase = rng.choice(PUMP_SPLIT_ON if on else PUMP_SPLIT_OFF).format(f"{det}{noun}")
    else:
        phrase = rng.choice(PUMP_ON_PHRASES if on else PUMP_OFF_PHRASES)
    parts = {"s": _skill(phrase), "e": _o(_effector(rng))}
    templates = ["{s}", "{s}", "{s}", "{s}", "{s} now", "{s} on {e}", "{s} to grab it",
                 "{s} to hold it", "{s} and wait"]
    if not on:
        templates += ["{s} to release it", "{s} to drop it"]
    return fill(rng.choice(templates), parts)


def _transfer(rng: R) -> list[Segment]:
    verb, preps = rng.choice(TRANSFER_VERBS)
    prep = rng.choice(preps)
    obj = _object_np(rng, new=0.15)
    dest = _destination_np(rng, objects=0.05)
    source = _o(rng.choice(["the", "the", ""]) + " " + _location(rng, new=0.15, objects=0))
    parts = {"v": _skill(verb), "p": _o(prep), "o": obj, "d": dest, "src": source,
             "ving": _skill(inflect(verb, "ing"))}
    if verb == "pick up":
        templates = ["{v} {o} {p} {d}", "{v} {o} from {src} {p} {d}"]
    else:
        templates = [
            "{v} {o} {p} {d}", "{v} {o} {p} {d}", "{v} {o} {p} {d}", "{v} {o} {p} {d}",
            "{v} {o} from {src} {p} {d}", "{v} {o} from {src} {p} {d}",
            "{v} {o} over {p} {d}", "{p} {d}, {v} {o}", "{v} {p} {d} {o}",
            "{o} {p} {d}", "{o} {p} {d}, {v} it", "{o}: {v} it {p} {d}",
            "would you mind {ving} {o} {p} {d}", "I want you to {v} {o} {p} {d}",
            "{v} {o} all the way {p} {d}", "{v} {o} {p} {d} and let go",
            "{v} {o} {p} {d} using the suction cup", "take {o} and {v} it {p} {d}",
        ]
    if prep.startswith("over"):
        templates = [t for t in templates if "over {p}" not in t]
    return fill(rng.choice(templates), parts)


def _teach(rng: R) -> list[Segment]:
    verb = _new_verb(rng)
    obj = _object_np(rng, new=0.45)
    parts = {
        "v": _skill(verb), "o": obj, "d": _destination_np(rng, new=0.3),
        "ving": _skill(inflect(verb, "ing")), "n": _skill(rng.choice(SKILL_NOUNS)),
        "dir": _direction(rng)[1], "pron": _o(rng.choice(["it", "them", "this", "that"])),
    }
    frame = rng.random()
    if frame < 0.55:
        body = rng.choice(["{v} {o}", "{v} {o}", "{v} {o}", "{v} {o} {p} {d}", "{v} {pron}",
                           "{v}", "{v} {o} {dir}", "{v} {o} carefully", "{v} {o} properly",
                           "{v} {o} on {d}", "{v} {o} in {d}"])
        parts["p"] = _o(rng.choice(["to", "into", "onto", "on", "in", "with", "at"]))
        lead = rng.choice([
            "", "", "", "let me teach you how to", "I will teach you how to", "I'll teach you to",
            "I will show you how to", "I'll show you how to", "learn how to", "learn to",
            "you are going to learn to", "you will learn how to", "now learn to",
            "let's learn how to", "here's how to", "now we", "let's",
            "we are going to", "we will", "today we", "watch me", "I want to teach you to",
            "I'm teaching you to", "new skill:", "the next skill is to", "next we",
            "it is time to", "your task is to", "the task is to", "your job is to",
            "the goal is to", "learn this:", "I'd like to show you how to",
            "can you learn to", "you need to learn how to", "we need to",
        ])
        return fill(f"{lead} {body}", parts)
    if frame < 0.75:
        return fill(rng.choice([
            "{ving} {o}", "{ving} {o} is next", "next is {ving} {o}", "let's try {ving} {o}",
            "start {ving} {o}", "now we learn {ving} {o}", "today we learn {ving}",
            "let's practise {ving} {o}", "it's time for {ving} {o}",
            "how about {ving} {o}", "we'll do some {ving}", "we start with {ving} {o}",
        ]), parts)
    if frame < 0.9:
        return fill(rng.choice([
            "a new skill called {v}", "the new skill: {v}", "learn the skill {v}",
            "the skill is named {v}", "this skill is {v}", "the next skill is {v}",
            "a skill named {v}", "we call this {v}", "call this skill {v}",
            "name this skill {v}", "new skill {v}", "the skill {v}",
            "teach yourself the {v} skill", "learn {v}", "now {v}", "let's do {v}",
        ]), parts)
    return fill(rng.choice([
        "do the {n}", "perform the {n}", "run the {n}", "start the {n}", "let's do the {n}",
        "learn the {n} skill", "the {n} skill", "now the {n}", "we'll learn {n}",
        "execute the {n}", "begin {n}", "let's start the {n} skill", "do {n}",
    ]), parts)


def _instruction(rng: R) -> list[Segment]:
    kinds: list[tuple[float, Callable[[R], list[Segment]]]] = [
        (0.18, _move_to), (0.16, _move_dir), (0.09, lambda r: _pump(r, True)),
        (0.09, lambda r: _pump(r, False)), (0.20, _transfer), (0.28, _teach),
    ]
    return rng.choices([k for _w, k in kinds], [w for w, _k in kinds])[0](rng)


# ---------------------------------------------------------------------------
# The other intents


def _completion(rng: R) -> list[Segment]:
    if rng.random() < 0.62:
        return _o(rng.choice(COMPLETION))
    verb = _new_verb(rng) if rng.random() < 0.7 else rng.choice(
        [v for v, _p in TRANSFER_VERBS if v != "pick up"]
    )
    parts = {
        "v": _skill(verb), "o": _object_np(rng, new=0.4), "ving": _skill(inflect(verb, "ing")),
        "vpp": _skill(inflect(verb, "pp")), "n": _skill(rng.choice(SKILL_NOUNS)),
    }
    return fill(rng.choice([
        "that's how you {v} {o}", "that is how you {v} {o}", "and that's how you {v} {o}",
        "now you know how to {v} {o}", "now you know how to {v}", "you have learned to {v} {o}",
        "you've learned to {v}", "you have successfully {vpp} {o}", "you {vpp} {o}, well done",
        "{ving} {o} is done", "{ving} {o} is finished", "the {v} skill is learned",
        "{v} is learned", "you've learned {ving}", "finished teaching {v}",
        "that completes {ving} {o}", "that's the {v} skill", "we're done with {ving} {o}",
        "the {n} is complete", "that's the whole {n}", "{n} learned", "{n} is done",
        "the {n} skill is finished", "you can now {v} {o}", "that was {ving} {o}",
        "done with {ving}", "that's all for {ving} {o}", "we have finished {ving} {o}",
        "save this as {v}", "remember this as {v}", "store it as the {v} skill",
    ]), parts)


def _affirm(rng: R) -> list[Segment]:
    r = rng.random()
    if r < 0.7:
        return _o(rng.choice(AFFIRM))
    if r < 0.9:
        return _o(rng.choice(["yes", "yeah", "yep", "sure", "ok", "right", "correct"])
                  + rng.choice([",", "", ","])) + _o(rng.choice(AFFIRM_TAILS))
    word = rng.choice(["yes", "yeah", "yep", "ok", "sure"])
    return _o(", ".join([word] * rng.choice([2, 3])) if rng.random() < 0.5 else f"{word} {word}")


def _deny(rng: R) -> list[Segment]:
    r = rng.random()
    if r < 0.7:
        return _o(rng.choice(DENY))
    if r < 0.9:
        return _o(rng.choice(["no", "nope", "nah", "no no", "wrong"]) + ",") + _o(
            rng.choice(DENY_TAILS)
        )
    word = rng.choice(["no", "nope", "nah"])
    return _o(", ".join([word] * rng.choice([2, 3])) if rng.random() < 0.5 else f"{word} {word}")


def _unknown(rng: R) -> list[Segment]:
    r = rng.random()
    if r < 0.36:
        return _o(rng.choice(UNKNOWN))
    if r < 0.49:
        x = rng.choice([_known_object(rng), _location(rng, new=0.3), rng.choice(PUMP_NOUNS)])
        return _o(rng.choice(UNKNOWN_DOMAIN_TEMPLATES).format(x=x, adj=rng.choice(ADJECTIVES)))
    if r < 0.66:
        return _o(" ".join(rng.choice(COMMON_WORDS) for _ in range(rng.randint(1, 6))))
    if r < 0.88:  # keyboard mash, often a single "word"
        letters = "abcdefghijklmnopqrstuvwxyz"
        words = ["".join(rng.choice(letters) for _ in range(rng.randint(2, 8)))
                 for _ in range(rng.choice([1, 1, 1, 2, 3, 4]))]
        return _o(" ".join(words))
    return _o(rng.choice(UNKNOWN_NOISE))


SAMPLERS: dict[str, Callable[[R], list[Segment]]] = {
    "instruction": _instruction,
    "completion": _completion,
    "affirm": _affirm,
    "deny": _deny,
    "unknown": _unknown,
}

INTENT_WEIGHTS: dict[str, float] = {
    "instruction": 0.58, "completion": 0.13, "affirm": 0.09, "deny": 0.08, "unknown": 0.12,
}


def sample(rng: R, intent: str) -> list[Segment]:
    """One utterance of `intent` as labelled segments (undecorated)."""
    return SAMPLERS[intent](rng)


# ---------------------------------------------------------------------------
# Decoration


def _case(rng: R, segments: list[Segment]) -> list[Segment]:
    r = rng.random()
    if r < 0.68:
        return segments
    if r < 0.9:  # sentence case
        for index, (piece, label) in enumerate(segments):
            if piece:
                segments[index] = (piece[0].upper() + piece[1:], label)
                break
        return segments
    if r < 0.95:
        return [(p.upper(), lab) for p, lab in segments]
    if r < 0.98:
        return [(p.lower(), lab) for p, lab in segments]
    return [(" ".join(w.capitalize() for w in p.split(" ")), lab) for p, lab in segments]


def decorate(rng: R, segments: list[Segment], intent: str) -> list[Segment]:
    """Politeness, fillers, end punctuation and case, all outside every slot."""
    segments = list(segments)
    if intent == "instruction":
        prefixes, suffixes, p_pre, p_suf = INSTRUCTION_PREFIXES, INSTRUCTION_SUFFIXES, 0.45, 0.2
    elif intent == "completion":
        prefixes, suffixes, p_pre, p_suf = COMPLETION_PREFIXES, COMPLETION_SUFFIXES, 0.3, 0.12
    elif intent == "unknown":
        prefixes, suffixes, p_pre, p_suf = OTHER_PREFIXES, OTHER_SUFFIXES, 0.1, 0.05
    else:
        prefixes, suffixes, p_pre, p_suf = OTHER_PREFIXES, OTHER_SUFFIXES, 0.2, 0.12
    first = segments[0][0].lower() if segments else ""
    if intent == "instruction" and segments and segments[0][1] != "skill":
        prefixes = FILLER_PREFIXES  # no verb follows: "please, to the left"
    if rng.random() < p_pre and not first.startswith(("let", "i ", "i'", "would", "you")):
        prefix = rng.choice(prefixes)
        if prefix == "first of":
            prefix = "first of all,"
        segments = [(prefix, None), *segments]
    if rng.random() < p_suf:
        suffix = rng.choice(suffixes)
        if suffix.startswith(","):
            segments += [(",", None), (suffix[1:].strip(), None)]
        elif suffix:
            segments.append((suffix, None))
    question = first.startswith(("would", "can", "could", "will")) or segments[0][0].lower() in {
        "could you", "can you", "would you", "will you", "would you please", "could you please",
        "can you please",
    }
    r = rng.random()
    if question and r < 0.6:
        segments.append(("?", None))
    elif r < 0.3:
        segments.append((".", None))
    elif r < 0.38:
        segments.append(("!", None))
    elif r < 0.41:
        segments.append(("...", None))
    elif r < 0.43 and intent != "instruction":
        segments.append(("?", None))
    return _case(rng, segments)
