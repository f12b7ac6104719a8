"""End to end: compile each example, run it with the executor in its simulated world, check success.

These are the issue's acceptance runs: every NL2BT example succeeds in the
MuJoCo assembly world for seeds 0–9, and each MetaWorld example in at least
9 of 10 seeds (MetaWorld's own ``info["success"]``).
"""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("mujoco", reason="the sim extra (mujoco) is not installed")

from click.testing import CliRunner
from skillc.compiler.api import compile_path
from skillc.compiler.apps.cli import cli
from skillc.runtime.executor import run
from skillc.runtime.loader import load_tree
from skillc.runtime.worlds import make_world

ROOT = Path(__file__).parent.parent
NL2BT = [("front_camera", "front_camera"), ("ffc", "ffc"), ("sim_card", "sim_card")]
METAWORLD = ["assembly", "bin_picking", "button_press", "drawer_open", "hammer"]

pytestmark = pytest.mark.sim


@pytest.mark.parametrize(("example", "goal"), NL2BT)
def test_nl2bt_example_succeeds_for_seeds_0_to_9(example: str, goal: str) -> None:
    result = compile_path(ROOT / "examples" / f"{example}.skill")
    assert result.xml is not None, result.render()
    for seed in range(10):
        world = make_world("assembly", seed=seed)
        try:
            outcome = run(load_tree(result.xml, world), world, max_ticks=5000)
            report = world.check_goal(goal)
        finally:
            world.close()
        assert outcome.ok, f"seed {seed}: {outcome.status} {outcome.messages}"
        assert report.success, f"seed {seed}: {report.detail}"


def test_wrong_goal_fails_the_run_command() -> None:
    runner = CliRunner()
    ok = runner.invoke(cli, ["run", str(ROOT / "examples/sim_card.skill"), "--world", "assembly", "--goal", "sim_card"])
    assert ok.exit_code == 0, ok.output
    wrong = runner.invoke(cli, ["run", str(ROOT / "examples/sim_card.skill"), "--world", "assembly", "--goal", "ffc"])
    assert wrong.exit_code == 1
    assert "FAIL" in wrong.output


@pytest.mark.parametrize("task", METAWORLD)
def test_metaworld_example_succeeds_in_9_of_10_seeds(task: str) -> None:
    pytest.importorskip("metaworld", reason="the sim extra (metaworld) is not installed")
    result = compile_path(ROOT / "examples" / "metaworld" / f"{task}.skill")
    assert result.xml is not None, result.render()
    successes = []
    for seed in range(10):
        world = make_world(f"metaworld:{task.replace('_', '-')}", seed=seed)
        try:
            outcome = run(load_tree(result.xml, world), world, max_ticks=600)
            successes.append(outcome.ok and world.check_goal(task).success)
        finally:
            world.close()
    assert sum(successes) >= 9, f"{task}: {sum(successes)}/10 ({successes})"


DEMOS = ROOT / "examples" / "demos"
LEARNED = [
    ("sim_card_learned", "assembly", "sim_card", []),
    ("flip_learned", "assembly", "sim_card", ["--option", "sim_card_face_down=true"]),
    ("drawer_open_learned", "metaworld:drawer-open", "drawer-open", []),
]


@pytest.mark.parametrize(("learned", "world", "goal", "extra"), LEARNED, ids=[c[0] for c in LEARNED])
@pytest.mark.parametrize("level", ["-O0", "-O2"])
def test_skillc_run_runs_a_learned_policy_as_a_whole_episode(
    learned: str, world: str, goal: str, extra: list[str], level: str
) -> None:
    if world.startswith("metaworld"):
        pytest.importorskip("metaworld", reason="the sim extra (metaworld) is not installed")
    if level == "-O2":
        pytest.importorskip("pyeda", reason="-O2 needs pyeda")
    args = ["run", str(DEMOS / f"{learned}.skill"), "--world", world, "--goal", goal,
            "--seed", "6", level, *extra]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 0, result.output
    assert "note: running learned_episode" in result.stderr
    assert f"goal {goal}: PASS" in result.stdout


def test_skillc_run_main_runs_one_decision_of_a_learned_policy() -> None:
    args = ["run", str(DEMOS / "sim_card_learned.skill"), "--world", "assembly",
            "--goal", "sim_card", "--main", "learned"]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 1  # one decision (MoveTo) is not the whole task
    assert "result: SUCCESS" in result.stdout and "goal sim_card: FAIL" in result.stdout
    assert "learned_episode" not in result.stderr


def test_skillc_run_passes_world_options_and_rejects_unknown_ones() -> None:
    flip = str(DEMOS / "flip_learned.skill")
    unknown = CliRunner().invoke(cli, ["run", flip, "--world", "assembly", "--option", "colour=red"])
    assert unknown.exit_code == 1
    assert "unknown option(s) colour" in unknown.stderr and "Traceback" not in unknown.output
    face_up = CliRunner().invoke(cli, ["run", str(ROOT / "examples/sim_card.skill"), "--world", "assembly",
                                       "--goal", "sim_card", "--option", "sim_card_face_down=true"])
    assert face_up.exit_code == 1  # the hand-written task does not flip the card
