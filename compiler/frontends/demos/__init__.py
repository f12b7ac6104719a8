"""Front end for demonstrations: JSON Lines of (state, action) steps → IR (BT-Espresso).

A demonstration file is read and checked, then learned from: a decision tree
over the states, its rules minimised, and the rules built into a behavior
tree — an :class:`~skillc.compiler.ir.Module` like any front end's
(``docs/demonstrations.md``).  One module per stage:

* :mod:`.calls` — the call syntax of state keys and actions (:func:`parse_call`);
* :mod:`.data` — :class:`Step`, :class:`Feature`, :class:`Demonstrations`;
* :mod:`.reader` — reading and checking a file (:func:`read_demos`), diagnostics ``E05x``;
* :mod:`.declarations` — the parameters of called names (library or inferred)
  and the canonical form of calls (:func:`canonical_text`);
* :mod:`.features` — the state space: world features plus ``last_action_is(k, "A")``;
* :mod:`.cart` — scikit-learn CART with the paper's settings; the tree as rules (cubes);
* :mod:`.build` — rules → IR: the fallback, parallel (Algorithm 2) and tree
  (Algorithm 1) shapes, and the learned module;
* :mod:`.order` — ordered minimisation for the fallback shape (earlier branches'
  states as don't-cares, the branch order with the fewest literals);
* :mod:`.pipeline` — :func:`learn` end to end, with timings;
* :mod:`.synthetic` — random teacher policies of known minimal size and their
  demonstrations (for the benchmark and the tests).

The minimisers live in :mod:`skillc.compiler.logic` (a pass uses them too).
Recording demonstrations and running learned trees in worlds is application
code (``skillc.compiler.apps.learn``), not part of this front end.
scikit-learn, pyeda and numpy are imported only when used.
"""

from __future__ import annotations

from ...logic import DEFAULT_TIME_LIMIT, METHODS
from .build import SHAPES, Vocabulary
from .calls import CallSyntaxError, parse_call
from .cart import Predicate, Rules, predict_with_rules
from .data import (
    HISTORY_ACTION,
    HISTORY_CONDITION,
    RESERVED_LEAVES,
    Demonstrations,
    Feature,
    Step,
    Value,
)
from .declarations import canonical_text
from .features import DEFAULT_HISTORY, DONE, Column, FeatureSpace, encode, feature_space
from .pipeline import DONT_CARE, LearnOptions, LearnResult, count_nodes, learn, learn_path
from .reader import MAX_DEMO_BYTES, read_demos, read_demos_text

__all__ = [
    "DEFAULT_HISTORY",
    "DEFAULT_TIME_LIMIT",
    "DONE",
    "DONT_CARE",
    "HISTORY_ACTION",
    "HISTORY_CONDITION",
    "MAX_DEMO_BYTES",
    "METHODS",
    "RESERVED_LEAVES",
    "SHAPES",
    "CallSyntaxError",
    "Column",
    "Demonstrations",
    "Feature",
    "FeatureSpace",
    "LearnOptions",
    "LearnResult",
    "Predicate",
    "Rules",
    "Step",
    "Value",
    "Vocabulary",
    "canonical_text",
    "count_nodes",
    "encode",
    "feature_space",
    "learn",
    "learn_path",
    "parse_call",
    "predict_with_rules",
    "read_demos",
    "read_demos_text",
]
