"""MetaWorld's own scripted policies as teachers, segmented into our primitive skills.

``metaworld.policies`` holds a hand-written controller per task; its
``get_action(obs)`` is piecewise: a chain of tests on the observation picks
one *phase* (move above the handle, drop down, pull), and each phase is a
P-controller towards a target.  A :class:`Segmenter` re-evaluates those
tests (the same expressions as the policy's source) on every observation to
label the step with its phase.  The recorder runs the policy in the world
(:class:`~skillc.runtime.worlds.metaworld.MetaWorldWorld`, so the episode is
the one our leaves would see), and every maximal run of one phase becomes
one demonstration step: the state at the run's first step and the primitive
of ``stdlib_skills/metaworld.skill`` that does what the phase does.  The
features are the policy's own tests written as our conditions (for instance
``norm(hand.xy - handle.xy) <= 0.06`` is ``near(handle, tol=0.06, axes=xy)``),
plus ``solved()``.  The episode ends at the first step where MetaWorld
reports success (the final state, ``"action": null``); an episode that does
not get there within the world's 500 steps is dropped.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from skillc.runtime.worlds.base import World

from .recorder import EpisodeRecord, Library, StateProbe


@dataclass(frozen=True)
class Segmenter:
    """How one MetaWorld policy's phases map to our primitives."""

    task: str
    policy: str
    """The class in ``metaworld.policies``."""
    phase: Callable[[Any], str]
    """Observation → phase name (the policy's own tests)."""
    calls: Mapping[str, str]
    """Phase → the primitive call that does what the phase does."""
    features: tuple[str, ...]
    """The policy's tests as our condition calls (the demonstration's state)."""


def _drawer_open_phase(obs: Any) -> str:
    # SawyerDrawerOpenV3Policy.get_action: pos_drwr = obs[4:7] + (0, 0, -0.02)
    import numpy as np

    hand = obs[:3]
    drawer = obs[4:7] + np.array([0.0, 0.0, -0.02])
    if np.linalg.norm(hand[:2] - drawer[:2]) > 0.06:
        return "above"  # to_pos = pos_drwr + (0, 0, 0.3): the handle + (0, 0, 0.28)
    if abs(hand[2] - drawer[2]) > 0.04:
        return "down"  # to_pos = pos_drwr: the handle + (0, 0, -0.02)
    return "pull"  # to_pos = pos_drwr + (0, -0.06, 0): drag the handle towards the robot


def _button_press_phase(obs: Any) -> str:
    # SawyerButtonPressV3Policy._desired_pos: pos_button = obs[4:7] + (0, 0, -0.07)
    import numpy as np

    hand = obs[:3]
    button = obs[4:7] + np.array([0.0, 0.0, -0.07])
    aligned = np.all(np.isclose(np.array([hand[0], hand[2]]), np.array([button[0], button[2]]), atol=0.02))
    return "push" if aligned else "align"


SEGMENTERS: dict[str, Segmenter] = {
    "drawer-open": Segmenter(
        "drawer-open",
        "SawyerDrawerOpenV3Policy",
        _drawer_open_phase,
        {
            "above": "Reach(handle, dz=0.28)",
            "down": "Reach(handle, dz=-0.02)",
            # the policy pulls the hand 6 cm behind the handle until the episode ends;
            # our primitive drags the handle to the goal (the drawer open) along y
            "pull": "Pull(handle, goal, axes=y, tol=0.01)",
        },
        (
            "near(handle, tol=0.06, axes=xy)",
            "near(handle, dz=-0.02, tol=0.04, axes=z)",
            "solved()",
        ),
    ),
    "button-press": Segmenter(
        "button-press",
        "SawyerButtonPressV3Policy",
        _button_press_phase,
        {
            # line the hand up with the button in x and z (the policy also backs off in y)
            "align": "Reach(button, dz=-0.07, axes=xz)",
            # push the button to its pressed position (MetaWorld: within 2 cm counts)
            "push": "Push(button, goal, axes=y, tol=0.015)",
        },
        (
            # isclose(atol=0.02) on x and z: inside the square, so within its circumradius
            "near(button, dz=-0.07, tol=0.03, axes=xz)",
            "solved()",
        ),
    ),
}
"""The MetaWorld tasks with a segmented scripted teacher."""


def make_policy(segmenter: Segmenter) -> Any:
    """A fresh instance of the task's scripted policy."""
    import metaworld.policies as policies

    return getattr(policies, segmenter.policy)()


def record_policy_episode(
    world: World,
    segmenter: Segmenter,
    library: Library,
    *,
    episode: int,
    seed: int,
    meta: Mapping[str, Any],
) -> EpisodeRecord:
    """Run the scripted policy in ``world`` and segment it (see the module docstring)."""
    probe = StateProbe(world, [library.ground(f) for f in segmenter.features])
    policy = make_policy(segmenter)
    record = EpisodeRecord(episode, seed)
    mw: Any = world
    current: str | None = None
    step = 0
    while not mw.episode_over:
        if mw.success():
            break
        obs = mw.obs
        phase = segmenter.phase(obs)
        if phase != current:
            line: dict[str, Any] = {
                "episode": episode,
                "step": step,
                "state": probe.state(),
                "action": segmenter.calls[phase],
            }
            line.update(meta)
            line["seed"] = seed
            line["env_step"] = mw.steps
            record.lines.append(line)
            step += 1
            current = phase
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "Constant(s) may be too high" (the policies' own p gains)
            action = policy.get_action(obs)
        mw.set_motion(action[:3])
        mw.grip = float(action[3])
        world.advance()
    record.goal = bool(mw.success())
    record.detail = world.check_goal(segmenter.task).detail
    if record.goal:
        final: dict[str, Any] = {"episode": episode, "step": step, "state": probe.state(), "action": None}
        final.update(meta)
        final["seed"] = seed
        final["env_step"] = mw.steps
        record.lines.append(final)
    return record
