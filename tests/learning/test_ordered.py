"""Ordered minimisation for the fallback shape, and learning synthetic teachers of known size."""

from __future__ import annotations

import dataclasses
import itertools
import random
import statistics

import pytest
from skillc.compiler.backends.skill_source import format_cond
from skillc.compiler.frontends.demos import LearnOptions, Predicate, learn
from skillc.compiler.frontends.demos.order import ordered_covers
from skillc.compiler.frontends.demos.synthetic import (
    all_states,
    demonstrations,
    fallback_choice,
    minimal_literals,
    random_teacher,
    sample_states,
)
from skillc.compiler.logic import cover_contains, literal_count, minimize

from .conftest import random_demos, write

pytest.importorskip("sklearn")
pytest.importorskip("pyeda")


def _random_regions(rng: random.Random, n_vars: int, n_classes: int) -> dict[int, list[str]]:
    """Every point of n_vars variables given to one of n_classes classes."""
    regions: dict[int, list[str]] = {c: [] for c in range(n_classes)}
    for point in itertools.product("01", repeat=n_vars):
        regions[rng.randrange(n_classes)].append("".join(point))
    return regions


def _meets(a: str, b: str) -> bool:
    return all(x == "-" or y == "-" or x == y for x, y in zip(a, b, strict=True))


def _check_fallback(order: list[int], covers: dict[int, list[str]], regions: dict[int, list[str]]) -> None:
    """Each branch covers its class and no state of a later class; the last one is `true`."""
    for j, c in enumerate(order):
        assert all(cover_contains(covers[c], cube) for cube in regions[c])
        later = [cube for d in order[j + 1 :] for cube in regions[d]]
        assert not any(_meets(a, b) for a in covers[c] for b in later)
    assert covers[order[-1]] == ["-" * len(regions[order[-1]][0])]


@pytest.mark.parametrize("seed", range(6))
def test_the_order_is_the_best_of_all_orders(seed: int) -> None:
    rng = random.Random(seed)
    regions = _random_regions(rng, 4, rng.randint(2, 4))
    regions = {c: r for c, r in regions.items() if r}
    order, covers = ordered_covers(regions, 4, "espresso", sorted(regions))
    _check_fallback(order, covers, regions)
    total = sum(literal_count(c) for c in covers.values())
    best = min(
        sum(
            literal_count(minimize(regions[c], 4, "espresso",
                                   off=[x for d in perm[j + 1 :] for x in regions[d]]))
            for j, c in enumerate(perm[:-1])
        )
        for perm in itertools.permutations(sorted(regions))
    )
    assert total == best


def test_more_classes_than_the_exact_limit_use_a_greedy_order() -> None:
    rng = random.Random(3)
    regions = _random_regions(rng, 5, 10)
    regions = {c: r for c, r in regions.items() if r}
    assert len(regions) > 8
    order, covers = ordered_covers(regions, 5, "espresso", sorted(regions))
    assert sorted(order) == sorted(regions)
    _check_fallback(order, covers, regions)


def test_ties_keep_the_preferred_order() -> None:
    # two classes, each one literal: either order costs 1; the preferred one wins
    regions = {0: ["1"], 1: ["0"]}
    assert ordered_covers(regions, 1, "espresso", [1, 0])[0] == [1, 0]
    assert ordered_covers(regions, 1, "espresso", [0, 1])[0] == [0, 1]


def test_the_exact_method_gives_up_into_espresso() -> None:
    given_up: list[int] = []
    regions = _random_regions(random.Random(1), 6, 3)
    order, covers = ordered_covers(
        regions, 6, "exact", [0, 1, 2], time_limit=0.0, on_give_up=lambda c, exc: given_up.append(c)
    )
    _check_fallback(order, covers, regions)
    assert len(given_up) == len(set(given_up))


@pytest.mark.parametrize("seed", range(8))
def test_a_learned_fallback_acts_as_its_teacher_and_is_near_minimal(seed: int) -> None:
    rng = random.Random(seed)
    n_features, n_actions = rng.randint(6, 8), rng.randint(2, 4)
    teacher = random_teacher(rng, n_features, n_actions)
    states = sample_states(rng, n_features, 150)
    demos = demonstrations(teacher, states)
    ordered = learn(demos, LearnOptions(history=0))
    unordered = learn(demos, LearnOptions(history=0, ordered=False))
    for result in (ordered, unordered):
        assert all(fallback_choice(result, s) == f"a{teacher.act(s)}()" for s in states)

    def literals(result: object) -> int:
        return sum(literal_count(c) for c in result.dnfs.values())  # type: ignore[attr-defined]

    assert literals(ordered) <= literals(unordered)
    # at most a little over the teacher's minimal fallback, and the last branch has no check
    minimal = min(teacher.literals(), minimal_literals(teacher))
    assert literals(ordered) <= 2 * minimal + 2
    assert ordered.dnfs[ordered.order[-1]] == ["-" * len(ordered.variables)]


def test_on_average_within_a_quarter_of_the_minimal_size() -> None:
    ratios = []
    for seed in range(10):
        rng = random.Random(100 + seed)
        n_features, n_actions = rng.randint(6, 8), rng.randint(2, 4)
        teacher = random_teacher(rng, n_features, n_actions)
        result = learn(demonstrations(teacher, sample_states(rng, n_features, 200)), LearnOptions(history=0))
        minimal = min(teacher.literals(), minimal_literals(teacher))
        ratios.append(sum(literal_count(c) for c in result.dnfs.values()) / max(minimal, 1))
    assert statistics.mean(ratios) <= 1.25


def test_teacher_minimum_is_exact_on_small_teachers() -> None:
    rng = random.Random(7)
    teacher = random_teacher(rng, 5, 3)
    minimal = minimal_literals(teacher)
    assert minimal <= teacher.literals()
    # brute force: the fewest literals of any fallback of (exact) covers equal to the teacher
    regions: dict[int, list[str]] = {a: [] for a in range(3)}
    for s in all_states(5):
        regions[teacher.act(s)].append("".join("1" if b else "0" for b in s))
    brute = min(
        sum(literal_count(minimize(regions[c], 5, "exact", off=[x for d in perm[j + 1 :] for x in regions[d]]))
            for j, c in enumerate(perm[:-1]))
        for perm in itertools.permutations(range(3))
    )
    assert minimal == brute


def test_learning_is_deterministic_and_the_episode_keeps_its_final_condition(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from skillc.compiler.frontends.demos import learn_path

    path = write(tmp_path, random_demos(random.Random(5), 5, 3, 12))
    first = learn_path(path, LearnOptions(history=0))
    minimize(["10", "11"], 2)  # Espresso state left behind must not matter
    second = learn_path(path, LearnOptions(history=0))
    assert first.source == second.source and first.source is not None
    assert "until true" not in first.source


def test_conditions_factor_common_literals() -> None:
    rng = random.Random(2)
    teacher = random_teacher(rng, 6, 2)
    result = learn(demonstrations(teacher, sample_states(rng, 6, 100)), LearnOptions(history=0))
    assert result.vocab is not None
    vocab = dataclasses.replace(result.vocab, variables=tuple(Predicate(i) for i in range(3)))
    assert format_cond(vocab.dnf(["11-", "1-1"])) == "f0() and (f1() or f2())"
    assert format_cond(vocab.dnf(["110", "1-1", "0-0"])) == "f0() and (f1() and not f2() or f2()) or not f0() and not f2()"
    plain = dataclasses.replace(vocab, factor=False)
    assert format_cond(plain.dnf(["11-", "1-1"])) == "f0() and f1() or f0() and f2()"


@pytest.mark.parametrize("shape_seed", range(3))
def test_the_compiled_ordered_fallback_equals_the_decision_tree_everywhere(shape_seed: int) -> None:
    from skillc.compiler.apps.learn.verify import verify

    rng = random.Random(50 + shape_seed)
    teacher = random_teacher(rng, 6, 3)
    result = learn(demonstrations(teacher, sample_states(rng, 6, 80)), LearnOptions(history=0))
    report = verify(result)
    assert report.ok and report.exhaustive, report.summary()
