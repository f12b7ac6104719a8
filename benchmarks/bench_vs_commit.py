"""Run the compile and executor benchmarks of this tree and of an earlier commit, in one run.

Usage: python benchmarks/bench_vs_commit.py --base REV [--rounds 2] [--sizes 1000,10000,100000]

The earlier commit is checked out into a temporary git worktree and made
importable as ``skillc`` through a folder of symbolic links put first on
``PYTHONPATH`` (so the installed, editable skillc of this tree does not shadow
it).  Each commit runs its *own* copy of ``bench_compile.py`` and
``bench_executor.py``; the two are interleaved (base, this tree, base, …) so
that a shared machine's load affects both alike, and the best figure of each
is kept.  Printed: both tables' key figures side by side and the ratio
(this tree / base; for nodes/s higher is better, for ns lower is better).
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PACKAGE_FOLDERS = ("compiler", "runtime", "grammar", "stdlib_skills", "examples")
_COMPILE_ROW = re.compile(r"^\s*(\d+)\s+[\d.]+MB\s+[\d.]+\s+[\d.]+\s+[\d.]+\s+[\d.]+\s+([\d,]+)")
_EXECUTOR_ROW = re.compile(r"^(\w+):.*?\s(\d+)\s+(\d+)n\s+(\d+)n\s+(\d+)n\s+([\d.]+)x")


def _farm(tree: Path, where: Path) -> Path:
    """A folder whose ``skillc`` package is ``tree``'s source folders (symbolic links)."""
    package = where / "skillc"
    package.mkdir(parents=True)
    (package / "__init__.py").write_text("", encoding="utf-8")
    for name in PACKAGE_FOLDERS:
        (package / name).symlink_to(tree / name, target_is_directory=True)
    return where


def _run(tree: Path, farm: Path, script: str, args: list[str]) -> str:
    env = dict(os.environ, PYTHONPATH=str(farm))
    done = subprocess.run(
        [sys.executable, str(tree / "benchmarks" / script), *args],
        env=env,
        cwd=tree,
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        raise SystemExit(f"{script} at {tree} failed:\n{done.stderr}")
    return done.stdout


def _compile_figures(text: str) -> dict[str, float]:
    """nodes -> nodes/s."""
    rows = (_COMPILE_ROW.match(line) for line in text.splitlines())
    return {m.group(1): float(m.group(2).replace(",", "")) for m in rows if m}


def _executor_figures(text: str) -> dict[str, tuple[float, float, float]]:
    """tree -> (ns trace off, ns trace on, py_trees / ours)."""
    rows = (_EXECUTOR_ROW.match(line) for line in text.splitlines())
    return {
        m.group(1): (float(m.group(3)), float(m.group(4)), float(m.group(6))) for m in rows if m
    }


def main() -> None:
    """Benchmark both trees and print the comparison."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--base", required=True, help="the earlier commit (any git revision)")
    parser.add_argument("--rounds", type=int, default=2, help="interleaved rounds per tree")
    parser.add_argument("--sizes", default="1000,10000,100000", help="bench_compile sizes")
    options = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="skillc-bench-") as tmp:
        base_tree = Path(tmp) / "base"
        subprocess.run(
            ["git", "-C", str(REPO), "worktree", "add", "--detach", "-q", str(base_tree), options.base],
            check=True,
        )
        try:
            trees = {
                "base": (base_tree, _farm(base_tree, Path(tmp) / "farm-base")),
                "this": (REPO, _farm(REPO, Path(tmp) / "farm-this")),
            }
            compile_best: dict[str, dict[str, float]] = {"base": {}, "this": {}}
            executor_best: dict[str, dict[str, tuple[float, float, float]]] = {
                "base": {},
                "this": {},
            }
            for round_ in range(options.rounds):
                for label, (tree, farm) in trees.items():
                    print(f"round {round_ + 1}: {label}", file=sys.stderr, flush=True)
                    out = _run(tree, farm, "bench_compile.py", ["--sizes", options.sizes])
                    for size, rate in _compile_figures(out).items():
                        compile_best[label][size] = max(rate, compile_best[label].get(size, 0.0))
                    out = _run(tree, farm, "bench_executor.py", [])
                    for name, figures in _executor_figures(out).items():
                        old = executor_best[label].get(name)
                        if old is None or figures[0] < old[0]:
                            executor_best[label][name] = figures
        finally:
            subprocess.run(
                ["git", "-C", str(REPO), "worktree", "remove", "--force", str(base_tree)],
                check=False,
            )
    base_rev = subprocess.run(
        ["git", "-C", str(REPO), "rev-parse", "--short", options.base],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    print(f"compile (nodes/s, best of {options.rounds}; base = {base_rev})")
    print(f"{'IR nodes':>10} {'base':>10} {'this':>10} {'this/base':>10}")
    for size in sorted(compile_best["this"], key=int):
        old, new = compile_best["base"].get(size, 0.0), compile_best["this"][size]
        ratio = f"{new / old:9.2f}x" if old else "      n/a"
        print(f"{int(size):>10,} {old:>10,.0f} {new:>10,.0f} {ratio:>10}")
    print()
    print(f"executor (ns per visited node, best of {options.rounds}; lower is better)")
    print(
        f"{'tree':10} {'base off':>9} {'this off':>9} {'this/base':>9} "
        f"{'base on':>8} {'this on':>8} {'py_trees/this':>13}"
    )
    for name, (off, on, peer) in executor_best["this"].items():
        b_off, b_on, _ = executor_best["base"].get(name, (0.0, 0.0, 0.0))
        ratio = f"{off / b_off:8.2f}x" if b_off else "      n/a"
        print(f"{name:10} {b_off:>8.0f}n {off:>8.0f}n {ratio:>9} {b_on:>7.0f}n {on:>7.0f}n {peer:>12.1f}x")


if __name__ == "__main__":
    main()
