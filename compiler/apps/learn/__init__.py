"""Learning from demonstration as an application: ``skillc learn`` and ``skillc demo``.

The translation of demonstrations into IR is a front end
(:mod:`skillc.compiler.frontends.demos`); what needs a robot or a world lives
here:

* :mod:`.teachers` — teachers that record demonstrations in a world (``skillc demo record``)
  and the evaluation of learned skills over many episodes (``skillc demo eval``);
* :mod:`.verify` — ``skillc learn --verify``: the compiled XML, run by the executor, picks
  the decision tree's action;
* :mod:`.evaluate` — a small evaluator of IR decisions (for property tests);
* :mod:`.cli` — the commands.

scikit-learn, pyeda, numpy and the simulators are imported only when used.
"""
