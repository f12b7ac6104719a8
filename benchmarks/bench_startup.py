"""Cold-start time of every `skillc` command against the interpreter's own start.

Usage: python benchmarks/bench_startup.py [--runs 10] [--skip-nlu] [--markdown]

Each command runs as a fresh process (the `skillc` console script next to this
Python, as a user runs it), ``--runs`` times, interleaved with ``python -c pass``
so that both see the same machine load; the table gives the best wall time of
each and the difference to the best ``python -c pass``, and the same for the CPU
time (user + system) of the process, which a busy machine disturbs less.  One untimed run of
each command comes first (it fills the OS file cache, the ``.pyc`` files, and
skillc's parser cache ``~/.cache/skillc``, as any earlier use would); the row
``check, no parser cache`` shows a first run ever (``SKILLC_NO_CACHE=1``).
Byte code is written to a temporary ``PYTHONPYCACHEPREFIX`` (also when
``PYTHONDONTWRITEBYTECODE`` is set, which would make every run compile every
module from source, as no installed package does).

Targets (issue 10): ``--help``, ``check``, ``compile`` and ``fmt`` of a small
file within 0.3 s of ``python -c pass``; the shipped NLU model's first answer
(``nlu parse``) within 3 s.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SMALL = """\
object card
location box
condition at(target: Location)
action move_to(target: Location)
action pick(target: Object)
primitive MoveTo(des: Location) { skip when at(des) do move_to(des) }
skill fetch(part: Object) { "Fetch a part from the box." MoveTo(box); pick(part) }
task t { fetch(card) }
"""

TARGETS = {"--help": 0.3, "check": 0.3, "compile": 0.3, "fmt": 0.3}
"""Command label → most seconds above the interpreter's start (issue 10)."""
NLU_TARGET = 3.0
"""Seconds for the NLU's first answer (absolute)."""


def skillc_command() -> list[str]:
    """How to start `skillc`: the console script beside this Python, else a -c wrapper."""
    script = Path(sys.executable).with_name("skillc")
    if script.exists():
        return [str(script)]
    found = shutil.which("skillc")
    if found:
        return [found]
    return [sys.executable, "-c", "from skillc.compiler.apps.cli import main; main()"]


def commands(folder: Path, with_nlu: bool) -> list[tuple[str, list[str], dict[str, str]]]:
    """(label, arguments, extra environment) of every measured command."""
    small = folder / "small.skill"
    small.write_text(SMALL, encoding="utf-8")
    xml = folder / "small.xml"
    skillc = skillc_command()
    subprocess.run([*skillc, "compile", str(small), "-o", str(xml)], check=True,
                   stderr=subprocess.DEVNULL)
    rows: list[tuple[str, list[str], dict[str, str]]] = [
        ("--help", ["--help"], {}),
        ("check", ["check", str(small)], {}),
        ("compile", ["compile", str(small)], {}),
        ("fmt", ["fmt", str(small)], {}),
        ("check, no parser cache", ["check", str(small)], {"SKILLC_NO_CACHE": "1"}),
        ("lib", ["lib", str(small)], {}),
        ("decompile", ["decompile", str(xml)], {}),
        ("run --world scripted", ["run", str(small), "--world", "scripted"], {}),
        ("learn --help", ["learn", "--help"], {}),
        ("demo --help", ["demo", "--help"], {}),
        ("nlu --help", ["nlu", "--help"], {}),
        ("teach --help", ["teach", "--help"], {}),
        ("eval --help", ["eval", "--help"], {}),
    ]
    if with_nlu:
        rows.append(("nlu parse (first answer)", ["nlu", "parse", "pick up the sim card"], {}))
    return rows


def _cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def timed(argv: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall and CPU seconds of one run (output discarded; a failure stops the benchmark)."""
    cpu = _cpu()
    start = time.perf_counter()
    proc = subprocess.run(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    elapsed = time.perf_counter() - start
    if proc.returncode != 0:
        sys.exit(f"{' '.join(argv)} failed ({proc.returncode}):\n{proc.stderr.decode()}")
    return elapsed, _cpu() - cpu


def main() -> None:
    """Measure and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=10, help="runs of each command (best kept)")
    parser.add_argument("--skip-nlu", action="store_true", help="leave out `nlu parse`")
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = parser.parse_args()
    skillc = skillc_command()
    interpreter = [sys.executable, "-c", "pass"]
    with tempfile.TemporaryDirectory() as tmp:
        base_env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        base_env["PYTHONPYCACHEPREFIX"] = str(Path(tmp) / "pycache")
        rows = commands(Path(tmp), not args.skip_nlu)
        for _, argv, env in rows:  # warm-up: OS caches, skillc's parser cache
            timed([*skillc, *argv], {**base_env, **env})
        inf = (float("inf"), float("inf"))
        python = inf
        best = {label: inf for label, _, _ in rows}
        for _ in range(args.runs):
            for label, argv, env in rows:
                python = tuple(map(min, python, timed(interpreter, base_env)))  # type: ignore[assignment]
                best[label] = tuple(map(min, best[label],  # type: ignore[assignment]
                                        timed([*skillc, *argv], {**base_env, **env})))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"best of {args.runs} runs; python -c pass: {python[0]:.3f} s wall, {python[1]:.3f} s "
          f"CPU; load average {load:.2f}; {sys.executable}")
    header = ("command", "wall", "- python", "CPU", "- python", "target (wall)")
    table = [header]
    for label, _, _ in rows:
        wall, cpu = best[label]
        extra = wall - python[0]
        if label in TARGETS:
            target = f"≤ +{TARGETS[label]:.1f} s: {'ok' if extra <= TARGETS[label] else 'MISSED'}"
        elif label.startswith("nlu parse"):
            target = f"≤ {NLU_TARGET:.0f} s: {'ok' if wall <= NLU_TARGET else 'MISSED'}"
        else:
            target = ""
        table.append((f"skillc {label}", f"{wall:.3f} s", f"{extra:+.3f} s", f"{cpu:.3f} s",
                      f"{cpu - python[1]:+.3f} s", target))
    if args.markdown:
        print("| " + " | ".join(header) + " |")
        print("|---|---:|---:|---:|---:|---|")
        for row in table[1:]:
            print("| " + " | ".join(row) + " |")
    else:
        widths = [max(len(r[i]) for r in table) for i in range(len(header))]
        for row in table:
            print("  ".join(c.ljust(w) if i in (0, 5) else c.rjust(w)
                            for i, (c, w) in enumerate(zip(row, widths, strict=True))).rstrip())


if __name__ == "__main__":
    main()
