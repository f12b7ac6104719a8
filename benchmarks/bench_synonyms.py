"""NL2BT Table 6 (stored subtrees) with scripted volunteers, with and without the synonym module.

Usage: python benchmarks/bench_synonyms.py [--seed 0] [--jobs 2] [--keep DIR] [--json OUT]

The setup of NL2BT section 4.2: an initial library of the primitives and four
hierarchical skills taught earlier (``examples/dialogues/volunteers/setup.txt``:
``transfer``, ``pick_up``, ``put``, ``stage``), then five volunteers who each
teach NL2BT tasks 1-3 in their own words (``vN_on.txt`` with the synonym
module, ``vN_off.txt`` with ``--no-synonyms``).  Every volunteer run starts
from a fresh copy of the initial library.  Each run is
``skillc teach --script F --world assembly --library DIR --seed S`` in a
subprocess, with an empty ``$SKILLC_HOME`` so that the NLU model and synonym
calibration shipped with skillc are used (not ``~/.skillc``).

Checks that every run exits 0 and that its three tasks succeeded with their
goals (``front_camera``, ``ffc``, ``sim_card``) passing; prints the stored
subtrees (``<BehaviorTree>`` elements of ``library.xml``) after each task per
volunteer and on average, how much fewer with the module, and the synonym
questions the robot asked and the answers it got.  Exit 1 when a check fails.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DIALOGUES = ROOT / "examples" / "dialogues" / "volunteers"
VOLUNTEERS = ["v1", "v2", "v3", "v4", "v5"]
GOALS = ["front_camera", "ffc", "sim_card"]

TASK_RE = re.compile(
    r"^\s*\[task (?P<name>\S+) \((?:taught|called)\): (?P<status>[A-Z]+);"
    r"(?: goal (?P<goal>\w+): (?P<check>[A-Z]+) \(.*\);)? stored subtrees: (?P<n>\d+)\]$",
    re.M,
)
QUESTION_RE = re.compile(
    r"^robot> Synonymous skills detected: (?P<span>.+?) and (?P<cand>.+?)\. Do you mean", re.M
)


@dataclass
class Run:
    volunteer: str
    mode: str
    code: int
    subtrees: list[int] = field(default_factory=list)
    tasks: list[str] = field(default_factory=list)
    questions: list[tuple[str, str, str]] = field(default_factory=list)
    """(span, candidate, answer) of each Confirm Synonym question."""
    problems: list[str] = field(default_factory=list)
    taught: int = 0
    """Taught skills and tasks in the library at the end (the initial ones included)."""
    aliases: int = 0


def skillc(*args: str, home: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "SKILLC_HOME": home}
    code = "from skillc.compiler.cli import main; main()"
    return subprocess.run(
        [sys.executable, "-c", code, *args], capture_output=True, text=True, env=env, check=False
    )


def teach(script: Path, library: Path, seed: int, home: str, *extra: str):
    return skillc(
        "teach",
        "--script",
        str(script),
        "--world",
        "assembly",
        "--library",
        str(library),
        "--seed",
        str(seed),
        *extra,
        home=home,
    )


def parse(volunteer: str, mode: str, proc: subprocess.CompletedProcess[str]) -> Run:
    out = proc.stdout
    run = Run(volunteer, mode, proc.returncode)
    for m in TASK_RE.finditer(out):
        run.subtrees.append(int(m["n"]))
        run.tasks.append(f"{m['name']}: {m['status']}, goal {m['goal']} {m['check']}")
        i = len(run.subtrees) - 1
        want = GOALS[i] if i < len(GOALS) else None
        if m["status"] != "SUCCESS" or m["goal"] != want or m["check"] != "PASS":
            run.problems.append(f"task {i + 1}: {run.tasks[-1]} (want goal {want} PASS)")
    if len(run.subtrees) != 3:
        run.problems.append(f"{len(run.subtrees)} tasks finished, want 3")
    if proc.returncode != 0:
        run.problems.append(f"exit {proc.returncode}: {proc.stderr.strip()[-300:]}")
    lines = out.splitlines()
    for i, line in enumerate(lines):
        q = QUESTION_RE.match(line)
        if q:
            answer = next((x[5:].strip() for x in lines[i + 1 :] if x.startswith("you> ")), "")
            run.questions.append((q["span"], q["cand"], answer))
    end = re.search(
        r"^stored subtrees: \d+ \(taught skills and tasks: (\d+), aliases: (\d+)\)", out, re.M
    )
    if end:
        run.taught, run.aliases = int(end.group(1)), int(end.group(2))
    if "Sorry, I don't understand" in out:
        run.problems.append("an utterance was not understood (UNK)")
    return run


def pct(off: float, on: float) -> str:
    return f"{100 * (off - on) / off:.1f} %" if off else "-"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0, help="world seed of every run (default 0)")
    ap.add_argument("--jobs", type=int, default=2, help="runs in parallel (default 2)")
    ap.add_argument("--keep", type=Path, default=None, help="keep libraries and logs in DIR")
    ap.add_argument("--json", type=Path, default=None, help="write the results as JSON")
    args = ap.parse_args()

    work = Path(tempfile.mkdtemp(prefix="bench_synonyms_")) if args.keep is None else args.keep
    work.mkdir(parents=True, exist_ok=True)
    home = tempfile.mkdtemp(prefix="skillc_home_")  # empty: the shipped model and calibration
    init = work / "init_lib"
    shutil.rmtree(init, ignore_errors=True)
    setup = teach(DIALOGUES / "setup.txt", init, args.seed, home, "--no-synonyms")
    (work / "setup.log").write_text(setup.stdout + setup.stderr)
    init_match = re.search(r"^stored subtrees: (\d+) \(", setup.stdout, re.M)
    if setup.returncode != 0 or not init_match:
        print(f"setup failed (exit {setup.returncode}):\n{setup.stdout}\n{setup.stderr}")
        return 1
    initial = int(init_match.group(1))
    init_taught = int(re.search(r"taught skills and tasks: (\d+)", setup.stdout).group(1))

    def one(job: tuple[str, str]) -> Run:
        volunteer, mode = job
        lib = work / f"{volunteer}_{mode}"
        shutil.rmtree(lib, ignore_errors=True)
        shutil.copytree(init, lib)
        extra = ("--no-synonyms",) if mode == "off" else ()
        proc = teach(DIALOGUES / f"{volunteer}_{mode}.txt", lib, args.seed, home, *extra)
        (work / f"{volunteer}_{mode}.log").write_text(proc.stdout + proc.stderr)
        return parse(volunteer, mode, proc)

    def missed(run: Run, confirmed: int) -> str:
        # Aliases come from confirmed questions or from merging a word that was taught step
        # by step with the same steps as a known skill; extra taught skills are words kept
        # as trees of their own (beyond the initial skills and the three tasks).
        merged = run.aliases - confirmed
        trees = run.taught - init_taught - 3
        return f"{merged} / {trees}"

    jobs = [(v, m) for v in VOLUNTEERS for m in ("on", "off")]
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        runs = {(r.volunteer, r.mode): r for r in pool.map(one, jobs)}

    print(
        f"initial library: {initial} stored subtrees (setup.txt); world seed {args.seed} "
        f"for every run; shipped NLU model and synonym calibration (empty $SKILLC_HOME)\n"
    )
    print(
        "| volunteer | w/o Syn. task 1/2/3 | w/ Syn. task 1/2/3 | questions asked | "
        "confirmed | missed (taught, merged / kept as a tree) | runs |"
    )
    print("|---|---|---|---|---|---|---|")
    for v in VOLUNTEERS:
        on, off = runs[(v, "on")], runs[(v, "off")]
        ok = "PASS" if not on.problems and not off.problems else "FAIL"
        yes = sum(a in ("yes",) for _s, _c, a in on.questions)
        asked = "; ".join(f"{s}→{c} ({a})" for s, c, a in on.questions) or "none"
        print(
            f"| {v} | {' / '.join(map(str, off.subtrees))} | {' / '.join(map(str, on.subtrees))}"
            f" | {len(on.questions)}: {asked} | {yes} | {missed(on, yes)} | {ok} |"
        )
    print()
    print("| after | w/o Syn. (mean) | w/ Syn. (mean) | fewer by |")
    print("|---|---|---|---|")
    complete = [
        v
        for v in VOLUNTEERS
        if len(runs[(v, "on")].subtrees) == 3 and len(runs[(v, "off")].subtrees) == 3
    ]
    for t in range(3):
        if not complete:
            break
        off_m = sum(runs[(v, "off")].subtrees[t] for v in complete) / len(complete)
        on_m = sum(runs[(v, "on")].subtrees[t] for v in complete) / len(complete)
        print(f"| task {t + 1} | {off_m:.1f} | {on_m:.1f} | {pct(off_m, on_m)} |")
    total_q = sum(len(runs[(v, "on")].questions) for v in VOLUNTEERS)
    total_yes = sum(a == "yes" for v in VOLUNTEERS for _s, _c, a in runs[(v, "on")].questions)
    print(
        f"\nsynonym questions: {total_q} asked, {total_yes} confirmed, {total_q - total_yes} denied"
    )
    problems = [(k, p) for k, r in runs.items() for p in r.problems]
    for (v, m), p in problems:
        print(f"FAIL {v}_{m}: {p}")
    print(f"\nlibraries and logs: {work}")
    if args.json:
        args.json.write_text(
            json.dumps(
                {"initial": initial, "seed": args.seed, "runs": [asdict(r) for r in runs.values()]},
                indent=1,
            )
        )
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
