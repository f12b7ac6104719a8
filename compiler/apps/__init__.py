"""The applications: what drives the compiler and the runtime for a user.

* :mod:`.cli` — the ``skillc`` command group (nothing imports it but the console script);
* :mod:`.run` — ``skillc run``: load or compile a tree and run it in a world;
* :mod:`.nlu` — ``skillc nlu``: train, evaluate and query the stage-I parser;
* :mod:`.teach` — ``skillc teach``: the teaching REPL, its sessions, the library store and
  the live view;
* :mod:`.learn` — ``skillc learn`` and ``skillc demo``: recording with scripted teachers,
  evaluation and verification of learned trees.

Applications may import the compiler core and the runtime; the core and the runtime never
import an application (``docs/architecture.md``, enforced by ``tests/test_architecture.py``).
"""
