"""``skillc plan eval SUITE.jsonl``: plan every task of a suite over seeds, and score it.

Each suite line is ``{"id", "instruction", "goal"}`` (optionally ``"options"``:
world options such as ``{"sim_card_face_down": true}``).  The table has, per
task: valid, type-checked and dry-run answers, goal successes over the seeds,
mean repairs and seconds per plan; the last stdout line is the JSON summary.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click

from .options import backend_options, make_backend


@dataclass(frozen=True)
class Task:
    """One suite line."""

    id: str
    instruction: str
    goal: str | None
    options: dict[str, Any]


MAX_SUITE_LINES = 10_000


def read_suite(path: Path) -> list[Task]:
    """The tasks of a JSONL suite (raises click.ClickException on a bad line)."""
    tasks = []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        if number > MAX_SUITE_LINES:
            raise click.ClickException(f"{path}: more than {MAX_SUITE_LINES} lines")
        try:
            data = json.loads(line)
            task = Task(str(data["id"]), str(data["instruction"]),
                        None if data.get("goal") is None else str(data["goal"]),
                        dict(data.get("options", {})))
        except (ValueError, KeyError, TypeError) as exc:
            raise click.ClickException(f"{path}:{number}: not a suite line ({exc})") from None
        tasks.append(task)
    return tasks


def parse_seeds(text: str) -> list[int]:
    """``3`` or ``0-9`` (inclusive) or ``0,2,5``."""
    seeds: list[int] = []
    for part in text.split(","):
        a, sep, b = part.partition("-")
        try:
            seeds.extend(range(int(a), int(b) + 1) if sep else [int(a)])
        except ValueError:
            raise click.BadParameter(f"{text!r} is not N, A-B or a comma list") from None
    return seeds


def evaluate(tasks: list[Task], library: Any, backend: Any, world: str | None,
             seeds: list[int], max_repairs: int, structured: bool) -> list[dict[str, Any]]:
    """One row per (task, seed): the pipeline's summary plus the task id and seed."""
    from .pipeline import plan

    rows = []
    for task in tasks:
        for seed in seeds:
            out = plan(task.instruction, library, backend, world=world,
                       goal=task.goal if world else None, seed=seed, options=task.options,
                       max_repairs=max_repairs, structured=structured)
            rows.append(dict(out.summary(), id=task.id, seed=seed, ok=out.ok))
    return rows


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The suite's rates (over every task × seed run)."""
    n = max(len(rows), 1)

    def rate(key: str) -> float:
        return round(sum(1 for r in rows if r[key]) / n, 4)

    return {
        "tasks": len({r["id"] for r in rows}),
        "runs": len(rows),
        "success_rate": rate("ok"),
        "valid_rate": rate("valid"),
        "typecheck_rate": rate("typechecked"),
        "dry_run_rate": rate("dry_run"),
        "mean_repairs": round(sum(r["repairs"] for r in rows) / n, 3),
        "seconds_per_plan": round(sum(r["seconds"] for r in rows) / n, 3),
    }


def table(rows: list[dict[str, Any]]) -> str:
    """A text table, one line per task (counts over its seeds)."""
    ids = list(dict.fromkeys(r["id"] for r in rows))
    lines = [f"{'task':<24} {'valid':>6} {'typed':>6} {'dry':>6} {'goal':>6} {'repairs':>8} "
             f"{'s/plan':>7}"]
    for tid in ids:
        mine = [r for r in rows if r["id"] == tid]
        k = len(mine)

        def count(key: str, mine: list[dict[str, Any]] = mine, k: int = k) -> str:
            return f"{sum(1 for r in mine if r[key])}/{k}"

        repairs = sum(r["repairs"] for r in mine) / k
        seconds = sum(r["seconds"] for r in mine) / k
        lines.append(f"{tid:<24} {count('valid'):>6} {count('typechecked'):>6} "
                     f"{count('dry_run'):>6} {count('ok'):>6} {repairs:>8.2f} {seconds:>7.2f}")
    return "\n".join(lines)


@click.command("eval")
@click.argument("suite", type=click.Path(path_type=Path, dir_okay=False, exists=True))
@click.option("--library", "libraries", multiple=True, type=click.Path(path_type=Path),
              default=("examples/transfer.skill",), show_default=True, help="library .skill files")
@click.option("--world", default=None, help="run each plan in this world with its goal")
@click.option("--seeds", default="0", show_default=True, help="N, A-B or a comma list")
@click.option("--json-rows", is_flag=True, help="also print one JSON line per run")
@backend_options
def eval_command(suite: Path, libraries: tuple[Path, ...], world: str | None, seeds: str,
                 json_rows: bool, **kw: Any) -> None:
    """Plan every task of SUITE (JSONL) over --seeds; print a table and a JSON summary."""
    from .backends import BackendError
    from .pipeline import Library, PlanError

    try:
        library = Library.load(libraries)
        backend = make_backend(kw)
    except (PlanError, BackendError) as exc:
        click.echo(str(exc).rstrip(), err=True)
        sys.exit(1)
    rows = evaluate(read_suite(suite), library, backend, world, parse_seeds(seeds),
                    kw["max_repairs"], kw["structured"] != "off")
    if json_rows:
        for row in rows:
            click.echo(json.dumps(row))
    click.echo(table(rows))
    click.echo(json.dumps(summarise(rows)))

