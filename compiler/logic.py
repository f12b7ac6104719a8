"""Two-level logic minimisation: Espresso (pyeda), exact Quine–McCluskey, or none.

The one entry point is :func:`minimize`.  A boolean function of ``n_vars``
variables is given as a *cover*: a list of cubes, each a string with one
character per variable — ``'1'`` (the variable is true), ``'0'`` (false) or
``'-'`` (either).  ``"1-0"`` is ``x0 and not x2``; ``""`` (no variables) and
``"---"`` are the constant true.

>>> minimize(["10", "11"], 2, "espresso")
['1-']
>>> minimize(["10", "11"], 2, "none")
['10', '11']

Methods:

* ``espresso`` — UC Berkeley's heuristic minimiser (pyeda's C port): near
  minimal, fast on hundreds of variables.  The default.  (pyeda's port can
  return one of two covers depending on one bit of state that earlier calls
  leave behind; :func:`minimize` runs it so that it sees both and keeps the
  smaller, so the result is deterministic: see :func:`_espresso`.)
* ``exact`` — Quine–McCluskey: all prime implicants from the minterms, then a
  minimum cover (fewest cubes, then fewest literals) by branch and bound.
  Exponential; it gives up with :class:`MinimizationTimeout` when it runs
  past ``time_limit`` seconds or would have to enumerate more than
  :data:`MAX_MINTERMS` minterms.
* ``none`` — no minimisation: the input cubes, duplicates dropped (the
  paper's naive Algorithm 1 keeps every decision-tree path).

The function's don't-care set: with ``off=None`` the OFF-set is everything
outside ``cubes`` and ``dc``; with an explicit ``off`` every point in neither
``cubes`` nor ``off`` is a don't-care (``dc`` adds nothing then).  The
result ``R`` always satisfies ON ⊆ R and R ∩ OFF = ∅.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from typing import Any

Cube = str
"""One product term: a character per variable, ``'1'``, ``'0'`` or ``'-'``."""

METHODS: tuple[str, ...] = ("espresso", "exact", "none")
"""The minimisers :func:`minimize` knows."""

DEFAULT_TIME_LIMIT = 10.0
"""Seconds the exact method may take by default."""

MAX_MINTERMS = 1 << 22
"""The exact method gives up at once when a function has more minterms than this."""

__all__ = [
    "DEFAULT_TIME_LIMIT",
    "MAX_MINTERMS",
    "METHODS",
    "Cube",
    "MinimizationTimeout",
    "cover_contains",
    "evaluate",
    "literal_count",
    "minimize",
]


class MinimizationTimeout(Exception):
    """The exact minimiser gave up (time limit, or too many minterms to enumerate)."""

    def __init__(self, method: str, elapsed: float, limit: float | None, reason: str) -> None:
        super().__init__(f"{method} minimisation gave up after {elapsed:.2f} s: {reason}")
        self.method = method
        self.elapsed = elapsed
        self.limit = limit
        self.reason = reason


def _check_cubes(cubes: Iterable[str], n_vars: int, what: str) -> list[str]:
    out: list[str] = []
    for cube in cubes:
        if len(cube) != n_vars or cube.strip("01-"):
            raise ValueError(f"{what}: {cube!r} is not a cube over {n_vars} variables ('0', '1', '-')")
        out.append(cube)
    return out


def evaluate(cubes: Iterable[Cube], point: Sequence[bool]) -> bool:
    """Whether the cover is true at ``point`` (one bool per variable)."""
    return any(
        all(c == "-" or (c == "1") == bool(point[i]) for i, c in enumerate(cube)) for cube in cubes
    )


def literal_count(cubes: Iterable[Cube]) -> int:
    """The number of literals (non-``'-'`` characters) of a cover."""
    return sum(len(cube) - cube.count("-") for cube in cubes)


def _intersects(a: Cube, b: Cube) -> bool:
    return all(x == "-" or y == "-" or x == y for x, y in zip(a, b, strict=True))


def cover_contains(cover: Iterable[Cube], cube: Cube) -> bool:
    """Whether every point of ``cube`` satisfies ``cover`` (exact; recursive splitting)."""
    cover = [c for c in cover if _intersects(c, cube)]
    if not cover:
        return False
    for c in cover:
        if all(x == "-" or x == y for x, y in zip(c, cube, strict=True)):
            return True
    # split on the first variable some cube constrains where ``cube`` does not
    for i, ch in enumerate(cube):
        if ch == "-" and any(c[i] != "-" for c in cover):
            lo = cube[:i] + "0" + cube[i + 1 :]
            hi = cube[:i] + "1" + cube[i + 1 :]
            return cover_contains(cover, lo) and cover_contains(cover, hi)
    return False  # pragma: no cover - unreachable: some cube would contain ``cube``


def minimize(
    cubes: Iterable[Cube],
    n_vars: int,
    method: str = "espresso",
    *,
    off: Iterable[Cube] | None = None,
    dc: Iterable[Cube] = (),
    time_limit: float | None = DEFAULT_TIME_LIMIT,
) -> list[Cube]:
    """A minimised cover of the function whose ON-set is ``cubes`` (see the module docstring).

    ``method`` is ``espresso``, ``exact`` or ``none``; ``time_limit`` (seconds,
    None for no limit) bounds the exact method, which raises
    :class:`MinimizationTimeout` when it gives up.  The result is sorted
    (``none`` keeps the input order) and deterministic.
    """
    if method not in METHODS:
        raise ValueError(f"unknown minimiser {method!r}; known: {', '.join(METHODS)}")
    on = list(dict.fromkeys(_check_cubes(cubes, n_vars, "ON-set")))
    off_list = None if off is None else list(dict.fromkeys(_check_cubes(off, n_vars, "OFF-set")))
    dc_list = list(dict.fromkeys(_check_cubes(dc, n_vars, "DC-set")))
    if off_list is not None:
        for a in on:
            for b in off_list:
                if _intersects(a, b):
                    raise ValueError(f"the ON-set cube {a} meets the OFF-set cube {b}")
    if method == "none" or not on:
        return on
    if n_vars == 0:
        return [""]
    if method == "espresso":
        return _espresso(on, n_vars, off_list, dc_list)
    return _quine_mccluskey(on, n_vars, off_list, dc_list, time_limit)


# --------------------------------------------------------------------------- espresso

_PC = {"0": 1, "1": 2, "-": 3}
_PC_BACK = {1: "0", 2: "1", 3: "-"}

ESPRESSO_CONFIG: dict[str, bool] = {
    "single_expand": False,
    "remove_essential": False,
    "force_irredundant": False,
    "unwrap_onset": False,
    "recompute_onset": False,
    "use_super_gasp": False,
    "skip_make_sparse": False,
}
"""Espresso's options, set before every run (they are process-wide; these are its defaults)."""


def _flip_reduce_order(esp: Any) -> None:
    """Run Espresso once on a one-cube function: exactly one ``reduce`` step, one flip."""
    esp.espresso(1, 1, [((2,), (1,))], intype=esp.FTYPE)


def _espresso(on: list[Cube], n_vars: int, off: list[Cube] | None, dc: list[Cube]) -> list[Cube]:
    from pyeda.boolalg import espresso as esp

    def pc(cube: Cube) -> tuple[int, ...]:
        return tuple(_PC[c] for c in cube)

    # sorted input: the heuristic's result then does not depend on the order of the cubes
    cover: list[tuple[tuple[int, ...], tuple[int, ...]]] = [(pc(c), (1,)) for c in sorted(on)]
    if off is not None:
        cover.extend((pc(c), (0,)) for c in sorted(off))
        intype = esp.FTYPE | esp.RTYPE
    else:
        cover.extend((pc(c), (2,)) for c in sorted(dc))
        intype = esp.FTYPE | esp.DTYPE if dc else esp.FTYPE
    # pyeda 0.29's Espresso keeps one bit of state between calls: `static bool toggle` in
    # reduce.c, flipped by every `reduce` step, picks one of two cube orders for the next one.
    # So a function can give one cover or another depending on every Espresso call made
    # earlier in the process.  The result is a function of the input and that bit; runs
    # X, X, flip, X see both values of it (if the first X flips it an even number of times,
    # the second X starts like the first, and the one-step flip gives the other value), and
    # the smallest cover (fewest cubes, then literals, then text) is the same whatever ran
    # before.  The options are process-wide too (pyeda's `espresso_exprs` changes them).
    esp.set_config(**ESPRESSO_CONFIG)
    results = []
    for flip in (False, False, True):
        if flip:
            _flip_reduce_order(esp)
        found = esp.espresso(n_vars, 1, cover, intype=intype)
        results.append(sorted("".join(_PC_BACK[v] for v in inputs) for inputs, _ in found))
    return min(results, key=lambda r: (len(r), literal_count(r), r))


# --------------------------------------------------------------------------- Quine–McCluskey


class _Clock:
    def __init__(self, limit: float | None) -> None:
        self.start = time.perf_counter()
        self.limit = limit
        self.ticks = 0

    def elapsed(self) -> float:
        return time.perf_counter() - self.start

    def check(self, what: str) -> None:
        self.ticks += 1
        if self.limit is not None and self.ticks % 1024 == 0 and self.elapsed() > self.limit:
            raise MinimizationTimeout(
                "exact", self.elapsed(), self.limit, f"the time limit of {self.limit:g} s ran out ({what})"
            )


def _minterms(cube: Cube, support: list[int]) -> list[int]:
    """The minterms of ``cube`` projected on ``support`` (bit j = variable support[j])."""
    base = 0
    free: list[int] = []
    for j, var in enumerate(support):
        ch = cube[var]
        if ch == "1":
            base |= 1 << j
        elif ch == "-":
            free.append(j)
    out = [base]
    for j in free:
        bit = 1 << j
        out.extend([m | bit for m in out])
    return out


def _quine_mccluskey(
    on: list[Cube], n_vars: int, off: list[Cube] | None, dc: list[Cube], time_limit: float | None
) -> list[Cube]:
    clock = _Clock(time_limit)
    relevant = [*on, *(off or []), *dc]
    support = [i for i in range(n_vars) if any(c[i] != "-" for c in relevant)]
    s = len(support)
    if (1 << s) > MAX_MINTERMS:
        raise MinimizationTimeout(
            "exact",
            clock.elapsed(),
            time_limit,
            f"the function depends on {s} variables: Quine–McCluskey would enumerate up to 2^{s} minterms "
            f"(limit 2^{MAX_MINTERMS.bit_length() - 1})",
        )
    on_set: set[int] = set()
    for cube in on:
        on_set.update(_minterms(cube, support))
        clock.check("expanding the ON-set")
    care_dc: set[int] = set()
    if off is not None:
        off_set: set[int] = set()
        for cube in off:
            off_set.update(_minterms(cube, support))
        care_dc = set(range(1 << s)) - on_set - off_set
    else:
        for cube in dc:
            care_dc.update(_minterms(cube, support))
        care_dc -= on_set
    primes = _primes(on_set | care_dc, s, clock)
    chosen = _min_cover(sorted(on_set), primes, s, clock)
    out = []
    for value, mask in chosen:
        chars = ["-"] * n_vars
        for j, var in enumerate(support):
            if not mask >> j & 1:
                chars[var] = "1" if value >> j & 1 else "0"
        out.append("".join(chars))
    return sorted(out)


def _primes(points: set[int], s: int, clock: _Clock) -> list[tuple[int, int]]:
    """All prime implicants (value, dash-mask) of the minterm set ``points`` (tabular QM)."""
    primes: list[tuple[int, int]] = []
    level: dict[int, set[int]] = {0: set(points)}  # mask -> values (value has 0 at mask bits)
    while level:
        nxt: dict[int, set[int]] = {}
        for mask, values in level.items():
            merged: set[int] = set()
            for v in values:
                clock.check("generating prime implicants")
                for b in range(s):
                    bit = 1 << b
                    if mask & bit or v & bit:
                        continue
                    if v | bit in values:
                        nxt.setdefault(mask | bit, set()).add(v)
                        merged.add(v)
                        merged.add(v | bit)
            primes.extend((v, mask) for v in values if v not in merged)
        level = nxt
    return primes


def _min_cover(
    on: list[int], primes: list[tuple[int, int]], s: int, clock: _Clock
) -> list[tuple[int, int]]:
    """A minimum set of primes covering every ON minterm: fewest cubes, then fewest literals."""
    if not on:
        return []
    index = {m: i for i, m in enumerate(on)}
    full = (1 << len(on)) - 1
    covers: list[int] = []
    for value, mask in primes:
        bits = 0
        free = [b for b in range(s) if mask >> b & 1]
        pts = [value]
        for b in free:
            pts.extend([p | 1 << b for p in pts])
        for p in pts:
            i = index.get(p)
            if i is not None:
                bits |= 1 << i
        clock.check("building the prime implicant chart")
        covers.append(bits)
    cost = [1000 + (s - bin(mask).count("1")) for _value, mask in primes]
    candidates = [i for i in range(len(primes)) if covers[i]]
    # which primes cover each minterm
    by_minterm: list[list[int]] = [[] for _ in on]
    for i in candidates:
        bits = covers[i]
        while bits:
            low = bits & -bits
            by_minterm[low.bit_length() - 1].append(i)
            bits ^= low
    chosen: list[int] = []
    covered = 0
    # essential primes
    for options in by_minterm:
        if len(options) == 1 and options[0] not in chosen:
            chosen.append(options[0])
            covered |= covers[options[0]]
    best: list[list[int]] = [[]]
    best_cost = [float("inf")]

    def greedy(cov: int, picked: list[int]) -> list[int]:
        picked = list(picked)
        while cov != full:
            i = max(candidates, key=lambda k: (bin(covers[k] & ~cov).count("1") * 1000 - cost[k], -k))
            picked.append(i)
            cov |= covers[i]
        return picked

    initial = greedy(covered, chosen)
    best[0] = initial
    best_cost[0] = sum(cost[i] for i in initial)

    def search(cov: int, picked: list[int], spent: int) -> None:
        clock.check("searching for a minimum cover")
        if spent >= best_cost[0]:
            return
        if cov == full:
            best[0] = list(picked)
            best_cost[0] = spent
            return
        # the uncovered minterm with the fewest covering primes
        rest = full & ~cov
        pick = -1
        fewest = None
        bits = rest
        while bits:
            low = bits & -bits
            j = low.bit_length() - 1
            n = len(by_minterm[j])
            if fewest is None or n < fewest:
                pick, fewest = j, n
                if n <= 1:
                    break
            bits ^= low
        options = sorted(by_minterm[pick], key=lambda k: (cost[k], -bin(covers[k] & rest).count("1"), k))
        for i in options:
            picked.append(i)
            search(cov | covers[i], picked, spent + cost[i])
            picked.pop()

    search(covered, chosen, sum(cost[i] for i in chosen))
    return [primes[i] for i in best[0]]
