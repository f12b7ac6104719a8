"""The executor's share of wall time in simulated runs (issue 3 target: under 5% in the assembly world).

Usage: python benchmarks/bench_world_share.py [--seeds 10]

Runs each NL2BT example (compiled on the fly) in the MuJoCo assembly world, and
two MetaWorld examples, charging ``world.advance()`` (physics) and the leaves'
own callbacks (the world's controllers and sensors) to the world, and the rest
of each tick (ticking the tree: controls, decorators, ports, blackboard) to the
executor.
Prints ticks, wall time, ticks per second, and the executor's share.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from skillc.compiler.api import compile_path
from skillc.runtime.executor import run
from skillc.runtime.loader import load_tree
from skillc.runtime.worlds import make_world

ROOT = Path(__file__).resolve().parent.parent
CASES = [
    ("examples/front_camera.skill", "assembly", "front_camera"),
    ("examples/ffc.skill", "assembly", "ffc"),
    ("examples/sim_card.skill", "assembly", "sim_card"),
    ("examples/metaworld/drawer_open.skill", "metaworld:drawer-open", "drawer-open"),
    ("examples/metaworld/button_press.skill", "metaworld:button-press", "button-press"),
]


class _WorldClock:
    """Accumulates the seconds a world spends in advance() and in its leaves' code."""

    def __init__(self, world: Any) -> None:
        self.seconds = 0.0
        inner_advance, inner_make_leaf = world.advance, world.make_leaf

        def advance() -> None:
            t0 = time.perf_counter()
            inner_advance()
            self.seconds += time.perf_counter() - t0

        def make_leaf(spec: Any) -> Any:
            return _TimedLeaf(inner_make_leaf(spec), self)

        world.advance = advance
        world.make_leaf = make_leaf


class _TimedLeaf:
    """A leaf whose callbacks are charged to the world, not to the executor."""

    __slots__ = ("clock", "leaf")

    def __init__(self, leaf: Any, clock: _WorldClock) -> None:
        self.leaf, self.clock = leaf, clock

    def on_start(self, inputs: Any) -> Any:
        t0 = time.perf_counter()
        status = self.leaf.on_start(inputs)
        self.clock.seconds += time.perf_counter() - t0
        return status

    def on_running(self, inputs: Any) -> Any:
        t0 = time.perf_counter()
        status = self.leaf.on_running(inputs)
        self.clock.seconds += time.perf_counter() - t0
        return status

    def on_halted(self) -> None:
        t0 = time.perf_counter()
        self.leaf.on_halted()
        self.clock.seconds += time.perf_counter() - t0


def main() -> int:
    """Run every case for the given seeds and print one row per case."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--seeds", type=int, default=10)
    args = parser.parse_args()
    print(f"{'example':<34} {'world':<24} {'ok':>5} {'ticks':>7} {'wall s':>7} {'ticks/s':>8} {'executor':>9}")
    for rel, world_name, goal in CASES:
        result = compile_path(ROOT / rel)
        if result.xml is None:
            print(result.render(), file=sys.stderr)
            return 1
        ok = ticks = 0
        wall = physics = 0.0
        for seed in range(args.seeds):
            world = make_world(world_name, seed=seed)
            timer = _WorldClock(world)
            tree = load_tree(result.xml, world)
            t0 = time.perf_counter()
            outcome = run(tree, world, max_ticks=5000)
            wall += time.perf_counter() - t0
            physics += timer.seconds
            ticks += outcome.ticks
            ok += int(outcome.ok and world.check_goal(goal).success)
            world.close()
        share = (wall - physics) / wall
        print(
            f"{rel:<34} {world_name:<24} {ok:>2}/{args.seeds:<2} {ticks:>7} {wall:>7.2f}"
            f" {ticks / wall:>8.0f} {share:>8.1%}"
        )
    print("executor = share of wall time outside world.advance() and the leaves' callbacks")
    return 0


if __name__ == "__main__":
    sys.exit(main())
