"""Ordered minimisation for the fallback shape: earlier branches' states are don't-cares.

A ``fallback { sequence { check C1; A1 }, sequence { check C2; A2 }, …, Ak }``
runs the first branch whose condition holds.  So branch *j*'s condition must
hold on its class's region (ON), must not hold on the regions of the classes
*after* it (OFF), and may do anything on the regions of the classes *before*
it: those states never reach it (don't-cares).  The last branch needs no
condition at all.  The total size depends on the order of the branches, and
the cost of the branch at position *j* depends only on its class and on the
*set* of classes before it, so the best order is a dynamic programme over
subsets: ``k · 2^(k-1)`` minimisations for ``k`` classes (exact up to
:data:`EXACT_ORDER_LIMIT` classes and :data:`EXACT_ORDER_WORK`; beyond them
a greedy order, ``k²/2``: each next branch the one with the smallest condition).

The objective is fewest literals, then fewest cubes, then the order closest to
``preferred`` (the order the demonstrations first used the actions), so the
result is deterministic.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from ...logic import MinimizationTimeout, literal_count, minimize

EXACT_ORDER_LIMIT = 8
"""Up to this many classes the branch order is the best of all orders; beyond it, greedy."""

EXACT_ORDER_WORK = 20_000
"""The exact search also needs ``k · 2^(k-1) · cubes`` (minimisations times the cubes of the
regions) at most this; beyond it the greedy order is used.  A deterministic measure of the
work, not a clock (each minimisation runs Espresso three times, see :mod:`skillc.compiler.logic`):
7 actions over 10 demonstrated states (the SIM card task, work 4,480) take 0.1 s exactly; 8
over 35 (the flip task, 35,840) would take 0.4 s and 7 over a tree of 83 leaves 0.3 s, where
the greedy order costs 0.03 s and one literal more."""

Cover = list[str]
GiveUp = Callable[[int, MinimizationTimeout], None]


def ordered_covers(
    regions: dict[int, list[str]],
    n_vars: int,
    method: str,
    preferred: Sequence[int],
    *,
    time_limit: float | None = None,
    on_give_up: GiveUp | None = None,
    preferred_vars: frozenset[int] | None = None,
) -> tuple[list[int], dict[int, Cover]]:
    """The branch order and one cover per class, minimising the fallback's total literals.

    ``regions`` maps each class to its region (cubes over ``n_vars`` variables;
    the regions of different classes must not meet); ``preferred`` lists the
    classes in the order used to break ties.  The last class in the returned
    order gets the tautology (``'-' * n_vars``).  When the exact method gives
    up, Espresso's cover is used and ``on_give_up(class, exc)`` is called (once
    per class; that class's later minimisations use Espresso at once).

    With ``preferred_vars``, a branch's condition tests only those variables
    whenever they alone tell its ON-set from its OFF-set (the regions projected
    on them do not meet); the others (the action history) only where needed.
    """
    rank = {c: i for i, c in enumerate(preferred)}
    classes = sorted((c for c in regions if regions[c]), key=lambda c: (rank.get(c, len(rank)), c))
    k = len(classes)
    if k == 0:
        return [], {}
    memo: dict[tuple[int, int], Cover] = {}
    gave_up: set[int] = set()
    full = (1 << k) - 1

    def cover(j: int, before: int) -> Cover:
        """The cover of class ``classes[j]`` when the classes in bitmask ``before`` come first."""
        key = (j, before)
        known = memo.get(key)
        if known is not None:
            return known
        on = regions[classes[j]]
        off = [
            cube
            for i, c in enumerate(classes)
            if i != j and not before >> i & 1
            for cube in regions[c]
        ]
        if preferred_vars is not None and off:
            narrow_on, narrow_off = _project(on, preferred_vars), _project(off, preferred_vars)
            if not any(_meets(a, b) for a in narrow_on for b in narrow_off):
                on, off = narrow_on, narrow_off
        if not off:
            result = ["-" * n_vars]
        elif classes[j] in gave_up:
            # the exact method gave up on this class once: every later try would wait as long
            result = minimize(on, n_vars, "espresso", off=off)
        else:
            try:
                result = minimize(on, n_vars, method, off=off, time_limit=time_limit)
            except MinimizationTimeout as exc:
                if classes[j] not in gave_up and on_give_up is not None:
                    on_give_up(classes[j], exc)
                gave_up.add(classes[j])
                result = minimize(on, n_vars, "espresso", off=off)
        memo[key] = result
        return result

    def cost(c: Cover) -> tuple[int, int]:
        return (literal_count(c), sum(1 for cube in c if cube.count("-") < n_vars))

    work = k * (1 << (k - 1)) * sum(len(r) for r in regions.values())
    if k <= EXACT_ORDER_LIMIT and work <= EXACT_ORDER_WORK:
        # best[mask]: (literals, cubes, order) of the best way to place the classes in `mask` first
        best: dict[int, tuple[int, int, tuple[int, ...]]] = {0: (0, 0, ())}
        for mask in range(1, full + 1):
            candidates = []
            for j in range(k):
                if not mask >> j & 1:
                    continue
                lits, cubes, seq = best[mask ^ (1 << j)]
                dl, dc = cost(cover(j, mask ^ (1 << j)))
                candidates.append((lits + dl, cubes + dc, (*seq, j)))
            best[mask] = min(candidates)
        sequence = list(best[full][2])
    else:
        sequence = []
        placed = 0
        while placed != full:
            options = [j for j in range(k) if not placed >> j & 1]
            j = min(options, key=lambda i: (*cost(cover(i, placed)), i))
            sequence.append(j)
            placed |= 1 << j
    covers: dict[int, Cover] = {}
    before = 0
    for j in sequence:
        covers[classes[j]] = cover(j, before)
        before |= 1 << j
    return [classes[j] for j in sequence], covers


def _project(cubes: list[str], keep: frozenset[int]) -> list[str]:
    """The cubes with every variable outside ``keep`` made ``'-'`` (duplicates dropped)."""
    return sorted({"".join(ch if i in keep else "-" for i, ch in enumerate(c)) for c in cubes})


def _meets(a: str, b: str) -> bool:
    return all(x == "-" or y == "-" or x == y for x, y in zip(a, b, strict=True))
