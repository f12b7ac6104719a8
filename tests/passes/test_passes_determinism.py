"""`-O2` is deterministic: the same input gives byte-identical XML, whatever ran before.

pyeda 0.29's Espresso keeps one bit of state between calls (``static bool
toggle`` in its ``reduce.c``, flipped by every reduce step), and for some
functions the cover it returns depends on that bit.  So the cover of one
condition used to depend on every Espresso call made earlier in the process:
earlier conditions, earlier compilations, ``skillc learn``.  These tests
flip that bit between compilations, on purpose, and compare the XML; and
they compile in fresh processes too.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from skillc.compiler import api
from skillc.compiler.logic import minimize

pytest.importorskip("pyeda.inter")

ATOMS = "abcde"
TRUTH_TABLES = (0x9C3497AA, 0xB52E53C4, 0xE85B87D9, 0x9BF6543A)
"""Functions of five atoms (bit m: the value at minterm m) whose Espresso cover depended on
the state left by earlier calls."""
HEAD = "".join(f"condition {c}()\n" for c in ATOMS) + "action x()\naction y()\n"


def _minterms(table: int) -> str:
    terms = []
    for m in range(1 << len(ATOMS)):
        if table >> m & 1:
            literals = [f"{c}()" if m >> i & 1 else f"not {c}()" for i, c in enumerate(ATOMS)]
            terms.append(" and ".join(literals))
    return " or ".join(terms)


SOURCE = HEAD + (
    "task t {\n"
    + "".join(f"    check {_minterms(t)}\n    x()\n" for t in TRUTH_TABLES)
    + "    if a() and b() or a() and not b() { y() }\n"
    + "    check not c() or c() and d()\n"
    + "}\n"
)
"""Several minimisable conditions in one task."""
SINGLE = [HEAD + f"task t {{\n    check {_minterms(t)}\n    x()\n}}\n" for t in TRUTH_TABLES]
"""One condition per program."""


def _flip_espresso_state(times: int) -> None:
    """Leave Espresso in another state: each one-cube run flips the bit once."""
    from pyeda.boolalg import espresso

    for _ in range(times):
        espresso.espresso(1, 1, [((2,), (1,))])


def _compile(source: str = SOURCE) -> str:
    result = api.compile_text(source, level=2)
    assert result.ok and result.xml is not None, result.render()
    return result.xml


def test_the_conditions_are_minimised() -> None:
    xml = _compile()
    assert len(xml) < len(api.compile_text(SOURCE).xml or "") / 2


@pytest.mark.parametrize("source", [SOURCE, *SINGLE], ids=["several", "c1", "c2", "c3", "c4"])
def test_O2_gives_the_same_xml_whatever_espresso_did_before(source: str) -> None:
    from pyeda.inter import espresso_exprs, exprvar

    first = _compile(source)
    for flips in (1, 2, 3, 1, 1, 2, 5):
        _flip_espresso_state(flips)
        assert _compile(source) == first, f"the XML changed after {flips} flip(s)"
    # pyeda's own entry point changes Espresso's process-wide options too
    a, b = exprvar("a"), exprvar("b")
    espresso_exprs((a & b | a & ~b).to_dnf())
    assert _compile(source) == first


def test_O2_gives_the_same_xml_in_fresh_processes(tmp_path: Path) -> None:
    source = tmp_path / "conditions.skill"
    source.write_text(SOURCE, encoding="utf-8")
    in_process = _compile()
    code = (
        "import sys\n"
        "from pyeda.boolalg import espresso\n"
        "for _ in range(int(sys.argv[1])):\n"
        "    espresso.espresso(1, 1, [((2,), (1,))])\n"
        "from skillc.compiler.apps.cli import main\n"
        "sys.argv = ['skillc', 'compile', '-O2', sys.argv[2]]\n"
        "main()\n"
    )
    outputs = set()
    for flips, hash_seed in ((0, "0"), (1, "1"), (2, "random")):
        env = {**os.environ, "PYTHONHASHSEED": hash_seed}
        run = subprocess.run(
            [sys.executable, "-c", code, str(flips), str(source)],
            capture_output=True, text=True, env=env, timeout=120, check=False,
        )
        assert run.returncode == 0, run.stderr
        outputs.add(run.stdout)
    assert outputs == {in_process}


def test_minimize_sees_both_espresso_states() -> None:
    """The shared wrapper's cover is the same after any number of flips.

    For this function, two Espresso runs in a row give the same cover, which one
    depending on the state before them: running twice was not enough.
    """
    table = 0x6FA9C33ED06F8167
    on = [format(m, "06b") for m in range(64) if table >> m & 1]
    covers = set()
    for flips in (0, 1, 2, 3, 1):
        _flip_espresso_state(flips)
        covers.add(tuple(minimize(on, 6, "espresso")))
    assert len(covers) == 1
