"""Parse latency and throughput of the trained NLU model; synonym scoring latency.

Usage: python benchmarks/bench_nlu.py [--model DIR] [--n 200] [--threads 1]

Needs the nlu extra; uses the model `parse` would (yours from `skillc nlu
train`, else the shipped one).  Prints the median time of one `parse` (what a teaching dialogue waits for per utterance),
the throughput of `parse_many` in batches of 64, and the median time of one
synonym query against five candidates.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import torch
from skillc.compiler.frontends.nlu import load_parser, load_synonym_model
from skillc.compiler.frontends.nlu.data import generate


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", type=Path, default=None)
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    texts = [e.text for e in generate(seed=0).test[: args.n]]

    start = time.perf_counter()
    parser = load_parser(args.model)
    print(f"load model: {time.perf_counter() - start:.2f} s")
    parser.parse(texts[0])  # warm up
    single = []
    for text in texts[:50]:
        t = time.perf_counter()
        parser.parse(text)
        single.append(time.perf_counter() - t)
    print(f"parse (one utterance): median {statistics.median(single) * 1e3:.1f} ms")
    t = time.perf_counter()
    parser.parse_many(texts)
    dt = time.perf_counter() - t
    print(f"parse_many ({len(texts)} utterances): {len(texts) / dt:.0f} utterances/s")

    syn = load_synonym_model()
    candidates = ["pick", "transfer", "assemble", "OpenPump", "MoveTo"]
    times = []
    for _ in range(20):
        t = time.perf_counter()
        syn.scores("grab the sim card", "grab", candidates)
        times.append(time.perf_counter() - t)
    print(f"synonym scores (5 candidates): median {statistics.median(times) * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
