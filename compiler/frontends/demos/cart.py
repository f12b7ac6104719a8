"""CART with BT-Espresso's settings, and the decision tree flattened into rules.

:func:`fit` trains scikit-learn's ``DecisionTreeClassifier`` as the paper
found best: Gini impurity, no depth limit, no minimum leaf size and balanced
class weights, seeded so that the same data always gives the same tree.

:func:`extract_rules` walks the fitted tree depth first (DT_TO_RULES): every
leaf is a conjunction of the tests on its path, a cube over the *predicates*
the tree tests — a boolean feature, or ``feature <= limit`` for a numeric
one — labelled with the leaf's class.  The cubes partition the space, so
the per-class disjunctions form the tautology the paper describes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .features import FeatureSpace

if TYPE_CHECKING:
    import numpy as np


def fit(x: np.ndarray, labels: list[str], seed: int = 0) -> Any:
    """A ``DecisionTreeClassifier`` (gini, no depth limit, balanced weights) fitted to the data."""
    from sklearn.tree import DecisionTreeClassifier

    clf = DecisionTreeClassifier(
        criterion="gini",
        max_depth=None,
        min_samples_split=2,
        min_samples_leaf=1,
        class_weight="balanced",
        random_state=seed,
    )
    clf.fit(x, labels)
    return clf


@dataclass(frozen=True, slots=True)
class Predicate:
    """A boolean variable of the rules: a feature is true, or a numeric feature is at most ``limit``."""

    column: int
    limit: float | None = None
    """None for a boolean feature; else the (rounded) threshold of ``value <= limit``."""

    def holds(self, row: Any) -> bool:
        """The predicate's value on a feature vector."""
        value = float(row[self.column])
        if self.limit is None:
            return value > 0.5
        return value <= self.limit


@dataclass(frozen=True, slots=True)
class Rules:
    """The decision tree as cubes over its predicates."""

    predicates: tuple[Predicate, ...]
    classes: tuple[str, ...]
    """The tree's classes (scikit-learn's order)."""
    leaves: tuple[tuple[str, int], ...]
    """(cube, class index) per leaf, in depth-first order."""
    tree: Any
    """The nested decision tree: ``(class index)`` for a leaf, ``(predicate index, if_true, if_false)``."""

    def class_cubes(self, index: int) -> list[str]:
        """The cubes of one class, in depth-first order."""
        return [cube for cube, c in self.leaves if c == index]

    def depth(self) -> int:
        """The decision tree's depth (0 for a single leaf)."""
        return max((len(c) - c.count("-") for c, _ in self.leaves), default=0)


def extract_rules(clf: Any, space: FeatureSpace, x: np.ndarray) -> Rules:
    """Flatten a fitted tree into rules (DT_TO_RULES), one cube per leaf."""
    t = clf.tree_
    classes = tuple(str(c) for c in clf.classes_)
    preds: dict[tuple[int, float | None], int] = {}
    limits: dict[tuple[int, float], float] = {}

    def predicate_of(node: int) -> int:
        col = int(t.feature[node])
        threshold = float(t.threshold[node])
        if space.columns[col].numeric:
            key: tuple[int, float | None] = (col, limits.setdefault((col, threshold), nice_limit(x[:, col], threshold)))
        else:
            key = (col, None)
        return preds.setdefault(key, len(preds))

    # first pass: number the predicates in a stable order (by column, then limit)
    stack = [0]
    while stack:
        node = stack.pop()
        if t.children_left[node] != -1:
            predicate_of(node)
            stack.extend((int(t.children_right[node]), int(t.children_left[node])))
    ordered = sorted(preds, key=lambda k: (k[0], -math.inf if k[1] is None else k[1]))
    renumber = {k: i for i, k in enumerate(ordered)}
    predicates = tuple(Predicate(col, limit) for col, limit in ordered)
    n = len(predicates)

    leaves: list[tuple[str, int]] = []

    def walk(node: int, cube: list[str]) -> Any:
        left, right = int(t.children_left[node]), int(t.children_right[node])
        if left == -1:
            index = int(t.value[node][0].argmax())
            leaves.append(("".join(cube), index))
            return (index,)
        p = renumber[_key(node)]
        numeric = predicates[p].limit is not None
        # scikit-learn sends `value <= threshold` left
        true_child, false_child = (left, right) if numeric else (right, left)
        before = cube[p]
        cube[p] = "1"
        if_true = walk(true_child, cube)
        cube[p] = "0"
        if_false = walk(false_child, cube)
        cube[p] = before
        return (p, if_true, if_false)

    def _key(node: int) -> tuple[int, float | None]:
        col = int(t.feature[node])
        if space.columns[col].numeric:
            return (col, limits[(col, float(t.threshold[node]))])
        return (col, None)

    tree = walk(0, ["-"] * n)
    return Rules(predicates, classes, tuple(leaves), tree)


def nice_limit(values: Any, threshold: float) -> float:
    """The shortest decimal ``c`` with the same training values on each side as ``threshold``.

    scikit-learn splits at the midpoint of two neighbouring values (``x <=
    threshold`` goes left); any ``c`` with ``below <= c < above`` sends every
    training value the same way, so the learned file can say ``limit=0.015``
    rather than ``0.015000000353902578``.
    """
    below = max((float(v) for v in values if v <= threshold), default=threshold)
    above = min((float(v) for v in values if v > threshold), default=math.inf)
    for digits in range(0, 17):
        for candidate in (round(threshold, digits), math.floor(threshold * 10**digits) / 10**digits,
                          math.ceil(below * 10**digits) / 10**digits):
            if below <= candidate < above:
                return float(candidate)
    return float(threshold)


def predict_with_rules(rules: Rules, row: Any) -> str:
    """The class the nested decision tree gives a feature vector (for tests)."""
    node = rules.tree
    while len(node) == 3:
        node = node[1] if rules.predicates[node[0]].holds(row) else node[2]
    return str(rules.classes[node[0]])
