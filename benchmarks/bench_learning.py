"""Learning-from-demonstration figures: time and tree size for each minimiser.

    python benchmarks/bench_learning.py            # the full tables (a few minutes)
    python benchmarks/bench_learning.py --quick    # smaller sweeps

Three tables:

1. features 4 … 64 at 10,000 steps, and 2. steps 100 … 100,000 at 64
   features, on synthetic demonstrations: uniformly random boolean states
   labelled by a hidden decision list of conjunctions (7 actions, some rules
   testing three features).  For each minimiser (espresso, exact, none): the
   time to learn (CART fit + rules + minimisation + IR + `.skill` text +
   compiling that text to XML), the decision tree's leaves and the learned
   task's node count (fallback shape, ``--dont-care none``: all three
   minimisers get the same function, the decision tree's).  ``exact`` runs
   with ``--time-limit`` seconds per action and reports when it gives up.
3. the flip task (``examples/demos/flip.jsonl``): nodes per minimiser and
   shape, and the time of ``skillc learn`` end to end in-process.

One-time costs (importing scikit-learn and pyeda, building the parser) are
paid before timing and reported separately.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from skillc.compiler import ir  # noqa: E402
from skillc.compiler.api import compile_text  # noqa: E402
from skillc.compiler.diagnostics import DiagnosticSink  # noqa: E402
from skillc.compiler.frontends.demos import Demonstrations, Feature, Step, read_demos  # noqa: E402
from skillc.compiler.learning.pipeline import LearnOptions, count_nodes, learn  # noqa: E402

N_ACTIONS = 7


def hidden_policy(n_features: int, rng: random.Random) -> list[tuple[list[tuple[int, bool]], int]]:
    """A decision list: (literals, action) rules; the last action is the default."""
    rules = []
    for action in range(N_ACTIONS - 1):
        size = rng.choice((1, 2, 2, 3, 3))
        feats = rng.sample(range(n_features), min(size, n_features))
        rules.append(([(f, rng.random() < 0.5) for f in feats], action))
    return rules


def synthetic(n_features: int, n_steps: int, seed: int = 0) -> Demonstrations:
    """Random states labelled by a hidden decision list (10-step episodes, no final states)."""
    rng = random.Random(seed)
    policy = hidden_policy(n_features, rng)
    names = [f"f{i}()" for i in range(n_features)]
    actions = [f"a{i}()" for i in range(N_ACTIONS)]
    steps: list[Step] = []
    episodes: dict[int | str, list[Step]] = {}
    for k in range(n_steps):
        bits = [rng.random() < 0.5 for _ in range(n_features)]
        label = N_ACTIONS - 1
        for lits, action in policy:
            if all(bits[f] == v for f, v in lits):
                label = action
                break
        step = Step(k // 10, k % 10, dict(zip(names, bits, strict=True)), actions[label], k + 1)
        steps.append(step)
        episodes.setdefault(step.episode, []).append(step)
    features = {t: Feature(t, ir.Call(t[:-2]), False) for t in sorted(names)}
    decls: list[ir.Decl] = [ir.LeafDecl("condition", t[:-2]) for t in sorted(names)]
    decls += [ir.LeafDecl("action", a[:-2]) for a in actions]
    return Demonstrations(
        path=f"<synthetic {n_features}x{n_steps}>",
        steps=steps,
        episodes=episodes,
        features=features,
        actions={a: ir.Call(a[:-2]) for a in actions},
        imports=(),
        declarations=tuple(decls),
        scope=None,
        param_types={d.name: () for d in decls if isinstance(d, ir.LeafDecl)},
    )


def run_once(demos: Demonstrations, minimizer: str, time_limit: float, shape: str = "fallback") -> dict[str, float | int | str]:
    t0 = time.perf_counter()
    options = LearnOptions(
        minimizer=minimizer, shape=shape, history=0, time_limit=time_limit, dont_care="none"
    )
    result = learn(demos, options)
    assert result.source is not None and result.rules is not None
    compiled = compile_text(result.source, main="learned", shown="<bench>")
    assert compiled.ok and compiled.xml is not None, compiled.render()
    total = time.perf_counter() - t0
    return {
        "total": total,
        "fit": result.timings["fit"],
        "minimize": result.timings["minimize"],
        "emit": total - result.timings["fit"] - result.timings["minimize"] - result.timings["rules"] - result.timings["features"],
        "leaves": len(result.rules.leaves),
        "nodes": count_nodes(compiled.xml, "learned"),
        "gave_up": len(result.gave_up),
    }


def table(rows: list[tuple[str, dict[str, dict[str, float | int | str]]]], key: str) -> None:
    head = f"{key:>10} | {'leaves':>6} |"
    for m in ("espresso", "exact", "none"):
        head += f" {m + ' s':>10} {m[:4] + ' nodes':>10} |"
    print(head)
    print("-" * len(head))
    for label, by in rows:
        line = f"{label:>10} | {by['espresso']['leaves']:>6} |"
        for m in ("espresso", "exact", "none"):
            r = by[m]
            mark = f"*{r['gave_up']}" if r["gave_up"] else ""
            line += f" {r['total']:>10.3f} {str(r['nodes']) + mark:>10} |"
        print(line)
    print("  (*N: the exact minimiser gave up on N actions and Espresso's cover was used)")


def warm_up() -> float:
    t0 = time.perf_counter()
    import numpy  # noqa: F401
    import pyeda.boolalg.espresso  # noqa: F401
    import sklearn.tree  # noqa: F401

    run_once(synthetic(4, 50), "espresso", 1.0)
    return time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="smaller sweeps")
    parser.add_argument("--time-limit", type=float, default=5.0, help="exact minimiser, seconds per action")
    parser.add_argument("--repeat", type=int, default=3, help="runs per cell (median reported)")
    args = parser.parse_args(argv)
    print(f"one-time imports and parser warm-up: {warm_up():.2f} s")
    feature_counts = [4, 8, 16, 32, 64]
    step_counts = [100, 1000, 10_000] if args.quick else [100, 1000, 10_000, 100_000]
    repeat = 1 if args.quick else args.repeat

    def cell(demos: Demonstrations, m: str) -> dict[str, float | int | str]:
        runs = [run_once(demos, m, args.time_limit) for _ in range(1 if m == "exact" else repeat)]
        best = dict(runs[0])
        best["total"] = statistics.median(float(r["total"]) for r in runs)
        return best

    print("\n1. learning time (s, median) and learned-task nodes vs features, 10,000 steps")
    rows = []
    for n in feature_counts:
        demos = synthetic(n, 10_000, seed=n)
        rows.append((str(n), {m: cell(demos, m) for m in ("espresso", "exact", "none")}))
    table(rows, "features")
    target = next(by for label, by in rows if label == "64")["espresso"]
    print(f"  target 10,000 steps x 64 features under 1 s: espresso {target['total']:.3f} s "
          f"(fit {target['fit']:.3f}, minimise {target['minimize']:.3f}, IR + .skill + XML {target['emit']:.3f})")

    print("\n2. learning time (s, median) and learned-task nodes vs steps, 64 features")
    rows = []
    for steps in step_counts:
        demos = synthetic(64, steps, seed=steps)
        rows.append((f"{steps:,}", {m: cell(demos, m) for m in ("espresso", "exact", "none")}))
    table(rows, "steps")

    print("\n3. the flip task (examples/demos/flip.jsonl), history 10: learned-task nodes")
    sink = DiagnosticSink()
    flip = read_demos(ROOT / "examples" / "demos" / "flip.jsonl", sink)
    if flip is None:
        print(sink.render())
        return 1
    print(f"{'shape':>10} | {'espresso':>8} {'exact':>8} {'none':>8} | espresso/none | espresso s")
    for shape in ("fallback", "parallel", "tree"):
        counts = {}
        seconds = 0.0
        for m in ("espresso", "exact", "none"):
            t0 = time.perf_counter()
            result = learn(flip, LearnOptions(minimizer=m, shape=shape, time_limit=args.time_limit))
            assert result.source is not None
            compiled = compile_text(result.source, main="learned", shown="<flip>", base_dir=ROOT / "examples" / "demos")
            if m == "espresso":
                seconds = time.perf_counter() - t0
            assert compiled.xml is not None, compiled.render()
            counts[m] = count_nodes(compiled.xml, "learned")
        print(f"{shape:>10} | {counts['espresso']:>8} {counts['exact']:>8} {counts['none']:>8} | "
              f"{counts['espresso'] / counts['none']:>13.2f} | {seconds:>10.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
