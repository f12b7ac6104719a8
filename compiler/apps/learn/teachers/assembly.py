"""Scripted teachers for the assembly cell: NL2BT's three tasks and the SIM-card flip task.

A teacher is a plan of primitive calls that it follows while watching the
state, as a person demonstrating with the terminal teacher would:

* :class:`Do` — run the call once (and again, up to ``retries`` times, when
  it fails);
* :class:`Until` — run the call until the condition holds (the flip task:
  ``until face_up(sim_card) { Flip(sim_card) }``, flipping again after a slip).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from skillc.runtime.status import Status
from skillc.runtime.worlds.base import World


@dataclass(frozen=True, slots=True)
class Do:
    """Run ``call``; repeat it after a failure, at most ``retries`` more times."""

    call: str
    retries: int = 2


@dataclass(frozen=True, slots=True)
class Until:
    """Run ``call`` while ``cond`` (a recorded feature) is false, at most ``limit`` times."""

    cond: str
    call: str
    limit: int = 12


Item = Do | Until


def transfer(part: str, des: str) -> list[Item]:
    """NL2BT's ``transfer(part, des)`` as plan items."""
    return [Do(f"MoveTo({part})"), Do("OpenPump()"), Do(f"MoveTo({des})"), Do("ClosePump()")]


@dataclass(frozen=True)
class Task:
    """A scripted task: its plan, the world options it needs, and its goal check.

    ``episode_options(i)`` gives the world options of the i-th episode of a
    recording (over ``options``; the user's ``--option`` wins over both).
    """

    name: str
    plan: tuple[Item, ...]
    goal: str
    options: Mapping[str, Any]
    description: str
    episode_options: Callable[[int], Mapping[str, Any]] | None = None


def flip_episode_options(i: int) -> dict[str, Any]:
    """The flip teacher's episodes: both orientations, and the recovery shown twice.

    A policy can only learn to flip again after a slip, and not to flip a card
    that is already face up, if the demonstrations show it; with the card drawn
    face down half the time and slips at 30 %, a short recording often shows
    neither.  So episode 0 is face down with one slip, 1 face up, 2 face down
    with two slips, 3 face up; later episodes draw both from the seed.
    """
    fixed: dict[int, dict[str, Any]] = {
        0: {"sim_card_face_down": True, "flip_slips": 1},
        1: {"sim_card_face_down": False},
        2: {"sim_card_face_down": True, "flip_slips": 2},
        3: {"sim_card_face_down": False},
    }
    return fixed.get(i, {"sim_card_face_down": None})


TASKS: dict[str, Task] = {
    "front_camera": Task(
        "front_camera",
        tuple(transfer("front_camera", "camera_slot")),
        "front_camera",
        {},
        "NL2BT task 1: the front camera from the material box into its slot",
    ),
    "ffc": Task(
        "ffc",
        (*transfer("ffc", "platform"), *transfer("ffc", "ffc_connector")),
        "ffc",
        {},
        "NL2BT task 2: the FFC to the platform, then onto its connector",
    ),
    "sim_card": Task(
        "sim_card",
        (*transfer("sim_card", "platform"), *transfer("sim_card", "sim_slot"), Do("Move(forward)")),
        "sim_card",
        {},
        "NL2BT task 3: the SIM card to the platform, into the slot, pushed home",
    ),
    "flip": Task(
        "flip",
        (
            *transfer("sim_card", "platform"),
            Until("face_up(sim_card)", "Flip(sim_card)"),
            *transfer("sim_card", "sim_slot"),
            Do("Move(forward)"),
        ),
        "sim_card",
        {"sim_card_face_down": None},
        "task 3 with a SIM card that may arrive face down: flip it on the platform "
        "(again after a slip) before inserting it",
        flip_episode_options,
    ),
}
"""The scripted assembly teachers, by name."""


class PlanTeacher:
    """Follows a :class:`Task`'s plan, reacting to failures and to the state."""

    def __init__(self, task: Task) -> None:
        self.task = task
        self.pc = 0
        self.tries = 0

    def reset(self, world: World, seed: int) -> None:
        """Start the plan from the top."""
        self.pc = 0
        self.tries = 0

    def next_action(self, state: Mapping[str, bool], history: Sequence[tuple[str, Status]]) -> str | None:
        """The next call of the plan, or None when it is done."""
        plan = self.task.plan
        while self.pc < len(plan):
            item = plan[self.pc]
            if isinstance(item, Do):
                if self.tries == 0:
                    self.tries = 1
                    return item.call
                last = history[-1][1] if history else Status.SUCCESS
                if last is not Status.SUCCESS and self.tries <= item.retries:
                    self.tries += 1
                    return item.call
            else:
                if not state[item.cond] and self.tries < item.limit:
                    self.tries += 1
                    return item.call
            self.pc += 1
            self.tries = 0
        return None
