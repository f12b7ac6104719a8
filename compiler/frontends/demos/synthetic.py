"""Synthetic teachers: random fallback policies over boolean features, and their demonstrations.

For measuring the learner against a policy whose size is known
(``benchmarks/bench_learning.py``, ``tests/learning``).  A :class:`Teacher` is
a fallback of DNF conditions over features ``f0 … f(n-1)``: the first branch
whose condition holds picks its action, the last action is the default.  Its
*minimal* size is computed exactly, not assumed: the best ordered fallback of
the teacher's whole truth table (Quine–McCluskey per branch, every branch order;
:func:`minimal_literals`).
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Sequence
from dataclasses import dataclass

from ... import ir
from ...logic import evaluate, literal_count
from .data import Demonstrations, Feature, Step
from .order import ordered_covers
from .pipeline import LearnResult


@dataclass(frozen=True, slots=True)
class Teacher:
    """A fallback policy: ``branches[i] = (action, cubes)`` in priority order; ``default`` last."""

    n_features: int
    n_actions: int
    branches: tuple[tuple[int, tuple[str, ...]], ...]
    default: int

    def act(self, state: Sequence[bool]) -> int:
        """The action the teacher takes in ``state``."""
        for action, cubes in self.branches:
            if evaluate(cubes, state):
                return action
        return self.default

    def literals(self) -> int:
        """Literals of the teacher's own conditions (the default branch has none)."""
        return sum(literal_count(cubes) for _a, cubes in self.branches)


def random_teacher(rng: random.Random, n_features: int, n_actions: int) -> Teacher:
    """A random fallback: per non-default action one or two terms of one to three literals.

    Redrawn until every action is taken somewhere (an earlier branch may shadow a later one).
    """
    while True:
        order = list(range(n_actions))
        rng.shuffle(order)
        branches = []
        for action in order[:-1]:
            cubes = []
            for _ in range(rng.choice((1, 1, 2))):
                size = rng.choice((1, 2, 2, 3))
                chars = ["-"] * n_features
                for f in rng.sample(range(n_features), size):
                    chars[f] = rng.choice("01")
                cubes.append("".join(chars))
            branches.append((action, tuple(sorted(set(cubes)))))
        teacher = Teacher(n_features, n_actions, tuple(branches), order[-1])
        taken = {teacher.act(s) for s in all_states(n_features)}
        if len(taken) == n_actions:
            return teacher


def all_states(n_features: int) -> list[tuple[bool, ...]]:
    """Every assignment of ``n_features`` booleans."""
    return list(itertools.product((False, True), repeat=n_features))


def minimal_literals(teacher: Teacher, method: str = "exact") -> int:
    """The fewest literals of any fallback (one branch per action) that equals the teacher everywhere.

    With ``exact`` (Quine–McCluskey, which minimises cubes first) the minimum up to ties in
    the number of cubes; with ``espresso`` an upper bound (fast from 10 features on).
    """
    # each action's region as disjoint cubes: its branch's cubes minus every earlier branch's
    regions: dict[int, list[str]] = {}
    taken: list[str] = []
    for action, cubes in teacher.branches:
        regions[action] = _difference(list(cubes), taken)
        taken.extend(cubes)
    regions[teacher.default] = _difference(["-" * teacher.n_features], taken)
    _order, covers = ordered_covers(regions, teacher.n_features, method, list(range(teacher.n_actions)),
                                    time_limit=None)
    return sum(literal_count(c) for c in covers.values())


def _difference(cubes: list[str], minus: list[str]) -> list[str]:
    """Cubes covering exactly the points of ``cubes`` outside every cube of ``minus`` (sharp)."""
    for b in minus:
        out: list[str] = []
        for a in cubes:
            if any(x != "-" and y != "-" and x != y for x, y in zip(a, b, strict=True)):
                out.append(a)  # disjoint: nothing to take away
                continue
            rest = a
            for i, y in enumerate(b):
                if y != "-" and rest[i] == "-":
                    out.append(rest[:i] + ("0" if y == "1" else "1") + rest[i + 1 :])
                    rest = rest[:i] + y + rest[i + 1 :]
        cubes = out
    return cubes


def demonstrations(teacher: Teacher, states: Sequence[Sequence[bool]], name: str = "synthetic") -> Demonstrations:
    """Demonstrations of ``teacher`` in ``states`` (10-step episodes, no final states)."""
    names = [f"f{i}()" for i in range(teacher.n_features)]
    actions = [f"a{i}()" for i in range(teacher.n_actions)]
    steps: list[Step] = []
    episodes: dict[int | str, list[Step]] = {}
    for k, bits in enumerate(states):
        label = actions[teacher.act(bits)]
        step = Step(k // 10, k % 10, dict(zip(names, map(bool, bits), strict=True)), label, k + 1)
        steps.append(step)
        episodes.setdefault(step.episode, []).append(step)
    features = {t: Feature(t, ir.Call(t[:-2]), False) for t in sorted(names)}
    decls: list[ir.Decl] = [ir.LeafDecl("condition", t[:-2]) for t in sorted(names)]
    decls += [ir.LeafDecl("action", a[:-2]) for a in actions]
    return Demonstrations(
        path=f"<{name}>",
        steps=steps,
        episodes=episodes,
        features=features,
        actions={a: ir.Call(a[:-2]) for a in actions},
        imports=(),
        declarations=tuple(decls),
        scope=None,
        param_types={d.name: () for d in decls if isinstance(d, ir.LeafDecl)},
    )


def fallback_choice(result: LearnResult, state: Sequence[bool]) -> str | None:
    """The action label the learned fallback (its covers, in branch order) takes in a world state.

    ``state`` gives the world features ``f0 …`` in order (no history); None when no branch holds.
    """
    assert result.rules is not None and result.space is not None
    row = [0.0] * len(result.space.columns)
    for i, column in enumerate(result.space.columns):
        if column.history is None:
            row[i] = 1.0 if state[int(column.text[1:-2])] else 0.0
    point = [p.holds(row) for p in result.variables]
    for index in result.order:
        if result.dnfs.get(index) and evaluate(result.dnfs[index], point):
            return result.rules.classes[index]
    return None


def sample_states(rng: random.Random, n_features: int, n_steps: int) -> list[tuple[bool, ...]]:
    """``n_steps`` uniformly random states."""
    return [tuple(rng.random() < 0.5 for _ in range(n_features)) for _ in range(n_steps)]
