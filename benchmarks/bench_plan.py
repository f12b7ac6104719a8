"""Goal success of `skillc plan` on the assembly suite, per backend and configuration.

Usage: python benchmarks/bench_plan.py [--seeds 0-9] [--configs replay,local,...] [--threads 1]

Configurations (each over every task of examples/suites/assembly.jsonl × seeds):

* ``replay`` / ``replay-text`` — the shipped transcripts (structured / text answers
  of the scripted OpenAI-compatible server), with the Critic's repairs (3) and without (0);
* ``local`` — SmolLM2-135M-Instruct on the CPU: with and without the grammar mask,
  with and without the Critic's repairs, with the `skillc plan train` adapter
  ($SKILLC_HOME/plan-model/adapter) and without it.

The local model decodes greedily, so its answer depends only on its prompt: the
answers are cached per prompt across seeds (a seed changes the world, not the
prompt, unless the scene text changes).  BTGenBot-2's published figures
(Llama-3.2-1B, QLoRA, 52 tasks) are printed next to ours; they are *their*
numbers on *their* tasks, not a measurement here.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT.parent))

from skillc.compiler.apps.plan.backends import Completion, ReplayBackend, Request  # noqa: E402
from skillc.compiler.apps.plan.eval import evaluate, parse_seeds, read_suite, summarise  # noqa: E402
from skillc.compiler.apps.plan.pipeline import Library  # noqa: E402

BTGENBOT2 = [("BTGenBot-2 (Llama-3.2-1B, QLoRA), zero-shot", 0.9038),
             ("BTGenBot-2 (Llama-3.2-1B, QLoRA), one-shot", 0.9807)]


@dataclass
class Cached:
    """Answers per prompt (a deterministic backend answers a prompt once)."""

    inner: Any
    cache: dict[str, Completion] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return str(self.inner.name)

    def complete(self, request: Request) -> Completion:
        key = request.compact + "\x00" + json.dumps(request.messages[1:])
        if key not in self.cache:
            self.cache[key] = self.inner.complete(request)
        return self.cache[key]


def configs(names: list[str], threads: int) -> list[tuple[str, Any, int]]:
    out: list[tuple[str, Any, int]] = []
    plans = ROOT / "examples" / "plans"
    for name in names:
        if name == "replay":
            backend: Any = ReplayBackend(plans / "transcripts.jsonl")
            out += [("replay, structured, repairs", backend, 3),
                    ("replay, structured, no repairs", backend, 0)]
        elif name == "replay-text":
            backend = ReplayBackend(plans / "transcripts_text.jsonl")
            out += [("replay, text, repairs", backend, 3), ("replay, text, no repairs", backend, 0)]
        elif name.startswith("local"):
            # local[:trained|untrained][:grammar|nogrammar][:norepairs]; "local" = all four
            from skillc.compiler.apps.plan.local import LocalBackend, model_home

            parts = name.split(":")[1:]
            adapter = model_home() / "adapter"
            trained_opts = [p == "trained" for p in parts if p in ("trained", "untrained")] or [
                True, False]
            grammar_opts = [p == "grammar" for p in parts if p in ("grammar", "nogrammar")] or [
                True, False]
            repairs = 0 if "norepairs" in parts else 3
            for use in trained_opts:
                if use and not (adapter / "adapter_config.json").is_file():
                    print(f"note: no adapter in {adapter}: run skillc plan train", file=sys.stderr)
                    continue
                for grammar in grammar_opts:
                    b = Cached(LocalBackend(threads=threads, constrained=grammar,
                                            adapter=adapter if use else None,
                                            default_adapter=use))
                    label = (f"local {'trained' if use else 'untrained'}, "
                             f"{'grammar' if grammar else 'no grammar'}, "
                             f"{'repairs' if repairs else 'no repairs'}")
                    out.append((label, b, repairs))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--suite", type=Path, default=ROOT / "examples" / "suites" / "assembly.jsonl")
    ap.add_argument("--seeds", default="0-9")
    ap.add_argument("--configs", default="replay,replay-text,local")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--world", default="assembly")
    args = ap.parse_args()
    library = Library.load([ROOT / "examples" / "transfer.skill"])
    tasks = read_suite(args.suite)
    seeds = parse_seeds(args.seeds)
    rows = []
    for label, backend, repairs in configs(args.configs.split(","), args.threads):
        start = time.perf_counter()
        results = evaluate(tasks, library, backend, args.world, seeds, repairs, True)
        summary = summarise(results)
        stats = getattr(getattr(backend, "inner", None), "stats", None)
        summary["seconds"] = round(time.perf_counter() - start, 1)
        if stats and stats.get("tokens"):
            summary["tokens_per_s"] = round(stats["tokens"] / max(stats["seconds"], 1e-9), 2)
            summary["mask_ms_per_token"] = round(1000 * stats["mask_seconds"] / stats["tokens"], 2)
        rows.append((label, summary))
        print(f"{label:<36} success {summary['success_rate']:6.1%}  valid "
              f"{summary['valid_rate']:6.1%}  typed {summary['typecheck_rate']:6.1%}  "
              f"runs {summary['runs']}", flush=True)
    print()
    print(f"| suite {args.suite.stem}, seeds {args.seeds} | goal success | valid | type-checked |")
    print("|---|---|---|---|")
    for label, s in rows:
        print(f"| {label} | {s['success_rate']:.1%} | {s['valid_rate']:.1%} | "
              f"{s['typecheck_rate']:.1%} |")
    for label, rate in BTGENBOT2:
        print(f"| {label} (published, 52 tasks) | {rate:.2%} | | |")
    print(json.dumps({label: s for label, s in rows}))


if __name__ == "__main__":
    main()
