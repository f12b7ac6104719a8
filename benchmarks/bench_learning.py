"""Learning-from-demonstration figures: time and tree size for each minimiser.

    python benchmarks/bench_learning.py            # the full tables (a few minutes)
    python benchmarks/bench_learning.py --quick    # smaller sweeps

Four tables:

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
4. synthetic teachers with known minimal fallbacks (``--only-teachers``):
   random fallback policies (6–12 features, 2–5 actions, seeded), random
   demonstrated states; literals of the learned fallback against the
   teacher's minimal fallback (exact, over every branch order) for the
   ordered minimiser (the default), the unordered one (each action on its
   own, BT-Espresso) and ``none``; nodes; and a check that every learned
   tree acts as the teacher on every demonstrated state.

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

from skillc.compiler.api import compile_text  # noqa: E402
from skillc.compiler.diagnostics import DiagnosticSink  # noqa: E402
from skillc.compiler.frontends.demos import (  # noqa: E402
    Demonstrations,
    LearnOptions,
    LearnResult,
    count_nodes,
    learn,
    read_demos,
)
from skillc.compiler.frontends.demos.synthetic import (  # noqa: E402
    Teacher,
    all_states,
    demonstrations,
    fallback_choice,
    minimal_literals,
    random_teacher,
    sample_states,
)
from skillc.compiler.logic import literal_count  # noqa: E402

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
    teacher = Teacher(
        n_features,
        N_ACTIONS,
        tuple(
            (action, ("".join("1" if dict(lits).get(f) else "0" if f in dict(lits) else "-"
                              for f in range(n_features)),))
            for lits, action in policy
        ),
        N_ACTIONS - 1,
    )
    states = [[rng.random() < 0.5 for _ in range(n_features)] for _ in range(n_steps)]
    return demonstrations(teacher, states, f"synthetic {n_features}x{n_steps}")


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


VARIANTS: tuple[tuple[str, str, bool], ...] = (
    ("ordered", "espresso", True),
    ("unordered", "espresso", False),
    ("none", "none", False),
)
"""(name, minimiser, ordered) of the fallbacks compared on synthetic teachers."""


def fallback_literals(result: LearnResult) -> int:
    """Condition literals of the learned fallback's branches."""
    return sum(literal_count(result.dnfs[i]) for i in result.order if result.dnfs.get(i))


def teachers(count: int, n_steps: int) -> int:
    """Section 4: learned fallbacks against random teachers whose minimal fallback is known."""
    from skillc.compiler.apps.learn.verify import verify

    print(f"\n4. synthetic teachers with known minimal fallbacks: {count} teachers (seeds 0-{count - 1}), "
          f"6-12 features, 2-5 actions, {n_steps} random demonstrated states each")
    head = (f"{'seed':>4} {'feat':>4} {'act':>3} | {'teacher':>7} {'minimal':>7} |"
            + "".join(f" {name + ' lits':>14} {'nodes':>5} |" for name, _m, _o in VARIANTS)
            + f" {'agree all states':>16}")
    print(head)
    print("-" * len(head))
    ratios: dict[str, list[float]] = {name: [] for name, _m, _o in VARIANTS}
    nodes: dict[str, list[int]] = {name: [] for name, _m, _o in VARIANTS}
    generalise: list[float] = []
    failures = 0
    for seed in range(count):
        rng = random.Random(seed)
        n_features, n_actions = rng.randint(6, 12), rng.randint(2, 5)
        teacher = random_teacher(rng, n_features, n_actions)
        minimal = min(teacher.literals(), minimal_literals(teacher))
        states = sample_states(rng, n_features, n_steps)
        demos = demonstrations(teacher, states, f"teacher {seed}")
        line = f"{seed:>4} {n_features:>4} {n_actions:>3} | {teacher.literals():>7} {minimal:>7} |"
        for name, minimizer, ordered in VARIANTS:
            result = learn(demos, LearnOptions(minimizer=minimizer, ordered=ordered, history=0))
            assert result.source is not None
            compiled = compile_text(result.source, main="learned", shown="<bench>")
            assert compiled.ok and compiled.xml is not None, compiled.render()
            lits = fallback_literals(result)
            count_ = count_nodes(compiled.xml, "learned")
            ratios[name].append(lits / max(minimal, 1))
            nodes[name].append(count_)
            line += f" {lits:>14} {count_:>5} |"
            # the learned tree acts as the teacher on every demonstrated state: in the covers
            # (Python) and in the compiled XML (against the decision tree, which fits the data)
            wrong = sum(fallback_choice(result, s) != f"a{teacher.act(s)}()" for s in states)
            report = verify(result)
            if wrong or not report.ok:
                failures += 1
                line += f" WRONG on {wrong} state(s); {report.summary()}"
            if name == "ordered":
                everywhere = all_states(n_features)
                same = sum(fallback_choice(result, s) == f"a{teacher.act(s)}()" for s in everywhere)
                generalise.append(same / len(everywhere))
                agree = f"{100 * same / len(everywhere):.1f} %"
        print(line + f" {agree:>16}")
    print("mean learned/minimal literals: " + ", ".join(
        f"{name} {statistics.mean(r):.3f}" for name, r in ratios.items()))
    print("mean nodes of `task learned`: " + ", ".join(
        f"{name} {statistics.mean(n):.1f}" for name, n in nodes.items()))
    print(f"ordered: agrees with the teacher on {100 * statistics.mean(generalise):.1f} % of all states "
          f"on average; {failures} learned tree(s) disagree with the teacher on a demonstrated state")
    return 1 if failures else 0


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
    parser.add_argument("--teachers", type=int, default=40, help="section 4: random teachers")
    parser.add_argument("--teacher-steps", type=int, default=400, help="section 4: states per teacher")
    parser.add_argument("--only-teachers", action="store_true", help="section 4 only")
    args = parser.parse_args(argv)
    print(f"one-time imports and parser warm-up: {warm_up():.2f} s")
    if args.only_teachers:
        return teachers(args.teachers, args.teacher_steps)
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
    return teachers(10 if args.quick else args.teachers, args.teacher_steps)


if __name__ == "__main__":
    sys.exit(main())
