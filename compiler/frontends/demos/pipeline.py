"""``skillc learn``: demonstrations → CART → rules → minimiser → IR → `.skill` (and XML).

:func:`learn` runs BT-Espresso end to end and returns everything it made,
with timings; :func:`learn_path` reads the file first.  Nothing here raises
for bad input: problems are diagnostics in ``result.sink``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ... import ir
from ...backends.skill_source import format_module
from ...diagnostics import W_DEMO_CONFLICT, W_DEMO_NO_FINAL, W_MINIMIZER_GAVE_UP, DiagnosticSink
from ...logic import DEFAULT_TIME_LIMIT, METHODS, MinimizationTimeout, minimize
from .build import SHAPES, Vocabulary, class_order, learned_module, policy_statement
from .cart import Predicate, Rules, extract_rules, fit
from .data import Demonstrations
from .features import DEFAULT_HISTORY, DONE, FeatureSpace, encode, feature_space
from .order import ordered_covers
from .reader import read_demos

DONT_CARE: tuple[str, ...] = ("auto", "none", "unseen")
"""The don't-care modes of :class:`LearnOptions`."""

EXACT_FEATURE_LIMIT = 16
"""Up to this many boolean features the learned tree equals the decision tree on every state."""

UNSEEN_STATE_LIMIT = 200
"""``auto`` uses unseen states as don't-cares only up to this many distinct demonstrated states.
The minimiser's ON- and OFF-sets are then one minterm per demonstrated state, and Espresso's
time grows about quadratically with them (64 features: 100 states 0.2 s, 300 states 1.8 s,
1,000 states 19 s).  Teaching by demonstration gives a few dozen distinct states; larger data
sets are minimised on the decision tree's own regions, which are few big cubes."""


@dataclass(frozen=True)
class LearnOptions:
    """How to learn (the options of ``skillc learn``)."""

    minimizer: str = "espresso"
    shape: str = "fallback"
    history: int = DEFAULT_HISTORY
    name: str = "learned"
    seed: int = 0
    time_limit: float | None = DEFAULT_TIME_LIMIT
    max_decisions: int | None = None
    """The episode skill's ``max``; default three times the longest episode, at least 10."""
    dont_care: str = "auto"
    """``none``: every learned condition equals the decision tree's everywhere; ``unseen``:
    states never demonstrated are don't-cares of the minimiser; ``auto``: ``unseen`` for the
    fallback shape when there are more than :data:`EXACT_FEATURE_LIMIT` boolean features and at
    most :data:`UNSEEN_STATE_LIMIT` distinct demonstrated states."""
    ordered: bool = True
    """Fallback shape: minimise the conditions jointly, earlier branches' states don't-cares,
    the last branch unconditional, in the branch order with the fewest literals
    (:mod:`.order`).  False: each action's condition on its own (BT-Espresso), in the order
    the demonstrations first used the actions."""

    def __post_init__(self) -> None:
        if self.minimizer not in METHODS:
            raise ValueError(f"unknown minimiser {self.minimizer!r}; known: {', '.join(METHODS)}")
        if self.shape not in SHAPES:
            raise ValueError(f"unknown shape {self.shape!r}; known: {', '.join(SHAPES)}")
        if self.history < 0:
            raise ValueError("history must be at least 0")
        if self.dont_care not in DONT_CARE:
            raise ValueError(f"unknown don't-care mode {self.dont_care!r}; known: {', '.join(DONT_CARE)}")


@dataclass
class LearnResult:
    """What :func:`learn` made."""

    sink: DiagnosticSink
    options: LearnOptions
    demos: Demonstrations | None = None
    space: FeatureSpace | None = None
    x: Any = None
    labels: list[str] = field(default_factory=list)
    classifier: Any = None
    rules: Rules | None = None
    dnfs: dict[int, list[str]] = field(default_factory=dict)
    vocab: Vocabulary | None = None
    module: ir.Module | None = None
    source: str | None = None
    timings: dict[str, float] = field(default_factory=dict)
    gave_up: list[str] = field(default_factory=list)
    """Classes for which the exact minimiser gave up (Espresso's cover was used)."""
    variables: tuple[Predicate, ...] = ()
    """The variables of :attr:`dnfs`: the tree's predicates, plus the boolean world features in unseen mode."""
    unseen_dont_care: bool = False
    """Whether states never demonstrated were don't-cares (see :attr:`LearnOptions.dont_care`)."""
    order: list[int] = field(default_factory=list)
    """The classes in branch order (the policy's)."""
    done_cover: list[str] = field(default_factory=list)
    """The final-state condition of the episode skill: the final-state class against all others
    (in the ordered fallback the policy's last branch may be unconditional)."""

    @property
    def ok(self) -> bool:
        """True when no error was reported."""
        return not self.sink.has_errors


def learn_path(
    path: Path,
    options: LearnOptions = LearnOptions(),
    imports: tuple[str, ...] = (),
    shown: str | None = None,
) -> LearnResult:
    """Read a demonstration file and learn from it."""
    sink = DiagnosticSink()
    t0 = time.perf_counter()
    demos = read_demos(path, sink, imports, shown=shown)
    result = LearnResult(sink, options)
    result.timings["read"] = time.perf_counter() - t0
    if demos is None:
        return result
    return learn(demos, options, result)


def learn(
    demos: Demonstrations, options: LearnOptions = LearnOptions(), result: LearnResult | None = None
) -> LearnResult:
    """BT-Espresso on checked demonstrations."""
    if result is None:
        result = LearnResult(DiagnosticSink(), options)
    result.demos = demos
    sink = result.sink
    t = time.perf_counter()
    space = feature_space(demos, options.history)
    x, labels, steps = encode(demos, space)
    result.space, result.x, result.labels = space, x, labels
    _report_conflicts(x, labels, steps, demos, sink)
    if not demos.has_final_states:
        sink.add(
            W_DEMO_NO_FINAL,
            "no episode ends with a final state (`\"action\": null`), so the learned file has "
            f"no `{options.name}_episode` skill that knows when to stop",
            ir.Origin(demos.path),
            hint="end each episode with the state reached, its action null",
        )
    result.timings["features"] = time.perf_counter() - t

    t = time.perf_counter()
    clf = fit(x, labels, options.seed)
    result.classifier = clf
    result.timings["fit"] = time.perf_counter() - t

    t = time.perf_counter()
    rules = extract_rules(clf, space, x)
    result.rules = rules
    result.timings["rules"] = time.perf_counter() - t

    t = time.perf_counter()
    order = class_order(rules, demos)
    result.unseen_dont_care = _use_unseen(options, space, x)
    result.order = _minimise(result, order)
    order = result.order
    result.timings["minimize"] = time.perf_counter() - t

    t = time.perf_counter()
    vocab = Vocabulary(
        space, rules, dict(demos.actions), options.history > 0, result.variables,
        factor=options.minimizer != "none",
    )
    result.vocab = vocab
    policy = policy_statement(vocab, result.dnfs, options.shape, order)
    done_index = rules.classes.index(DONE) if DONE in rules.classes else None
    done = vocab.dnf(result.done_cover) if done_index is not None else None
    longest = max((len(e) for e in demos.episodes.values()), default=1)
    max_decisions = options.max_decisions or max(10, 3 * longest)
    module = learned_module(
        demos=demos,
        vocab=vocab,
        policy=policy,
        done=done,
        name=options.name,
        max_decisions=max_decisions,
        path=f"{options.name}.skill",
    )
    result.module = module
    result.source = _header(result) + "\n" + format_module(module)
    result.timings["build"] = time.perf_counter() - t
    return result


def _use_unseen(options: LearnOptions, space: FeatureSpace, x: Any) -> bool:
    if options.dont_care == "auto":
        booleans = sum(1 for c in space.columns if not c.numeric)
        distinct = len({row.tobytes() for row in x}) if booleans > EXACT_FEATURE_LIMIT else 0
        return (
            options.shape == "fallback"
            and booleans > EXACT_FEATURE_LIMIT
            and distinct <= UNSEEN_STATE_LIMIT
        )
    return options.dont_care == "unseen"


def _minimise(result: LearnResult, order: list[int]) -> list[int]:
    """One minimised DNF per class, into ``result.dnfs``; returns the branch order.

    The decision tree's leaves give each class's region; with ``none`` they
    are kept as they are (Algorithm 1's paths).  Otherwise the minimiser gets:

    * exact mode: ON = the class's leaves, OFF = every other leaf (so the
      condition equals the tree's on every state);
    * unseen mode: ON = the demonstrated states the tree gives the class,
      OFF = the demonstrated states it gives other classes (one minterm
      each), everything else don't-care.  The
      variables are then the tree's predicates and every boolean world
      feature: a condition may test any world predicate that tells the
      demonstrated states apart, but only the history positions CART chose
      (the k × |actions| history columns are positional, and letting the
      minimiser pick among them overfits the demonstrated episode lengths).  For the parallel shape each
      class's OFF-set also holds the covers chosen before it, so that no
      two conditions overlap anywhere.

    In the fallback shape with :attr:`LearnOptions.ordered` the OFF-set of a
    class holds only the regions of the classes *after* it, the last branch
    is unconditional and the order is chosen for the fewest literals
    (:func:`.order.ordered_covers`); in unseen mode a condition tests the
    action history only when the world features cannot tell its states apart.
    """
    rules, options = result.rules, result.options
    assert rules is not None and result.demos is not None
    result.variables = rules.predicates
    done_index = rules.classes.index(DONE) if DONE in rules.classes else None
    if options.minimizer == "none":
        for index in range(len(rules.classes)):
            result.dnfs[index] = rules.class_cubes(index)
        if done_index is not None:
            result.done_cover = result.dnfs[done_index]
        return order
    regions: dict[int, list[str]] = {}
    if result.unseen_dont_care:
        assert result.space is not None
        world = {
            Predicate(i)
            for i, c in enumerate(result.space.columns)
            if not c.numeric and c.history is None
        }
        result.variables = tuple(
            sorted({*rules.predicates, *world}, key=lambda p: (p.column, p.limit or 0.0))
        )
        index_of = {c: i for i, c in enumerate(rules.classes)}
        seen: dict[int, set[str]] = {i: set() for i in range(len(rules.classes))}
        for row, label in zip(result.x, result.classifier.predict(result.x), strict=True):
            cube = "".join("1" if p.holds(row) else "0" for p in result.variables)
            seen[index_of[str(label)]].add(cube)
        regions = {i: sorted(cubes) for i, cubes in seen.items()}
    else:
        regions = {i: rules.class_cubes(i) for i in range(len(rules.classes))}
    n = len(result.variables)
    if options.shape == "fallback" and options.ordered:
        if done_index is not None and regions[done_index]:
            others = [c for j, cubes in regions.items() if j != done_index for c in cubes]
            result.done_cover = _cover(result, regions[done_index], others, done_index)

        def gave_up(index: int, exc: MinimizationTimeout) -> None:
            _gave_up(result, index, exc)

        world_vars = None
        if result.unseen_dont_care:
            # only on the demonstrated states may a condition leave the history out
            assert result.space is not None
            columns = result.space.columns
            world_vars = frozenset(i for i, p in enumerate(result.variables) if columns[p.column].history is None)
        new_order, covers = ordered_covers(
            regions, n, options.minimizer, order, time_limit=options.time_limit, on_give_up=gave_up,
            preferred_vars=world_vars,
        )
        for index in range(len(rules.classes)):
            result.dnfs[index] = covers.get(index, [])
        return new_order
    chosen: list[str] = []
    for index in order:
        on = regions[index]
        off = [c for j, cubes in regions.items() if j != index for c in cubes]
        if result.unseen_dont_care and options.shape == "parallel":
            off.extend(chosen)
        if not on:
            result.dnfs[index] = []
            continue
        cover = _cover(result, on, off, index)
        result.dnfs[index] = cover
        if index == done_index:
            result.done_cover = cover
        chosen.extend(cover)
    return order


def _cover(result: LearnResult, on: list[str], off: list[str], index: int) -> list[str]:
    """``minimize(on, off=off)`` with the chosen method; Espresso's cover when exact gives up."""
    options = result.options
    n = len(result.variables)
    try:
        return minimize(on, n, options.minimizer, off=off, time_limit=options.time_limit)
    except MinimizationTimeout as exc:
        _gave_up(result, index, exc)
        return minimize(on, n, "espresso", off=off)


def _gave_up(result: LearnResult, index: int, exc: MinimizationTimeout) -> None:
    assert result.rules is not None and result.demos is not None
    label = result.rules.classes[index]
    if label in result.gave_up:
        return
    result.gave_up.append(label)
    result.sink.add(
        W_MINIMIZER_GAVE_UP,
        f"exact minimisation of the condition of `{label}` gave up: {exc.reason}",
        ir.Origin(result.demos.path),
        hint="use `--minimizer espresso`, or raise `--time-limit`",
    )


def _header(result: LearnResult) -> str:
    demos, rules, opts = result.demos, result.rules, result.options
    assert demos is not None and rules is not None
    n_world = sum(1 for c in (result.space.columns if result.space else ()) if c.history is None)
    lines = [
        "# Learned from demonstrations by `skillc learn` (BT-Espresso): edit it like any skill.",
        f"# data: {Path(demos.path).name}: {len(demos.episodes)} episode(s), {len(demos.steps)} steps, "
        f"{n_world} world features, history {opts.history}",
        f"# decision tree: {len(rules.leaves)} leaves, depth {rules.depth()}; "
        f"minimiser {opts.minimizer}; shape {opts.shape}"
        f"{' (ordered)' if opts.shape == 'fallback' and opts.ordered and opts.minimizer != 'none' else ''}; "
        f"seed {opts.seed}",
    ]
    if result.unseen_dont_care:
        lines.append(
            "# conditions agree with the decision tree on every demonstrated state; "
            "states never shown were don't-cares"
        )
    if DONE in rules.classes:
        lines.append(
            f"# a whole episode ({opts.name}_episode): skillc run THIS_FILE --world W --goal G; "
            "many seeds: skillc demo eval"
        )
    return "\n".join(lines) + "\n"


def _report_conflicts(x: Any, labels: list[str], steps: list[Any], demos: Demonstrations, sink: DiagnosticSink) -> None:
    seen: dict[bytes, tuple[str, int]] = {}
    conflicts: list[tuple[int, int, str, str]] = []
    for row, label, step in zip(x, labels, steps, strict=True):
        key = row.tobytes()
        prev = seen.get(key)
        if prev is None:
            seen[key] = (label, step.line)
        elif prev[0] != label:
            conflicts.append((step.line, prev[1], label, prev[0]))
    if conflicts:
        line, other, a, b = conflicts[0]
        sink.add(
            W_DEMO_CONFLICT,
            f"{len(conflicts)} step(s) repeat a demonstrated state with another action; e.g. "
            f"line {line} does `{a}` where line {other} did `{b}`; the tree follows the majority",
            ir.Origin(demos.path, line, 1, line, 2, kind="demo"),
            hint="more history (`--history K`) or more features may tell these states apart",
        )


def count_nodes(xml: str, tree_id: str) -> int:
    """The number of nodes in ``<BehaviorTree ID=tree_id>`` (the tree itself not counted)."""
    from lxml import etree

    root = etree.fromstring(xml.encode("utf-8"))
    for tree in root.iter("BehaviorTree"):
        if tree.get("ID") == tree_id:
            return sum(1 for _ in tree.iter()) - 1
    raise KeyError(tree_id)
