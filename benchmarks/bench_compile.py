"""Compile generated skill libraries end to end (parse → check → XML) and print throughput.

Usage: python benchmarks/bench_compile.py [--sizes 1000,10000,100000] [--repeat 3]

A library of N IR nodes (statements, calls, arguments, conditions and
declarations, counted on the parsed IR) is generated deterministically:
layers of skills that call the skills of the layer below, with every
statement kind mixed in.  Printed: nodes, source size, best wall time of
each phase, nodes per second, and the growth factor of time against size.
Targets (issue 2): at least 50,000 nodes/s, and 10x the input costing at most
12x the time.
"""

from __future__ import annotations

import argparse
import dataclasses
import random
import sys
import time

from skillc.compiler import ir
from skillc.compiler.api import CompileResult, check_text, compile_program
from skillc.compiler.diagnostics import DiagnosticSink
from skillc.compiler.frontends.source import no_cyclic_gc, parse_module
from skillc.compiler.typecheck import check_program

HEADER = """\
enum Side { left, right }
object part_a, part_b, part_c
location bin, table, shelf
condition ready()
condition holding(part: Object)
condition at(place: Location)
action grasp(part: Object, force: Float = 1.5)
action place(part: Object, where: Location, side: Side = left)
action wait(ms: Int)
primitive Pick(part: Object) { requires ready() skip when holding(part) do grasp(part) }
"""


def generate(target_nodes: int, seed: int = 0) -> str:
    """Source text of a layered skill library of roughly ``target_nodes`` IR nodes."""
    rng = random.Random(seed)
    parts = [HEADER]
    # ~26 IR nodes per generated skill (see count_nodes); aim a little low and let layers fill up.
    n_skills = max(1, target_nodes // 53)
    layer_width = max(4, int(n_skills**0.5))
    previous: list[str] = ["Pick"]
    index = 0
    while index < n_skills:
        layer: list[str] = []
        for _ in range(min(layer_width, n_skills - index)):
            name = f"s{index}"
            callee = rng.choice(previous)
            args = "p" if callee == "Pick" else "p, w"
            parts.append(
                f"skill {name}(p: Object, w: Location) {{\n"
                f'    "Generated skill {index}."\n'
                f"    {callee}({args})\n"
                f"    if ready() and not holding(p) {{ grasp(p, force=2.0) }} else {{ place(p, w) }}\n"
                f"    until at(w) or holding(p) max 3 {{ place(p, w, side=right) }}\n"
                f"    fallback {{ check at(w)\n wait(10) }}\n"
                f"    retry(2) {{ {callee}({args}) }}\n"
                f"}}\n"
            )
            layer.append(name)
            index += 1
        previous = layer
    parts.append(f"task main {{ {previous[0]}(part_a, table) }}\n")
    return "".join(parts)


def count_nodes(module: ir.Module) -> int:
    """Number of IR nodes in a module (every dataclass instance reachable from it)."""
    count = 0
    stack: list[object] = [module]
    while stack:
        node = stack.pop()
        if dataclasses.is_dataclass(node) and not isinstance(node, type):
            if isinstance(node, ir.Origin):
                continue
            count += 1
            for f in dataclasses.fields(node):
                if f.name != "origin":
                    stack.append(getattr(node, f.name))
        elif isinstance(node, tuple):
            stack.extend(node)
    return count


@no_cyclic_gc()
def measure(text: str, repeat: int) -> dict[str, float]:
    """Best-of-``repeat`` seconds for parse, check, emit and the whole pipeline."""
    best = {"parse": float("inf"), "check": float("inf"), "emit": float("inf"), "total": float("inf")}
    for _ in range(repeat):
        t0 = time.perf_counter()
        sink = DiagnosticSink()
        module = parse_module(text, "bench.skill", sink)
        assert module is not None, sink.render()
        t1 = time.perf_counter()
        program = ir.Program((module,), "bench.skill")
        scope = check_program(program, sink)
        assert not sink.has_errors, sink.render()
        t2 = time.perf_counter()
        result = compile_program(CompileResult(sink=sink, program=program, scope=scope), None)
        assert result.xml is not None
        t3 = time.perf_counter()
        for key, value in (("parse", t1 - t0), ("check", t2 - t1), ("emit", t3 - t2), ("total", t3 - t0)):
            best[key] = min(best[key], value)
    return best


def main() -> int:
    """Run the benchmark and print a table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--sizes", default="1000,10000,100000")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    # Warm up the parser (grammar compilation is a one-off cost, excluded from the figures).
    assert check_text(generate(200)).ok
    print(f"{'nodes':>8} {'source':>9} {'parse s':>8} {'check s':>8} {'emit s':>8} {'total s':>8} {'nodes/s':>10} {'growth':>7}")
    previous: tuple[int, float] | None = None
    for size in sizes:
        text = generate(size)
        sink = DiagnosticSink()
        module = parse_module(text, "bench.skill", sink)
        assert module is not None
        nodes = count_nodes(module)
        t = measure(text, args.repeat)
        growth = ""
        if previous is not None:
            growth = f"{(t['total'] / previous[1]) / (nodes / previous[0]):.2f}x"
        print(
            f"{nodes:>8} {len(text) / 1e6:>7.2f}MB {t['parse']:>8.3f} {t['check']:>8.3f} {t['emit']:>8.3f}"
            f" {t['total']:>8.3f} {nodes / t['total']:>10,.0f} {growth:>7}"
        )
        previous = (nodes, t["total"])
    print("growth = (time ratio) / (size ratio) against the previous row; 1.00x is linear")
    return 0


if __name__ == "__main__":
    sys.exit(main())
