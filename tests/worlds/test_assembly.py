"""The MuJoCo assembly world, driven leaf by leaf (no executor needed).

A small harness plays the executor's part: it runs a leaf to completion
(``on_start``, then ``on_running`` while RUNNING, one ``advance()`` between
ticks) and emulates NL2BT's primitive shape from ``stdlib_skills/assembly.skill``:
``Sequence[requires, Fallback[skip when, action]]``.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("mujoco", reason="the assembly world needs the sim extra (mujoco)")

from skillc.runtime.status import Status
from skillc.runtime.worlds.assembly import MOVE_TOL, OBJECTS, AssemblyWorld
from skillc.runtime.worlds.base import LeafSpec, WorldError

pytestmark = pytest.mark.sim

SEEDS = range(10)

PORTS: dict[str, dict[str, str]] = {
    "exists": {"target": "std::string"},
    "at": {"target": "std::string"},
    "pump_ready": {},
    "pump_open": {},
    "face_up": {"part": "std::string"},
    "move_to": {"target": "std::string"},
    "move": {"direction": "Direction", "distance": "double"},
    "open_pump": {},
    "close_pump": {},
    "flip": {"part": "std::string"},
}
KINDS = {"exists": "Condition", "at": "Condition", "pump_ready": "Condition"}
KINDS |= {"pump_open": "Condition", "face_up": "Condition"}


def spec(leaf_id: str) -> LeafSpec:
    """The LeafSpec a tree declaring assembly.skill's leaves would give."""
    return LeafSpec(leaf_id, KINDS.get(leaf_id, "Action"), PORTS[leaf_id], f"test/{leaf_id}")


def run(world: AssemblyWorld, leaf_id: str, max_ticks: int = 1000, **inputs: Any) -> Status:
    """Tick one fresh leaf instance to completion, advancing the world between ticks."""
    leaf = world.make_leaf(spec(leaf_id))
    status = leaf.on_start(inputs)
    ticks = 0
    while status is Status.RUNNING:
        world.advance()
        ticks += 1
        assert ticks <= max_ticks, f"{leaf_id}{inputs} still RUNNING after {max_ticks} ticks"
        status = leaf.on_running(inputs)
    return status


def holds(world: AssemblyWorld, leaf_id: str, **inputs: Any) -> bool:
    """Evaluate a condition leaf."""
    status = run(world, leaf_id, **inputs)
    assert status in (Status.SUCCESS, Status.FAILURE)
    return status is Status.SUCCESS


def primitive(
    world: AssemblyWorld,
    requires: tuple[str, Mapping[str, Any]] | None,
    skip_when: tuple[str, Mapping[str, Any], bool] | None,
    action: tuple[str, Mapping[str, Any]],
) -> Status:
    """Sequence[requires, Fallback[skip when, action]]; ``skip_when[2]`` negates the condition."""
    if requires is not None and not holds(world, requires[0], **requires[1]):
        return Status.FAILURE
    if skip_when is not None and holds(world, skip_when[0], **skip_when[1]) != skip_when[2]:
        return Status.SUCCESS
    return run(world, action[0], **action[1])


def MoveTo(world: AssemblyWorld, des: str) -> Status:
    return primitive(
        world,
        ("exists", {"target": des}),
        ("at", {"target": des}, False),
        ("move_to", {"target": des}),
    )


def OpenPump(world: AssemblyWorld) -> Status:
    return primitive(world, ("pump_ready", {}), ("pump_open", {}, False), ("open_pump", {}))


def ClosePump(world: AssemblyWorld) -> Status:
    return primitive(world, ("pump_ready", {}), ("pump_open", {}, True), ("close_pump", {}))


def Move(world: AssemblyWorld, direction: str, distance: float = 0.02) -> Status:
    return run(world, "move", direction=direction, distance=distance)


def sequence(*steps: Callable[[], Status]) -> Status:
    for step in steps:
        status = step()
        if status is not Status.SUCCESS:
            return status
    return Status.SUCCESS


def transfer(world: AssemblyWorld, part: str, des: str) -> Status:
    """examples/sim_card.skill's transfer: MoveTo(part); OpenPump(); MoveTo(des); ClosePump()."""
    return sequence(
        lambda: MoveTo(world, part),
        lambda: OpenPump(world),
        lambda: MoveTo(world, des),
        lambda: ClosePump(world),
    )


TASKS: dict[str, Callable[[AssemblyWorld], Status]] = {
    "front_camera": lambda w: transfer(w, "front_camera", "camera_slot"),
    "ffc": lambda w: sequence(
        lambda: transfer(w, "ffc", "platform"), lambda: transfer(w, "ffc", "ffc_connector")
    ),
    "sim_card": lambda w: sequence(
        lambda: transfer(w, "sim_card", "platform"),
        lambda: transfer(w, "sim_card", "sim_slot"),
        lambda: Move(w, "forward"),
    ),
}


# --------------------------------------------------------------------------- NL2BT tasks 1-3
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("goal", list(TASKS))
def test_nl2bt_task_succeeds(goal: str, seed: int) -> None:
    world = AssemblyWorld(seed)
    assert not world.check_goal(goal).success
    assert TASKS[goal](world) is Status.SUCCESS
    report = world.check_goal(goal)
    assert report.success, report.detail
    assert report.goal == goal
    world.close()


def test_all_three_tasks_in_one_cell() -> None:
    world = AssemblyWorld(3)
    for goal in TASKS:
        assert TASKS[goal](world) is Status.SUCCESS
    for goal in TASKS:
        assert world.check_goal(goal).success, world.check_goal(goal).detail


def test_sim_card_is_pushed_home_by_the_board() -> None:
    world = AssemblyWorld(0)
    assert transfer(world, "sim_card", "platform") is Status.SUCCESS
    assert transfer(world, "sim_card", "sim_slot") is Status.SUCCESS
    before, _ = world.part_pose("sim_card")
    report = world.check_goal("sim_card")
    assert not report.success and "off by" in report.detail  # released at the slot mouth
    assert Move(world, "forward") is Status.SUCCESS
    after, _ = world.part_pose("sim_card")
    assert 0.018 < after[0] - before[0] < 0.0195  # pushed ~19 mm along +x by the board
    assert abs(after[1] - before[1]) < 5e-4
    assert world.check_goal("sim_card").success


# --------------------------------------------------------------------------- physics, not teleports
def test_releasing_the_pump_mid_air_drops_the_part() -> None:
    world = AssemblyWorld(1)
    rest, _ = world.part_pose("front_camera")
    assert MoveTo(world, "front_camera") is Status.SUCCESS
    assert OpenPump(world) is Status.SUCCESS
    assert world.held == "front_camera"
    assert holds(world, "at", target="front_camera")  # a held part: the cup is at it
    assert run(world, "move_to", target="front_camera") is Status.SUCCESS
    assert Move(world, "up", 0.03) is Status.SUCCESS
    lifted, _ = world.part_pose("front_camera")
    assert lifted[2] == pytest.approx(rest[2] + 0.03, abs=1e-3)

    leaf = world.make_leaf(spec("close_pump"))
    status = leaf.on_start({})
    heights = [lifted[2]]
    while status is Status.RUNNING:
        world.advance()
        heights.append(float(world.part_pose("front_camera")[0][2]))
        status = leaf.on_running({})
    assert status is Status.SUCCESS
    assert world.held is None and not holds(world, "pump_open")
    landed = heights[-1]
    assert landed == pytest.approx(rest[2], abs=2e-4)  # back on the tray floor
    # it fell through intermediate heights over several ticks (free fall: ~80 ms for 3 cm)
    falling = [h for h in heights if landed + 0.001 < h < lifted[2] - 0.001]
    assert len(falling) >= 2
    assert falling == sorted(falling, reverse=True)


def test_suction_needs_contact() -> None:
    world = AssemblyWorld(2)
    start, _ = world.part_pose("sim_card")
    assert MoveTo(world, "sim_card") is Status.SUCCESS
    assert Move(world, "up", 0.005) is Status.SUCCESS
    assert OpenPump(world) is Status.SUCCESS
    assert holds(world, "pump_open")
    assert world.held is None
    assert Move(world, "up", 0.02) is Status.SUCCESS
    now, _ = world.part_pose("sim_card")
    assert np.allclose(now, start, atol=1e-4)
    assert ClosePump(world) is Status.SUCCESS
    assert ClosePump(world) is Status.SUCCESS  # skipped: already closed


def test_open_pump_first_then_move_to_part_catches_it() -> None:
    world = AssemblyWorld(4)
    assert OpenPump(world) is Status.SUCCESS
    assert OpenPump(world) is Status.SUCCESS  # skipped: already open
    assert MoveTo(world, "ffc") is Status.SUCCESS
    assert world.held == "ffc"


# --------------------------------------------------------------------------- failures and halting
def test_unknown_absent_and_unreachable_targets_fail() -> None:
    world = AssemblyWorld(0, missing=("ffc",))
    assert not holds(world, "exists", target="nowhere")
    assert run(world, "move_to", target="nowhere") is Status.FAILURE
    assert not holds(world, "exists", target="ffc")
    assert MoveTo(world, "ffc") is Status.FAILURE
    assert run(world, "move_to", target="ffc") is Status.FAILURE
    for loc in ("material_box", "platform", "phone", "camera_slot", "ffc_connector", "sim_slot"):
        assert holds(world, "exists", target=loc)
    # on the table, but beyond the gantry's x travel
    world.place_part("sim_card", (0.33, 0.0, 0.00075))
    assert holds(world, "exists", target="sim_card")
    assert run(world, "move_to", target="sim_card") is Status.FAILURE
    assert Move(world, "up", 0.5) is Status.FAILURE
    assert Move(world, "sideways") is Status.FAILURE
    assert "outside the gantry's workspace" in " ".join(msg for _, msg in world.events)


def test_halting_a_move_stops_the_gantry() -> None:
    world = AssemblyWorld(0)
    leaf = world.make_leaf(spec("move_to"))
    inputs = {"target": "platform"}
    assert leaf.on_start(inputs) is Status.RUNNING
    for _ in range(25):
        world.advance()
        assert leaf.on_running(inputs) is Status.RUNNING
    moving = world.cup_pose()
    leaf.on_halted()
    for _ in range(30):
        world.advance()
    stopped = world.cup_pose()
    assert np.linalg.norm(stopped[:3] - moving[:3]) < 0.004
    for _ in range(30):
        world.advance()
    assert np.allclose(world.cup_pose(), stopped, atol=1e-5)  # holds position
    assert not holds(world, "at", target="platform")


def test_a_later_motion_takes_over() -> None:
    world = AssemblyWorld(0)
    first, second = world.make_leaf(spec("move_to")), world.make_leaf(spec("move"))
    assert first.on_start({"target": "phone"}) is Status.RUNNING
    world.advance()
    assert second.on_start({"direction": "up", "distance": 0.01}) is Status.RUNNING
    world.advance()
    assert first.on_running({"target": "phone"}) is Status.FAILURE


def test_pump_fault() -> None:
    world = AssemblyWorld(0, pump_ready=False)
    assert not holds(world, "pump_ready")
    assert MoveTo(world, "sim_card") is Status.SUCCESS
    assert OpenPump(world) is Status.FAILURE
    assert world.held is None


# --------------------------------------------------------------------------- seeds
def test_seeds_randomise_the_layout_deterministically() -> None:
    def layout(seed: int) -> np.ndarray:
        world = AssemblyWorld(seed)
        return np.array([[*world.part_pose(p)[0], world.part_pose(p)[1]] for p in OBJECTS])

    a, b = layout(5), layout(5)
    assert np.array_equal(a, b)
    layouts = [layout(s) for s in range(4)]
    for i in range(4):
        for j in range(i):
            assert np.abs(layouts[i][:, :2] - layouts[j][:, :2]).max() > 1e-3
    for row in layouts:
        for x, y, _, _ in row:
            assert abs(x + 0.14) < 0.045 and abs(y - 0.08) < 0.065  # inside the material box


def test_same_seed_same_run() -> None:
    def final(seed: int) -> np.ndarray:
        world = AssemblyWorld(seed)
        TASKS["sim_card"](world)
        return np.array(world.data.qpos)

    assert np.array_equal(final(7), final(7))


# --------------------------------------------------------------------------- World API
def test_world_api() -> None:
    world = AssemblyWorld()
    assert world.name == "assembly"
    assert world.tick_period == pytest.approx(0.02)
    assert {"exists", "at", "pump_ready", "pump_open", "move_to", "move"} <= world.leaf_ids()
    assert {"open_pump", "close_pump", "face_up", "flip"} <= world.leaf_ids()
    assert world.sim_time() == 0.0
    for _ in range(5):
        world.advance()
    assert world.sim_time() == pytest.approx(0.1)
    with pytest.raises(WorldError, match="no leaf"):
        world.make_leaf(LeafSpec("grasp", "Action", {}, "x"))
    with pytest.raises(WorldError, match="lacks port"):
        world.make_leaf(LeafSpec("move_to", "Action", {"des": "std::string"}, "x"))
    with pytest.raises(WorldError, match="no goal"):
        world.check_goal("battery")
    with pytest.raises(WorldError, match="unknown option"):
        AssemblyWorld(0, colour="red")
    # move's distance defaults to 0.02 and Direction may come as its index
    start = world.cup_pose()
    assert run(world, "move", direction=0) is Status.SUCCESS  # up
    assert world.cup_pose()[2] - start[2] == pytest.approx(0.02, abs=MOVE_TOL)
    world.close()


# --------------------------------------------------------------------------- extra: face-down SIM card
def flip_task(world: AssemblyWorld, max_flips: int = 8) -> tuple[Status, list[Status]]:
    """transfer to the platform; until face_up(sim_card) max N { flip(sim_card) }; insert; push."""
    flips: list[Status] = []
    status = transfer(world, "sim_card", "platform")
    if status is not Status.SUCCESS:
        return status, flips
    while not holds(world, "face_up", part="sim_card"):
        if len(flips) == max_flips:
            return Status.FAILURE, flips
        flips.append(run(world, "flip", part="sim_card"))
    status = sequence(
        lambda: transfer(world, "sim_card", "sim_slot"), lambda: Move(world, "forward")
    )
    return status, flips


def test_face_down_sim_card_needs_flipping() -> None:
    world = AssemblyWorld(0, sim_card_face_down=True)
    assert not holds(world, "face_up", part="sim_card")
    assert TASKS["sim_card"](world) is Status.SUCCESS
    report = world.check_goal("sim_card")
    assert not report.success and "face down" in report.detail


@pytest.mark.parametrize("seed", range(4))
def test_flip_recovery_loop(seed: int) -> None:
    world = AssemblyWorld(seed, sim_card_face_down=True)
    status, flips = flip_task(world)
    assert status is Status.SUCCESS
    assert flips[-1] is Status.SUCCESS
    report = world.check_goal("sim_card")
    assert report.success, report.detail


def test_flips_fail_sometimes_by_seed() -> None:
    outcomes = []
    for seed in range(10):
        _, flips = flip_task(AssemblyWorld(seed, sim_card_face_down=True))
        outcomes.append(flips)
    assert any(Status.FAILURE in f for f in outcomes)  # the loop is needed
    assert all(f[-1] is Status.SUCCESS for f in outcomes)
    _, again = flip_task(AssemblyWorld(0, sim_card_face_down=True))
    assert again == outcomes[0]


def test_flip_slips_forces_the_first_attempts_to_slip() -> None:
    _, free = flip_task(AssemblyWorld(1, sim_card_face_down=True, flip_failure_rate=0.0))
    assert free == [Status.SUCCESS]
    _, forced = flip_task(AssemblyWorld(1, sim_card_face_down=True, flip_failure_rate=0.0, flip_slips=2))
    assert forced == [Status.FAILURE, Status.FAILURE, Status.SUCCESS]


def test_flip_requires_the_part_on_the_platform() -> None:
    world = AssemblyWorld(0, sim_card_face_down=True)
    assert run(world, "flip", part="sim_card") is Status.FAILURE  # still in the material box
    assert run(world, "flip", part="battery") is Status.FAILURE


def test_face_down_option_is_seeded() -> None:
    drawn = {AssemblyWorld(s, sim_card_face_down=None).sim_card_face_down for s in range(12)}
    assert drawn == {True, False}
    assert not AssemblyWorld(0).sim_card_face_down


# --------------------------------------------------------------------------- optional recording
def test_recording_writes_png_frames_or_says_why_not(tmp_path: Path) -> None:
    script = (
        "from skillc.runtime.worlds.assembly import AssemblyWorld\n"
        f"w = AssemblyWorld(0, record_path={str(tmp_path)!r}, record_every=1, record_size=(96, 64))\n"
        "for _ in range(2):\n"
        "    w.advance()\n"
        "w.close()\n"
    )
    env = dict(os.environ, MUJOCO_GL="egl")
    done = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=120
    )
    if "recording skipped" in done.stderr or done.returncode != 0:
        pytest.skip(f"no offscreen GL here: {done.stderr.strip().splitlines()[-1:]}")
    frames = sorted(tmp_path.glob("frame_*.png"))
    assert len(frames) == 3  # the first frame, then one per tick
    assert frames[0].read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
