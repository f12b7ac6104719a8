"""``minimize_conditions`` on fallbacks of guarded branches: earlier guards as don't-cares."""

from __future__ import annotations

import pytest
from passes_harness import compile_ir, observe
from skillc.compiler.passes.minimize_conditions import minimize_conditions
from test_passes_units import body, program

pytest.importorskip("pyeda")

CHAIN = """
task t {
    fallback {
        sequence { check a() and b(); force success { x() } }
        sequence { check not (a() and b()) and c(); succeed }
        sequence { check not a() and not c() or b() and not c(); y() }
        sequence { check a() and not c() and d(); y() }
        x()
    }
}
"""


def test_guards_after_never_failing_branches_use_them_as_dont_cares() -> None:
    out = body(minimize_conditions(program(CHAIN)))
    # `not (a and b) and c` once `a and b` is taken: `c`; then `not c and (not a or b)`: `not a`
    assert "check c()\n        succeed" in out
    assert "check not a()\n        y()" in out
    # after `y()`, which may fail, the guard keeps its own condition (only simplified alone)
    assert "check a() and not c() and d()" in out


def test_a_branch_that_may_fail_gives_no_dont_cares() -> None:
    prog = program("""
task t {
    fallback {
        sequence { check a(); x() }
        sequence { check not a() and b(); y() }
    }
}
""")
    assert minimize_conditions(prog) is prog


def test_a_guard_that_becomes_true_drops_its_check() -> None:
    prog = minimize_conditions(program("""
task t {
    fallback {
        sequence { check a(); succeed }
        sequence { check not a(); y() }
    }
}
"""))
    assert body(prog) == "fallback {\n    sequence {\n        check a()\n        succeed\n    }\n    y()\n}"


def test_reactive_fallbacks_are_left_alone() -> None:
    prog = program("""
task t {
    reactive fallback {
        sequence { check a(); succeed }
        sequence { check not a() and b(); y() }
    }
}
""")
    assert minimize_conditions(prog) is prog


@pytest.mark.parametrize("seed", range(6))
def test_the_rewrite_keeps_the_trace(seed: int) -> None:
    prog = program(CHAIN)
    reference = observe(compile_ir(prog, 0).xml or "", seed)
    optimised = compile_ir(prog, 2)
    assert optimised.xml is not None
    assert observe(optimised.xml, seed) == reference


def test_O2_output_is_deterministic() -> None:
    xmls = {compile_ir(program(CHAIN), 2).xml for _ in range(3)}
    assert len(xmls) == 1


ELSE_IF = """
task t {
    if a() and b() { x() }
    else if not (a() and b()) and c() { y() }
    else if not a() and not c() or b() and not c() { x() }
    else { y() }
}
"""


def test_else_if_conditions_use_the_earlier_ones_as_dont_cares() -> None:
    out = body(minimize_conditions(program(ELSE_IF)))
    assert out.splitlines()[0] == "if a() and b() {"
    assert "} else if c() {" in out
    assert "} else if not a() {" in out


@pytest.mark.parametrize("seed", range(6))
def test_the_else_if_rewrite_keeps_the_trace(seed: int) -> None:
    prog = program(ELSE_IF)
    reference = observe(compile_ir(prog, 0).xml or "", seed)
    optimised = compile_ir(prog, 2)
    assert optimised.xml is not None
    assert observe(optimised.xml, seed) == reference
