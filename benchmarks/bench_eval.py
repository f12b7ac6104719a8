"""Episodes per second of `skillc eval` on Ray (1 and 2 workers) against today's sequential loop.

Usage: python benchmarks/bench_eval.py [--seeds 20] [--repeat 2] [--workers 2]

The episodes: the three NL2BT tasks (examples/*.skill) in the MuJoCo assembly
cell, seeds 0..N-1.  In one run, on one machine:

* sequential — the loop `skillc demo eval` runs today
  (``apps/learn/teachers/evaluate.py``: per seed, make the world, build the tree, run
  it, check the goal), in this process;
* Ray, 1 worker — ``skillc eval``'s scheduler (``runner.run_episodes``, one Ray task per
  episode) with one task in flight, every record appended and fsync'ed as the command does;
* Ray, K workers — the same with K tasks in flight.

Ray's start and each worker's first imports are left out (a warm-up batch runs
first); the configurations run in turn, ``--repeat`` times, and the best time of
each counts (the machine is shared: the best run is the least disturbed).  Every
configuration must give the same ticks for every episode.
Targets (issue 15): ≥ 1.8× with 2 workers on 2 cores; Ray with 1 worker within
5 % of the sequential loop.  The last column is the time spent outside the
episodes themselves (each record's own ``wall_time``, measured in the worker):
scheduling, transfers and the fsync'ed writes, per worker.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from skillc.compiler.apps.eval.episodes import Compiled, Episode, compile_program, plan_episodes
from skillc.compiler.apps.eval.results import ResultStore
from skillc.compiler.apps.eval.runner import RaySession, run_episodes, start_ray
from skillc.compiler.apps.eval.sweep import Sweep, load_sweep
from skillc.compiler.apps.learn.teachers.evaluate import evaluate, load

ROOT = Path(__file__).resolve().parent.parent
SWEEP = ROOT / "examples" / "sweeps" / "nl2bt.toml"


def _plan(seeds: int) -> tuple[Sweep, list[Episode], dict[str, Compiled]]:
    sweep = load_sweep(SWEEP)
    programs = tuple(replace(p, seeds=tuple(range(seeds))) for p in sweep.programs)
    sweep = replace(sweep, programs=programs)
    compiled = {(p.name, v.name, w): compile_program(p, v, w)
                for p in sweep.programs for v in sweep.variants for w in p.worlds}
    episodes = plan_episodes(sweep, compiled)
    return sweep, episodes, {c.program_hash: c for c in compiled.values()}


def sequential(sweep: Sweep, seeds: int) -> tuple[float, list[int], float]:
    """Today's loop over every task and seed: seconds, ticks per episode, seconds in episodes."""
    docs = [(load(str(p.file)), p) for p in sweep.programs]  # compiled once, as demo eval does
    t0 = time.perf_counter()
    ticks = []
    busy = 0.0
    for doc, program in docs:
        for result in evaluate(doc, program.worlds[0], range(seeds), program.goals[0]):
            assert result.success, result
            ticks.append(result.ticks)
            busy += result.wall
    return time.perf_counter() - t0, ticks, busy


def on_ray(episodes: list[Episode], compiled: dict[str, Compiled], workers: int,
           out: Path) -> tuple[float, list[int], float]:
    """``skillc eval --workers N``'s path: seconds, ticks per episode, seconds in episodes.

    Ray starts with ``workers`` CPUs, as the command starts it; its start and the
    workers' first imports (a warm-up batch) are not timed.
    """
    session = start_ray(workers=workers)
    try:
        _ray_once(episodes[: 2 * workers], compiled, session, out)  # warm the workers up
        return _ray_once(episodes, compiled, session, out)
    finally:
        session.close()


def _ray_once(episodes: list[Episode], compiled: dict[str, Compiled], session: RaySession,
              out: Path) -> tuple[float, list[int], float]:
    out.unlink(missing_ok=True)
    records: list[dict[str, Any]] = []
    with ResultStore(out) as store:
        def keep(record: dict[str, Any]) -> None:
            store.append(record)
            records.append(record)

        t0 = time.perf_counter()
        run_episodes(episodes, compiled, keep, capacity=session.capacity, timeout=300,
                     queued=session.queued)
        elapsed = time.perf_counter() - t0
    assert len(records) == len(episodes) and all(r["success"] for r in records)
    order = {e.key: i for i, e in enumerate(episodes)}
    ticks = [r["ticks"] for r in sorted(records, key=lambda r: order[r["key"]])]
    return elapsed, ticks, sum(r["wall_time"] for r in records)


def main(argv: list[str] | None = None) -> int:
    """Print the table (Markdown)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20, help="seeds per task (default 20)")
    parser.add_argument("--repeat", type=int, default=2, help="runs per configuration")
    parser.add_argument("--workers", type=int, default=2, help="the parallel configuration")
    args = parser.parse_args(argv)

    sweep, episodes, compiled = _plan(args.seeds)
    n = len(episodes)
    print(f"{n} episodes: NL2BT tasks 1-3 in the assembly world, seeds 0-{args.seeds - 1}; "
          f"{os.cpu_count()} cores", file=sys.stderr)
    sequential(sweep, 1)  # imports and first-world costs out of the measurement
    seq_name = "sequential (demo eval loop, in process)"
    configs = [(seq_name, 0)] + [
        (f"Ray, {w} worker{'s' if w > 1 else ''} (skillc eval)", w)
        for w in sorted({1, args.workers})]
    best: dict[str, tuple[float, float]] = {}  # (wall s, share outside the episodes)
    reference: list[int] | None = None
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "r.jsonl"
        for _ in range(args.repeat):  # interleaved: a change of the machine's load hits all
            for name, workers in configs:
                if workers:
                    seconds, ticks, busy = on_ray(episodes, compiled, workers, out)
                else:
                    seconds, ticks, busy = sequential(sweep, args.seeds)
                reference = reference or ticks
                assert ticks == reference, f"{name}: other results than the sequential loop"
                outside = seconds / (busy / max(1, workers)) - 1
                if name not in best or seconds < best[name][0]:
                    best[name] = (seconds, outside)
    base = best[configs[0][0]][0]
    print("| configuration | episodes | wall s | episodes/s | speed-up | time vs sequential "
          "| outside the episodes |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, _ in configs:
        seconds, outside = best[name]
        print(f"| {name} | {n} | {seconds:.2f} | {n / seconds:.2f} | {base / seconds:.2f}× | "
              f"{100 * (seconds - base) / base:+.1f} % | {100 * outside:.1f} % |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
