"""What the effects analysis (compiler/effects.py) adds to `skillc check`, measured in one run.

Usage: python benchmarks/bench_effects.py [--sizes 10000,100000] [--repeat 3]

The library is bench_compile.py's generated one (layers of skills, every statement
kind), with contracts on its actions so that the analysis has work everywhere:
``grasp`` ensures ``holding(part)``, ``place`` needs it and clears it and ``at(*)``.
For each size: best-of-``repeat`` seconds of parsing, of the type check without the
analysis and with it, and the analysis's share of `skillc check` (parse + check).
Target (issue 12): less than 30 % more than `skillc check` without it.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_compile import HEADER, count_nodes, generate
from skillc.compiler import ir
from skillc.compiler.diagnostics import DiagnosticSink
from skillc.compiler.frontends.source import no_cyclic_gc, parse_module
from skillc.compiler.typecheck import check_program

CONTRACTS = {
    "action grasp(part: Object, force: Float = 1.5)\n": (
        "action grasp(part: Object, force: Float = 1.5) ensures holding(part)\n"
    ),
    "action place(part: Object, where: Location, side: Side = left)\n": (
        "action place(part: Object, where: Location, side: Side = left)\n"
        "    requires holding(part) ensures at(where), not holding(part) clears at(*)\n"
    ),
}


def with_contracts(text: str) -> str:
    """The generated library with contracts on its actions."""
    header = HEADER
    for old, new in CONTRACTS.items():
        assert old in header, old
        header = header.replace(old, new)
    return header + text[len(HEADER):]


@no_cyclic_gc()
def measure(text: str, repeat: int) -> dict[str, float]:
    """Best-of-``repeat`` seconds: parse, check without the analysis, check with it."""
    best = {"parse": float("inf"), "plain": float("inf"), "effects": float("inf")}
    warnings = 0
    for _ in range(repeat):
        t0 = time.perf_counter()
        sink = DiagnosticSink()
        module = parse_module(text, "bench.skill", sink)
        assert module is not None, sink.render()
        program = ir.Program((module,), "bench.skill")
        t1 = time.perf_counter()
        check_program(program, DiagnosticSink(), effects=False)
        t2 = time.perf_counter()
        checked = DiagnosticSink()
        scope = check_program(program, checked, effects=True)
        t3 = time.perf_counter()
        assert not checked.has_errors and scope.effects is not None
        warnings = len(checked.diagnostics)
        for key, value in (("parse", t1 - t0), ("plain", t2 - t1), ("effects", t3 - t2)):
            best[key] = min(best[key], value)
    best["warnings"] = warnings
    return best


def main() -> int:
    """Run the benchmark and print a table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--sizes", default="10000,100000")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print(
        f"{'nodes':>8} {'parse s':>8} {'check s':>8} {'+effects':>9} {'analysis':>9}"
        f" {'+% check':>9} {'+% skillc check':>16} {'W201':>6}"
    )
    for size in (int(s) for s in args.sizes.split(",")):
        text = with_contracts(generate(size))
        sink = DiagnosticSink()
        module = parse_module(text, "bench.skill", sink)
        assert module is not None
        nodes = count_nodes(module)
        t = measure(text, args.repeat)
        extra = t["effects"] - t["plain"]
        print(
            f"{nodes:>8} {t['parse']:>8.3f} {t['plain']:>8.3f} {t['effects']:>9.3f} {extra:>9.3f}"
            f" {100 * extra / t['plain']:>8.1f}% {100 * extra / (t['parse'] + t['plain']):>15.1f}%"
            f" {int(t['warnings']):>6}"
        )
    print("`skillc check` = parse + check; the analysis runs after the type check, in the same process")
    return 0


if __name__ == "__main__":
    sys.exit(main())
