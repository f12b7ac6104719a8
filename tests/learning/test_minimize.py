"""The minimisers: every method keeps the function (ON covered, OFF avoided), exact is minimal."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from skillc.compiler.logic import (
    METHODS,
    MinimizationTimeout,
    cover_contains,
    evaluate,
    literal_count,
    minimize,
)

pytest.importorskip("pyeda")


@st.composite
def functions(draw: st.DrawFn) -> tuple[int, dict[tuple[int, ...], int]]:
    """A random incompletely specified function: point → 0 (off), 1 (on), 2 (don't care)."""
    n = draw(st.integers(min_value=1, max_value=6))
    points = list(itertools.product((0, 1), repeat=n))
    values = draw(st.lists(st.sampled_from((0, 1, 2)), min_size=len(points), max_size=len(points)))
    return n, dict(zip(points, values, strict=True))


def _cubes(f: dict[tuple[int, ...], int], value: int) -> list[str]:
    return ["".join(map(str, p)) for p, v in f.items() if v == value]


@settings(max_examples=150, deadline=None)
@given(functions(), st.sampled_from(METHODS), st.booleans())
def test_every_method_keeps_the_function(fn: tuple[int, dict[tuple[int, ...], int]], method: str, explicit_off: bool) -> None:
    n, f = fn
    on, off, dc = _cubes(f, 1), _cubes(f, 0), _cubes(f, 2)
    if explicit_off:
        cover = minimize(on, n, method, off=off)
    else:
        cover = minimize(on, n, method, dc=dc)
    for point, value in f.items():
        if value == 1:
            assert evaluate(cover, point), (method, cover, point)
        elif value == 0:
            assert not evaluate(cover, point), (method, cover, point)


@settings(max_examples=100, deadline=None)
@given(functions())
def test_exact_is_never_worse_than_espresso(fn: tuple[int, dict[tuple[int, ...], int]]) -> None:
    n, f = fn
    on, dc = _cubes(f, 1), _cubes(f, 2)
    exact = minimize(on, n, "exact", dc=dc)
    heuristic = minimize(on, n, "espresso", dc=dc)
    assert (len(exact), literal_count(exact)) <= (len(heuristic), literal_count(heuristic))


def test_examples() -> None:
    assert minimize(["10", "11"], 2) == ["1-"]
    assert minimize(["10", "11"], 2, "exact") == ["1-"]
    assert minimize(["10", "11"], 2, "none") == ["10", "11"]
    assert minimize([], 3) == []
    assert minimize(["---"], 3) == ["---"]
    assert minimize([""], 0) == [""]
    # x0 x1 + x0' x2 + x1 x2: the consensus term is redundant
    assert len(minimize(["11-", "0-1", "-11"], 3, "exact")) == 2


def test_cubes_are_checked() -> None:
    with pytest.raises(ValueError, match="not a cube"):
        minimize(["1x"], 2)
    with pytest.raises(ValueError, match="not a cube"):
        minimize(["1"], 2)
    with pytest.raises(ValueError, match="meets the OFF-set"):
        minimize(["1-"], 2, off=["11"])
    with pytest.raises(ValueError, match="unknown minimiser"):
        minimize(["1"], 1, "magic")


def test_exact_gives_up_on_too_many_variables() -> None:
    n = 40
    on = ["1" * i + "0" + "-" * (n - i - 1) for i in range(n)]
    with pytest.raises(MinimizationTimeout) as info:
        minimize(on, n, "exact")
    assert "2^40" in info.value.reason
    assert minimize(on, n, "espresso")  # the heuristic copes


def test_exact_gives_up_at_the_time_limit() -> None:
    n = 14
    # parity-like function: no two ON minterms merge, many primes after DC expansion
    on = ["".join(p) for p in itertools.product("01", repeat=n) if p.count("1") % 3 == 0]
    with pytest.raises(MinimizationTimeout) as info:
        minimize(on, n, "exact", time_limit=0.01)
    assert "time limit" in info.value.reason
    assert info.value.elapsed >= 0.01


def test_cover_contains() -> None:
    assert cover_contains(["1-", "0-"], "--")
    assert not cover_contains(["1-"], "--")
    assert cover_contains(["11", "10"], "1-")


def test_deterministic() -> None:
    on = ["1100", "1101", "0111", "1111", "0011"]
    assert minimize(on, 4) == minimize(list(reversed(on)), 4)
