"""The local backend's grammar mask and the training data (no model needed; fast)."""

from __future__ import annotations

from pathlib import Path

import pytest
from skillc.compiler import api, ir
from skillc.compiler.apps.plan.critic import typecheck
from skillc.compiler.apps.plan.local import PREFIX, LocalBackend
from skillc.compiler.apps.plan.pipeline import Library
from skillc.compiler.apps.plan.train import synthetic_pairs
from skillc.compiler.frontends.plan.grammar import PrefixChecker, plan_grammar, plan_parser

ROOT = Path(__file__).resolve().parents[2]


def test_mask_takes_the_most_likely_token_the_grammar_allows(library: Library) -> None:
    torch = pytest.importorskip("torch")
    backend = LocalBackend()
    backend._pieces = ["launch(", " transfer", "(", "ffc", "forward", ",", " platform", ")",
                       "\n", "}", "<eos>"]
    checker = PrefixChecker(plan_parser(library.scope, library.imports))
    text = PREFIX
    # the model prefers an undeclared skill, then a Direction where an Object goes: both masked
    preferences = [[0, 1], [2], [4, 3], [5], [6], [7], [9]]
    for wanted in preferences:
        logits = torch.full((len(backend._pieces),), -10.0)
        for rank, tid in enumerate(wanted):
            logits[tid] = 10.0 - rank
        tid = backend._choose(logits, text, checker, {10})
        assert tid == wanted[-1]
        text += backend._pieces[tid]
    assert checker.complete(text)
    assert typecheck('import "transfer" ' + text, library.include).ok


def test_end_of_text_only_when_the_plan_is_complete(library: Library) -> None:
    torch = pytest.importorskip("torch")
    backend = LocalBackend()
    backend._pieces = ["}", "<eos>"]
    checker = PrefixChecker(plan_parser(library.scope, library.imports))
    logits = torch.tensor([0.0, 5.0])
    assert backend._choose(logits, PREFIX, checker, {1}) is None  # `{ }` is no plan: nothing
    assert backend._choose(logits, PREFIX + "Move(up)\n}", checker, {1}) == 1


def test_synthetic_pairs_are_plans_of_the_library(library: Library) -> None:
    checked = api.check_path(ROOT / "examples" / "plans" / "training_tasks.skill")
    assert checked.program is not None
    tasks = [d for d in checked.program.root_module.decls if isinstance(d, ir.Skill)]
    parser = plan_parser(library.scope, library.imports)
    pairs = synthetic_pairs(library.scope, tasks, 60, seed=1)
    assert len({p.prompt for p in pairs}) > 40
    for pair in pairs:
        text = 'import "transfer"\n' + PREFIX + pair.answer
        parser.parse(text)
        assert "Instruction: " in pair.prompt
    assert plan_grammar(library.scope, library.imports).startswith("start:")
