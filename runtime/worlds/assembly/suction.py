"""The vacuum pump and the suction cup: the cup holds what it touches while the vacuum holds.

Holding is a weld constraint switched on at run time, at the relative pose of
cup and part at that moment; venting switches it off and the part falls.
"""

from __future__ import annotations

from .constants import (
    PUMP_FALL,
    PUMP_RISE,
    SUCTION_REACH,
    SUCTION_TILT,
    TICK_PERIOD,
    VAC_HOLD,
    VAC_RELEASE,
)
from .flipper import FlipJob
from .scene import Scene, set_weld_to_current


class Suction(Scene):
    """The pump's valve, the vacuum level and what the cup holds (a mixin of the cell)."""

    _pump_on: bool
    """The valve as commanded."""
    _vacuum: float
    """Vacuum level, 0 (vented) .. 1 (full)."""
    _pump_ready: bool
    """False simulates a pump fault."""
    _flip: FlipJob | None

    def set_pump(self, on: bool) -> None:
        """Command the vacuum pump's valve."""
        self._pump_on = on

    def pump_ready(self) -> bool:
        """The pump is powered and has no fault."""
        return self._pump_ready

    def pump_open(self) -> bool:
        """The pump is on and the vacuum is established."""
        return self._pump_on and self._vacuum >= VAC_HOLD

    def _update_pump(self) -> None:
        if self._pump_on and self._pump_ready:
            self._vacuum = min(1.0, self._vacuum + TICK_PERIOD / PUMP_RISE + 1e-9)
        else:
            self._vacuum = max(0.0, self._vacuum - TICK_PERIOD / PUMP_FALL - 1e-9)
        if self.held is None and self._vacuum >= VAC_HOLD:
            part = self._part_under_cup()
            if part is not None:
                self._grab(part)
        elif self.held is not None and self._vacuum < VAC_RELEASE:
            self._release()

    def _part_under_cup(self) -> str | None:
        """The part whose top face the cup touches (within SUCTION_REACH), if any."""
        q = self._q()
        best: tuple[float, str] | None = None
        for name, part in self.parts.items():
            if name in self._missing or (self._flip is not None and self._flip.part == name):
                continue
            pos, _, up = self._part_pose(name)
            if abs(up) < SUCTION_TILT:
                continue
            r = self.data.xmat[part.body].reshape(3, 3)
            local = r.T @ (q[:3] - pos)  # the cup face centre in the part's frame
            if abs(local[0]) > part.half[0] or abs(local[1]) > part.half[1]:
                continue
            gap = q[2] - (pos[2] + self._vertical_half(name))
            if -SUCTION_REACH <= gap <= SUCTION_REACH and (best is None or abs(gap) < best[0]):
                best = (abs(gap), name)
        return None if best is None else best[1]

    def _grab(self, name: str) -> None:
        """Switch the suction weld on at the present relative pose of cup and part."""
        m, d = self.model, self.data
        part = self.parts[name]
        set_weld_to_current(m, d, part.grip_eq, self._tool, part.body)
        d.eq_active[part.grip_eq] = 1
        self.held = name
        self.events.append((self.sim_time(), f"suction holds {name}"))

    def _release(self) -> None:
        if self.held is None:
            return
        self.data.eq_active[self.parts[self.held].grip_eq] = 0
        self.events.append((self.sim_time(), f"suction releases {self.held}"))
        self.held = None
