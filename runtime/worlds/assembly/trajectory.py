"""Motion profiles of the gantry: angle wrapping, min-jerk segments, joint-space paths.

Pure numpy (no MuJoCo): the controller in :mod:`.gantry` samples a
:class:`Trajectory` for its set points; the flipper reuses :func:`min_jerk`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from .constants import AMAX, VMAX


def wrap(angle: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def min_jerk(tau: float) -> tuple[float, float]:
    """Position and velocity factor (per unit duration) of a min-jerk profile at tau in [0, 1]."""
    t2 = tau * tau
    s = t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2)
    ds = 30.0 * t2 * (1.0 - tau) * (1.0 - tau)
    return s, ds


class Trajectory:
    """A joint-space path through waypoints, min-jerk on each segment.

    Every segment starts and ends at rest, so the path is a polyline in joint
    space (a polyline in Cartesian space: the robot is a gantry).
    """

    __slots__ = ("_k", "duration", "end", "segments")

    def __init__(self, start: np.ndarray, waypoints: Iterable[np.ndarray]) -> None:
        self.segments: list[tuple[np.ndarray, np.ndarray, float, float]] = []
        q = np.array(start, dtype=float)
        t0 = 0.0
        for w in waypoints:
            dq = np.asarray(w, dtype=float) - q
            adq = np.abs(dq)
            if float(adq.max()) < 1e-9:
                continue
            duration = max(
                float(np.max(1.875 * adq / VMAX)),
                float(np.max(np.sqrt(5.7735 * adq / AMAX))),
                0.04,
            )
            self.segments.append((q, dq, t0, duration))
            q = q + dq
            t0 += duration
        self.end = q
        self.duration = t0
        self._k = 0

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Set-point position and velocity at time ``t`` (s) since the start."""
        segs = self.segments
        while self._k < len(segs) and t >= segs[self._k][2] + segs[self._k][3]:
            self._k += 1
        if self._k >= len(segs):
            return self.end, np.zeros(4)
        q0, dq, t0, duration = segs[self._k]
        s, ds = min_jerk(max(0.0, t - t0) / duration)
        return q0 + s * dq, (ds / duration) * dq
