"""Teaching by dialogue (``skillc teach``): the application around the dialogue front end.

:mod:`skillc.compiler.frontends.dialogue` turns utterances into IR; this
package drives a robot with it.  Every instruction runs at once in the world
(:mod:`.execution`); :mod:`.library` keeps what was taught as `.skill` source
and BehaviorTree.CPP XML; :mod:`.session` ties NLU, stage II, BT-Generation,
execution and library together; :mod:`.liveview` serves the running tree to
a browser and :mod:`.cli` is ``skillc teach``.  See ``docs/teaching.md``.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .execution import GOAL_SEATS, Executor, GoalResult, StepResult, call_symbols
    from .library import SOURCE_NAME, XML_NAME, LibraryError, SaveReport, SkillLibrary
    from .session import TaskOutcome, TeachingSession, Turn, UtteranceParser

_HOMES = {
    **dict.fromkeys(("GOAL_SEATS", "Executor", "GoalResult", "StepResult", "call_symbols"),
                    ".execution"),
    **dict.fromkeys(("SOURCE_NAME", "XML_NAME", "LibraryError", "SaveReport", "SkillLibrary"),
                    ".library"),
    **dict.fromkeys(("TaskOutcome", "TeachingSession", "Turn", "UtteranceParser"), ".session"),
}
"""Where each public name lives: imported on first use, so that ``skillc teach --help`` and
``skillc --help`` do not load the compiler and the dialogue front end."""


def __getattr__(name: str) -> Any:
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(home, __name__), name)
    globals()[name] = value
    return value

__all__ = [
    "GOAL_SEATS",
    "SOURCE_NAME",
    "XML_NAME",
    "Executor",
    "GoalResult",
    "LibraryError",
    "SaveReport",
    "SkillLibrary",
    "StepResult",
    "TaskOutcome",
    "TeachingSession",
    "Turn",
    "UtteranceParser",
    "call_symbols",
]
