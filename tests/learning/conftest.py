"""Helpers for the learning tests: synthetic demonstrations written as JSON Lines."""

from __future__ import annotations

import json
import random
from collections.abc import Sequence
from pathlib import Path

import pytest

pytest.importorskip("sklearn")
pytest.importorskip("pyeda")

ROOT = Path(__file__).resolve().parent.parent.parent
DEMOS = ROOT / "examples" / "demos"


def demo_text(
    episodes: Sequence[Sequence[tuple[dict[str, object], str | None]]], **extra: object
) -> str:
    """JSON Lines for episodes of (state, action) steps."""
    lines = []
    for e, episode in enumerate(episodes):
        for state, action in episode:
            lines.append(json.dumps({"episode": e, "state": state, "action": action, **extra}))
    return "\n".join(lines) + "\n"


def random_demos(
    rng: random.Random, n_features: int, n_actions: int, n_steps: int, n_episodes: int = 2,
    final: bool = True,
) -> str:
    """Random boolean states with random actions among ``a0()`` … (and final states)."""
    episodes = []
    for _ in range(n_episodes):
        steps: list[tuple[dict[str, object], str | None]] = []
        for _ in range(n_steps):
            state = {f"f{i}()": rng.random() < 0.5 for i in range(n_features)}
            steps.append((state, f"a{rng.randrange(n_actions)}()"))
        if final:
            steps.append(({f"f{i}()": rng.random() < 0.5 for i in range(n_features)}, None))
        episodes.append(steps)
    return demo_text(episodes)


def write(tmp_path: Path, text: str, name: str = "demos.jsonl") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path
