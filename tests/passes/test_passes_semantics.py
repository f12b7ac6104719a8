"""Property: -O1 and -O2 never change what a program does.

Hypothesis draws programs of the language — nested statements of every
kind, conditions of ``and``/``or``/``not``/constants over a few declared
condition leaves, two skills (often equal up to parameter renaming) and
repeated blocks (drawn from a small pool, so ``merge_subtrees`` has work) —
and a seed for the table world of ``passes_harness``.  The program is
compiled at -O0, -O1 and -O2 and each XML is ticked 30 times: the root
status of every tick and every action event (tick, ID, inputs, status,
halts) must be the same.  The optimised program must also type-check, and
optimising it again must change nothing (the passes reached a fixpoint).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from passes_harness import compile_ir, observe
from skillc.compiler import ir
from skillc.compiler.diagnostics import DiagnosticSink
from skillc.compiler.passes import optimize
from skillc.compiler.passes.merge_subtrees import _rename_stmt
from skillc.compiler.typecheck import check_program

LOC = ir.TypeRef("Location")
HEADER: tuple[ir.Decl, ...] = (
    ir.SymbolDecl("location", "p"),
    ir.SymbolDecl("location", "q"),
    ir.LeafDecl("condition", "c1"),
    ir.LeafDecl("condition", "c2"),
    ir.LeafDecl("condition", "near", (ir.Param("target", LOC),)),
    ir.LeafDecl("action", "a1"),
    ir.LeafDecl("action", "a2"),
    ir.LeafDecl("action", "go", (ir.Param("target", LOC),)),
    ir.Primitive(
        "Go",
        (ir.Param("des", LOC),),
        requires=ir.Call("c2"),
        skip_when=ir.Call("near", (ir.Arg(ir.Name("des")),)),
        do=ir.Call("go", (ir.Arg(ir.Name("des")),)),
    ),
)


def _arg(name: str) -> tuple[ir.Arg, ...]:
    return (ir.Arg(ir.Name(name)),)


def conditions(values: list[str]) -> st.SearchStrategy[ir.Cond]:
    """Conditions over c1(), c2(), near(v) and constants."""
    atoms = st.sampled_from(
        [ir.Call("c1"), ir.Call("c2"), *(ir.Call("near", _arg(v)) for v in values),
         ir.Const(True), ir.Const(False)]
    )

    def extend(inner: st.SearchStrategy[ir.Cond]) -> st.SearchStrategy[ir.Cond]:
        operands = st.lists(inner, min_size=2, max_size=3).map(tuple)
        return st.one_of(
            inner.map(ir.Not),
            operands.map(ir.And),
            operands.map(ir.Or),
        )

    return st.recursive(atoms, extend, max_leaves=6)


@dataclass(frozen=True)
class Slot:
    """A placeholder for the ``index``-th block of the example's pool (substituted later)."""

    index: int


def statements(
    values: list[str], callees: list[str], local: str | None = None
) -> st.SearchStrategy[ir.Stmt]:
    """Statements of every kind; leaves include calls of ``callees``, pool :class:`Slot` s
    and, with ``local``, ``set local = …`` and reads of it."""
    leaves: list[st.SearchStrategy[Any]] = [
        st.sampled_from([ir.Call("a1"), ir.Call("a2"), ir.Succeed(), ir.Fail(), ir.Call("c1")]),
        st.sampled_from(values).map(lambda v: ir.Call("go", _arg(v))),
        st.sampled_from(values).map(lambda v: ir.Call("Go", _arg(v))),
        st.sampled_from(values).map(lambda v: ir.Call("P2", _arg(v))),
        conditions(values).map(ir.Check),
        st.integers(0, 1).map(Slot),
        st.integers(0, 1).map(Slot),  # twice: repeated blocks are what merge_subtrees needs
    ]
    if local is not None:
        leaves.append(st.sampled_from([
            ir.Set(local, ir.Name("p")), ir.Set(local, ir.Name("q")), ir.Call("go", _arg(local)),
        ]))
    if callees:
        leaves.append(st.tuples(st.sampled_from(callees), st.sampled_from(values)).map(
            lambda cv: ir.Call(cv[0], _arg(cv[1]))))
    base = st.one_of(*leaves)

    def extend(inner: st.SearchStrategy[ir.Stmt]) -> st.SearchStrategy[ir.Stmt]:
        body = st.lists(inner, min_size=1, max_size=3).map(tuple)
        cond = conditions(values)
        return st.one_of(
            *(body.map(cls) for cls in (
                ir.Sequence, ir.Fallback, ir.MemorySequence, ir.ReactiveSequence,
                ir.ReactiveFallback, ir.Invert, ir.ForceSuccess, ir.ForceFailure, ir.KeepRunning,
            )),
            st.builds(ir.Parallel, body, st.sampled_from([None, 1, -1]),
                      st.sampled_from([None, 1, -1])),
            st.builds(ir.If, cond, body, st.none() | body),
            st.builds(ir.While, cond, body, st.none() | body),
            st.builds(ir.Until, cond, body, st.sampled_from([None, 1, 2, 3])),
            st.builds(ir.Retry, st.sampled_from([-1, 1, 2, 3]), body),
            st.builds(ir.Repeat, st.sampled_from([-1, 0, 1, 2]), body),
            st.builds(ir.Timeout, st.sampled_from([10, 20, 50]), body),
        )

    return st.recursive(base, extend, max_leaves=10)


def fill(stmt: Any, pool: list[ir.Stmt]) -> ir.Stmt:
    """``stmt`` with every :class:`Slot` replaced by its pool block (``succeed`` if none)."""
    if isinstance(stmt, Slot):
        return pool[stmt.index % len(pool)] if pool else ir.Succeed()
    bodies = ir.body_of(stmt)
    if not bodies:
        return stmt
    return ir.map_bodies(stmt, lambda b: [fill(s, pool) for s in b])


def _rename(stmt: ir.Stmt, old: str, new: str) -> ir.Stmt:
    return _rename_stmt(stmt, {old: new})


SKILL_BODY = st.lists(statements(["x", "p"], []), min_size=1, max_size=4)
MAIN_BODY = st.lists(statements(["p", "q"], ["s1", "s2"], "k"), min_size=1, max_size=5)
POOL_SKILL = st.lists(statements(["x", "p"], []), max_size=2)
POOL_MAIN = st.lists(statements(["p", "q"], ["s1", "s2"]), max_size=2)


@st.composite
def programs(draw: st.DrawFn) -> ir.Program:
    """A module: the header, skills ``s1(x)`` and ``s2(y)``, and ``task main``."""
    pool_x = [fill(s, []) for s in draw(POOL_SKILL)]
    s1_body = tuple(fill(s, pool_x) for s in draw(SKILL_BODY))
    if draw(st.booleans()):
        s2_body = tuple(_rename(s, "x", "y") for s in s1_body)
    else:
        s2_body = tuple(_rename(fill(s, pool_x), "x", "y") for s in draw(SKILL_BODY))
    pool = [fill(s, []) for s in draw(POOL_MAIN)]
    main = tuple(fill(s, pool) for s in draw(MAIN_BODY))
    if draw(st.booleans()):
        main = (ir.Set("k", ir.Name("p")), *main)
    clause = st.none() | conditions(["des", "p"])
    p2 = ir.Primitive("P2", (ir.Param("des", LOC),), draw(clause), draw(clause),
                      draw(st.sampled_from([ir.Call("go", _arg("des")), ir.Call("a2")])))
    decls = (
        *HEADER,
        p2,
        ir.Skill("s1", (ir.Param("x", LOC),), s1_body),
        ir.Skill("s2", (ir.Param("y", LOC),), s2_body),
        ir.Skill("main", (), main, is_task=True),
    )
    program = ir.Program((ir.Module("<prop>", decls),), "<prop>")
    sink = DiagnosticSink()
    check_program(program, sink)
    assume(not sink.has_errors)  # `go(k)` before any `set k`
    return program


@settings(max_examples=200, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(programs(), st.integers(0, 2**16))
def test_optimised_programs_tick_the_same_actions(program: ir.Program, seed: int) -> None:
    """The Done-when property: -O0, -O1 and -O2 give the same trace."""
    reference = observe(compile_ir(program, 0).xml or "", seed)
    for level in (1, 2):
        result = compile_ir(program, level)
        assert result.optimized is not None
        sink = DiagnosticSink()
        check_program(result.optimized, sink)
        assert not sink.has_errors, sink.render()
        assert optimize(result.optimized, level, keep=("main",)) is result.optimized
        assert observe(result.xml or "", seed) == reference, f"-O{level} changed the trace"
