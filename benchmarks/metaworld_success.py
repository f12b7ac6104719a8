"""Success table of the MetaWorld example tasks (Fast Learner, Fig. 5: 10 runs per task).

Runs each task of ``examples/metaworld/`` for seeds 0..N-1 and prints, per task,
MetaWorld's ``info["success"]`` after the run, the tree's own status, the
environment steps taken and the stepping rate.

By default the tasks run through the sequential reference driver of
``tests/worlds/metaworld_mirror.py`` (``run_plan`` over ``REFERENCE_PLANS``, the
Python mirror of each example, checked against the `.skill` files by
``tests/worlds/test_metaworld.py``);
``--executor`` compiles each example with ``skillc`` and runs the BT.CPP XML
in the runtime's executor instead (one more step per run: the executor
advances the world after the final tick too).

    python benchmarks/metaworld_success.py [--seeds 10] [--task hammer ...] [--executor] [-v]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from skillc.runtime.status import Status
from skillc.runtime.worlds.metaworld import TASKS, MetaWorldWorld

ROOT = Path(__file__).resolve().parents[1]
# the reference driver is test support (tests/worlds/metaworld_mirror.py), not part of the package
sys.path.insert(0, str(ROOT))
from tests.worlds.metaworld_mirror import REFERENCE_PLANS, run_plan  # noqa: E402

EXAMPLES = ROOT / "examples" / "metaworld"
MAX_TICKS = 600
"""A guard for the executor: MetaWorld ends the episode after 500 steps anyway."""


@dataclass
class Episode:
    """The outcome of one run."""

    task: str
    seed: int
    success: bool
    tree_ok: bool
    steps: int
    run_s: float
    make_s: float


def compile_example(task: str) -> Any:
    """The example's compiled tree document (for ``--executor``)."""
    from skillc.compiler.api import compile_path
    from skillc.runtime.loader import parse_string

    path = EXAMPLES / f"{task.replace('-', '_')}.skill"
    result = compile_path(path)
    if not result.ok or result.xml is None:
        raise SystemExit(result.render())
    return parse_string(result.xml, source=f"{path} (compiled)")


def run_episode(task: str, seed: int, verbose: bool = False, document: Any = None) -> Episode:
    """Make the world, run the task's tree on it (``document``: via the executor), and report."""
    t0 = time.perf_counter()
    world = MetaWorldWorld(task, seed)
    t1 = time.perf_counter()
    log = print if verbose else None
    try:
        if document is None:
            status = run_plan(world, REFERENCE_PLANS[world.task], log)
        else:
            from skillc.runtime.executor import run
            from skillc.runtime.loader import build_tree

            result = run(build_tree(document, world), world, MAX_TICKS)
            status = result.status
            if verbose:
                for message in result.messages:
                    print(f"  {message}")
        t2 = time.perf_counter()
        report = world.check_goal(world.task)
        if verbose:
            print(f"  {report.detail}; tree {status.value}")
        return Episode(
            task,
            seed,
            report.success,
            status is Status.SUCCESS,
            world.steps,
            t2 - t1,
            t1 - t0,
        )
    finally:
        world.close()


def main(argv: list[str] | None = None) -> int:
    """Print the table; exit 1 when a task succeeds in fewer than 9 of 10 runs."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10, help="run seeds 0..N-1 (default 10)")
    parser.add_argument("--task", action="append", choices=sorted(TASKS), help="only this task")
    parser.add_argument(
        "--executor", action="store_true", help="run the compiled XML in the executor"
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="print every leaf's outcome")
    args = parser.parse_args(argv)

    tasks = args.task or list(TASKS)
    driver = "executor (compiled XML)" if args.executor else "reference driver"
    print(f"MetaWorld example tasks, seeds 0..{args.seeds - 1}, {driver}")
    print(f"{'task':<14} {'success':>8} {'tree ok':>8} {'steps':>13} {'steps/s':>8}  failed seeds")
    worst = 1.0
    all_steps = 0
    all_run = 0.0
    for task in tasks:
        document = compile_example(task) if args.executor else None
        episodes = []
        for seed in range(args.seeds):
            if args.verbose:
                print(f"{task} seed {seed}")
            episodes.append(run_episode(task, seed, args.verbose, document))
        ok = sum(e.success for e in episodes)
        tree_ok = sum(e.tree_ok for e in episodes)
        steps = [e.steps for e in episodes]
        run_s = sum(e.run_s for e in episodes)
        all_steps += sum(steps)
        all_run += run_s
        failed = [e.seed for e in episodes if not e.success]
        worst = min(worst, ok / len(episodes))
        print(
            f"{task:<14} {ok:>5}/{len(episodes):<2} {tree_ok:>5}/{len(episodes):<2} "
            f"{statistics.mean(steps):>6.0f} (≤{max(steps):>3}) {sum(steps) / run_s:>8.0f}  "
            f"{failed or '-'}"
        )
    print(
        f"stepping rate over all runs: {all_steps / all_run:.0f} env steps/s "
        "(world construction excluded)"
    )
    return 0 if worst >= 0.9 else 1


if __name__ == "__main__":
    sys.exit(main())
