"""The terminal teacher: BT-Espresso's action-selection GUI, as a numbered menu.

Before every step it shows the state (the features that hold, then those
that do not), the last actions with their results, and the library's
primitives, numbered.  The person answers with

* a number — run that primitive;
* a call, e.g. ``MoveTo(sim_card)`` — run it (any call the library compiles);
* ``d`` (done) — the task is complete: record the final state, next episode;
* ``q`` (quit) — stop recording; the episode in progress is dropped;
* ``m`` — show the menu again (it is shown at the start of every episode);
* ``?`` — show this help.

Input is read line by line from any text stream, so tests feed it a script.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import IO

from skillc.runtime.status import Status
from skillc.runtime.worlds.base import World

from .recorder import Quit

HELP = (
    "answer with a number or a call to run it, `d` when the task is done, "
    "`q` to stop recording, `m` for the menu, `?` for this help"
)


class InteractiveTeacher:
    """Asks a person for every step (see the module docstring)."""

    def __init__(self, menu: Sequence[str], stdin: IO[str], stdout: IO[str], *, history: int = 5) -> None:
        self.menu = list(menu)
        self.stdin = stdin
        self.stdout = stdout
        self.history = history
        self.episode = 0
        self.seed = 0

    def say(self, text: str = "") -> None:
        """Write one line of the dialogue."""
        self.stdout.write(text + "\n")
        self.stdout.flush()

    def reset(self, world: World, seed: int) -> None:
        """Announce a new episode."""
        self.seed = seed
        self.say(f"=== episode {self.episode} (world {world.name}, seed {seed}) ===")
        self.episode += 1

    def show(self, state: Mapping[str, bool], past: Sequence[tuple[str, Status]]) -> None:
        """The state, the recent actions, and the menu at the start of an episode."""
        true = [k for k, v in state.items() if v]
        false = [k for k, v in state.items() if not v]
        self.say("state: " + (", ".join(true) if true else "(nothing holds)"))
        self.say("  not: " + (", ".join(false) if false else "-"))
        if past:
            recent = past[-self.history :]
            self.say("last:  " + ", ".join(f"{a} -> {s.value}" for a, s in recent))
        else:
            self.show_menu()

    def show_menu(self) -> None:
        """The numbered primitives, three to a line."""
        width = len(str(len(self.menu)))
        columns = 3
        for row in range(0, len(self.menu), columns):
            cells = [
                f"{i + 1:>{width}}. {self.menu[i]:<24}" for i in range(row, min(row + columns, len(self.menu)))
            ]
            self.say("  " + "".join(cells).rstrip())

    def next_action(self, state: Mapping[str, bool], history: Sequence[tuple[str, Status]]) -> str | None:
        """Read the person's choice (re-asking on bad input)."""
        self.show(state, history)
        while True:
            self.stdout.write("next> ")
            self.stdout.flush()
            line = self.stdin.readline()
            if not line:
                raise Quit("end of input")
            answer = line.strip()
            if not answer:
                continue
            if answer in ("?", "h", "help"):
                self.say(HELP)
                continue
            if answer in ("m", "menu"):
                self.show_menu()
                continue
            if answer in ("q", "quit"):
                raise Quit("quit")
            if answer in ("d", "done"):
                return None
            if answer.isdigit():
                index = int(answer)
                if 1 <= index <= len(self.menu):
                    return self.menu[index - 1]
                self.say(f"no primitive {index}: choose 1-{len(self.menu)}")
                continue
            if "(" in answer and answer.endswith(")"):
                return answer
            self.say(f"`{answer}`? {HELP}")
