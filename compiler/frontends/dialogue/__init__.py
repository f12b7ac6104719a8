"""Teaching by dialogue (NL2BT processing stage II and BT-Generation).

An utterance goes through the NLU (stage I, :mod:`skillc.compiler.frontends.nlu`),
then :mod:`.stage2` (look the skill up: Learn / Call / Confirm Synonym /
Completion / Answer / UNK), then :mod:`.generation` (NL2BT Algorithm 1 with a
stack, producing IR skills with parameters), and every instruction runs at
once in the world (:mod:`.execution`).  :mod:`.library` keeps what was
taught as `.skill` source and BehaviorTree.CPP XML; :mod:`.session` ties the
parts together and :mod:`.cli` is ``skillc teach``.  See ``docs/teaching.md``.
"""

from __future__ import annotations

from .execution import GOAL_SEATS, Executor, GoalResult, StepResult, call_symbols
from .generation import BTGeneration, Frame, generalise
from .language import Language, Replies, get_language
from .library import SOURCE_NAME, XML_NAME, LibraryError, SaveReport, SkillLibrary
from .session import TaskOutcome, TeachingSession, Turn, UtteranceParser
from .stage2 import Act, Context, Decision, Instruction, PendingSynonym, bind, decide

__all__ = [
    "GOAL_SEATS",
    "SOURCE_NAME",
    "XML_NAME",
    "Act",
    "BTGeneration",
    "Context",
    "Decision",
    "Executor",
    "Frame",
    "GoalResult",
    "Instruction",
    "Language",
    "LibraryError",
    "PendingSynonym",
    "Replies",
    "SaveReport",
    "SkillLibrary",
    "StepResult",
    "TaskOutcome",
    "TeachingSession",
    "Turn",
    "UtteranceParser",
    "bind",
    "call_symbols",
    "decide",
    "generalise",
    "get_language",
]
