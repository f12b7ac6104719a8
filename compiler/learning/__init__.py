"""Learning behavior trees from demonstration (BT-Espresso, seed paper 001).

Stages, one module each (``docs/demonstrations.md``):

* :mod:`.features` — the state space: world features plus ``last_action_is(k, "A")``;
* :mod:`.cart` — scikit-learn CART with the paper's settings; the tree as rules (cubes);
* :mod:`.minimize` — :func:`~.minimize.minimize` (Espresso via pyeda, exact
  Quine–McCluskey with a time limit, or none), usable on its own by any pass;
* :mod:`.build` — rules → IR: the fallback, parallel (Algorithm 2) and tree
  (Algorithm 1) shapes, and the learned module;
* :mod:`.pipeline` — :func:`~.pipeline.learn` end to end, with timings;
* :mod:`.verify` — the learned XML, run by the executor, picks the decision tree's action;
* :mod:`.evaluate` — a small evaluator of IR decisions (for property tests);
* :mod:`.cli` — ``skillc learn`` and ``skillc demo record|check|eval``.

scikit-learn, pyeda, numpy and the runtime are imported only when used.
"""
