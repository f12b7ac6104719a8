"""``skillc plan``: an instruction → a checked plan over a skill library (Fast Learner).

``skillc plan "INSTRUCTION" --library FILE … -o OUT.skill`` runs the Decider
(a language model backend), the Critic (type check, dry run, simulator and
goal) and, with ``--learn NAME``, the Learner.  ``skillc plan eval SUITE``
evaluates a suite of instructions.  The last stdout line is a JSON summary.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import click

from ...fileio import write_atomically
from .options import backend_options, make_backend


class _DefaultToMake(click.Group):
    """``skillc plan ARGS`` means ``skillc plan make ARGS`` unless ARGS names a subcommand."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        if args and args[0] not in self.commands and args[0] not in ("-h", "--help"):
            args = ["make", *args]
        return super().parse_args(ctx, args)


@click.group("plan", cls=_DefaultToMake)
def plan_group() -> None:
    """Plan an instruction with a language model over a skill library.

    `skillc plan "INSTRUCTION" --library FILE ...` (the `make` subcommand) asks
    the Decider, checks the answer with the Critic and writes the plan.

    \b
    Examples:
      skillc plan "assemble the FFC" --library examples/transfer.skill \\
          --backend replay --replay examples/plans/transcripts.jsonl -o p.skill
      skillc plan eval examples/suites/assembly.jsonl --world assembly --seeds 0-2 \\
          --backend replay --replay examples/plans/transcripts.jsonl
    """


@plan_group.command("make")
@click.argument("instruction")
@click.option("--library", "libraries", multiple=True, required=True,
              type=click.Path(path_type=Path, dir_okay=False), help="a library .skill file")
@click.option("--world", default=None, help="run the plan in this world (assembly, metaworld:T)")
@click.option("--goal", default=None, help="check this goal after the run")
@click.option("--seed", type=int, default=0, show_default=True, help="the world's seed")
@click.option("--option", "world_options", multiple=True, metavar="KEY=VALUE",
              help="a world option, as skillc run --option (repeatable)")
@click.option("--learn", "learn_name", default=None, metavar="NAME",
              help="store the plan as skill NAME in the (first) library file")
@click.option("-o", "--output", type=click.Path(path_type=Path, dir_okay=False),
              help="write the plan here (atomically)")
@backend_options
def make_command(instruction: str, libraries: tuple[Path, ...], world: str | None,
                 goal: str | None, seed: int, world_options: tuple[str, ...],
                 learn_name: str | None, output: Path | None, **kw: Any) -> None:
    """Plan INSTRUCTION over the --library files; write a checked plan to -o."""
    from skillc.runtime.worlds.options import parse_options

    from .backends import BackendError
    from .pipeline import Library, PlanError, plan, source_for

    if goal is not None and world is None:
        raise click.UsageError("--goal needs --world")
    try:
        options = parse_options(world_options)
    except ValueError as exc:
        raise click.BadParameter(str(exc), param_hint="'--option'") from None
    try:
        library = Library.load(libraries)
        backend = make_backend(kw)
    except (PlanError, BackendError) as exc:
        click.echo(str(exc).rstrip(), err=True)
        sys.exit(1)
    out = plan(instruction, library, backend, world=world, goal=goal, seed=seed, options=options,
               max_repairs=kw["max_repairs"], structured=kw["structured"] != "off")
    for problem in out.problems if not out.ok else []:
        click.echo(f"plan: {problem.render()}", err=True)
    if out.detail:
        click.echo(f"note: {out.detail}", err=True)
    if out.ok and out.source is not None:
        text = out.source if output is None else source_for(out.source, library, output)
        if output is None:
            click.echo(text, nl=False)
        else:
            write_atomically(output, text.encode("utf-8"))
        if learn_name is not None:
            _learn(learn_name, out.source, library, instruction)
    click.echo(json.dumps(out.summary()))
    sys.exit(0 if out.ok else 1)


def _learn(name: str, source: str, library: Any, instruction: str) -> None:
    from ...frontends.plan import parse_answer
    from .learner import LearnError, learn

    parsed = parse_answer(source, library.imports)
    task = parsed.task
    if task is None:  # cannot happen: the source passed the Critic
        raise click.ClickException("the plan has no task to learn")
    try:
        learned = learn(name, task, library.scope, library.files[0], instruction,
                        library.include)
    except LearnError as exc:
        click.echo(f"learn: {exc}", err=True)
        sys.exit(1)
    what = f"alias of {learned.alias_of}" if learned.alias_of else learned.signature
    click.echo(f"learned: [{learned.level}] {what} in {learned.source} (and {learned.xml})",
               err=True)


@plan_group.command("train")
@click.option("--library", "libraries", multiple=True, type=click.Path(path_type=Path),
              default=("examples/transfer.skill",), show_default=True, help="library .skill files")
@click.option("--tasks", "task_files", multiple=True, type=click.Path(path_type=Path),
              default=("examples/plans/training_tasks.skill",), show_default=True,
              help=".skill files whose tasks are decomposition examples")
@click.option("--pairs", type=click.IntRange(8, 100_000), default=600, show_default=True)
@click.option("--epochs", type=click.IntRange(1, 50), default=2, show_default=True)
@click.option("--threads", type=click.IntRange(1, 64), default=1, show_default=True)
@click.option("--seed", type=int, default=0, show_default=True)
@click.option("-o", "--output", type=click.Path(path_type=Path, file_okay=False),
              help="where to save the adapter (default $SKILLC_HOME/plan-model/adapter)")
def train_command(libraries: tuple[Path, ...], task_files: tuple[Path, ...], pairs: int,
                  epochs: int, threads: int, seed: int, output: Path | None) -> None:
    """LoRA-tune the local model on synthetic instruction -> plan pairs from the library."""
    from ... import api, ir
    from .local import model_home
    from .pipeline import Library, PlanError
    from .train import synthetic_pairs, train

    try:
        library = Library.load(libraries)
    except PlanError as exc:
        raise click.ClickException(str(exc)) from None
    tasks: list[ir.Skill] = []
    for path in task_files:
        checked = api.check_path(path)
        if not checked.ok or checked.program is None:
            raise click.ClickException(checked.render())
        # Each parameterless skill (or task) of the file is one training task.
        tasks += [d for d in checked.program.root_module.decls
                  if isinstance(d, ir.Skill) and not d.params]
    data = synthetic_pairs(library.scope, tasks, pairs, seed)
    out = output or model_home() / "adapter"
    steps = epochs * ((len(data) + 7) // 8)
    with click.progressbar(length=steps, label="training", file=sys.stderr) as bar:
        def progress(n: int, loss: float) -> None:
            bar.label = f"training (loss {loss:.3f})"
            bar.update(n)

        report = train(data, out, threads=threads, epochs=epochs, progress=progress)
    click.echo(f"adapter: {out}", err=True)
    click.echo(json.dumps(report))


from .eval import eval_command  # noqa: E402 - the subcommand module imports this one's helpers

plan_group.add_command(eval_command, "eval")
