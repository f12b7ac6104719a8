"""Node statuses, as BehaviorTree.CPP names them: the runtime's own vocabulary.

Worlds return them from their leaves, but they belong to the runtime, not to
the world contract: the executor, the node library and every world import them
from here.
"""

from __future__ import annotations

import enum


class Status(enum.Enum):
    """A node's status, as BehaviorTree.CPP names them."""

    IDLE = "IDLE"
    """Not ticked since it was last reset or halted."""
    RUNNING = "RUNNING"
    """Still working: tick it again."""
    SUCCESS = "SUCCESS"
    """Finished and achieved its goal."""
    FAILURE = "FAILURE"
    """Finished without achieving its goal."""
    SKIPPED = "SKIPPED"
    """Not executed (a pre-condition skipped it)."""

