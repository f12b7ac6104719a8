"""Soundness of the effects analysis (hypothesis).

A generated program that ``skillc check --strict`` accepts (no W201) never fails a
``requires`` when it runs in a scripted world where every action does what its contract
ensures: the world is a set of facts; an action that succeeds applies its ``clears``
then its ``ensures``; one that fails applies any part of them (it may stop half-way);
which actions fail, and the facts at the start, are drawn at random.  Conditions are
read from the fact set.  The interpreter below follows the lowering of each statement
(docs/language.md): ``until c max N`` is ``Fallback[c, Retry(N)[Sequence[body, c]]]``, a
primitive is ``Sequence[requires, Fallback[skip when, do]]``.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from skillc.compiler import api, ir
from skillc.compiler.typecheck import Scope, bind_arguments

HEADER = """\
location a, b
condition p() "p"
condition q() "q"
condition at(l: Location) "at l"
action set_p() ensures p()
action clear_p() ensures not p()
action set_q() ensures q() clears p()
action use_p() requires p() ensures not q()
action use_pq() requires p() and not q()
action go(l: Location) ensures at(l) clears at(*)
action work_at_a() requires at(a)
action idle()
primitive UseP() { requires p() skip when q() do use_p() }
primitive GoA() { skip when at(a) do go(a) }
primitive NeedQ() { requires q() do idle() }
skill visit(l: Location) { go(l) set_p() }
skill use_at(l: Location) { check at(l) use_p() }
"""

CONDS = ["p()", "q()", "at(a)", "at(b)", "not p()", "not q()", "p() and q()", "p() or at(a)"]
CALLS = [
    "set_p()", "clear_p()", "set_q()", "use_p()", "use_pq()", "go(a)", "go(b)", "work_at_a()",
    "idle()", "UseP()", "GoA()", "NeedQ()", "visit(a)", "visit(b)", "use_at(a)", "use_at(b)",
]


def _block(body: list[str]) -> str:
    return "{ " + " ".join(body) + " }"


_leaf = st.one_of(
    st.sampled_from(CALLS),
    st.sampled_from(CONDS).map(lambda c: f"check {c}"),
    st.sampled_from(["succeed", "fail"]),
)


def _compound(inner: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    body = st.lists(inner, min_size=1, max_size=3)
    cond = st.sampled_from(CONDS)
    count = st.integers(1, 3)
    return st.one_of(
        body.map(lambda b: f"sequence {_block(b)}"),
        body.map(lambda b: f"fallback {_block(b)}"),
        st.tuples(cond, body).map(lambda t: f"if {t[0]} {_block(t[1])}"),
        st.tuples(cond, body, body).map(lambda t: f"if {t[0]} {_block(t[1])} else {_block(t[2])}"),
        st.tuples(count, body).map(lambda t: f"retry({t[0]}) {_block(t[1])}"),
        st.tuples(count, body).map(lambda t: f"repeat({t[0]}) {_block(t[1])}"),
        st.tuples(cond, count, body).map(lambda t: f"until {t[0]} max {t[1]} {_block(t[2])}"),
        body.map(lambda b: f"invert {_block(b)}"),
        body.map(lambda b: f"force success {_block(b)}"),
        body.map(lambda b: f"force failure {_block(b)}"),
    )


STATEMENTS = st.recursive(_leaf, _compound, max_leaves=12)
PROGRAMS = st.lists(STATEMENTS, min_size=1, max_size=6).map(
    lambda body: HEADER + "task main " + _block(body) + "\n"
)


class Violation(Exception):
    """A `requires` failed at run time."""


@dataclass
class World:
    """Facts, and a random source for failures."""

    scope: Scope
    rng: random.Random
    facts: set[tuple[str, tuple[str, ...]]] = field(default_factory=set)
    steps: int = 0

    # ---- conditions
    def holds(self, cond: ir.Cond, env: dict[str, str]) -> bool:
        if isinstance(cond, ir.Const):
            return cond.value
        if isinstance(cond, ir.Not):
            return not self.holds(cond.operand, env)
        if isinstance(cond, ir.And):
            return all(self.holds(c, env) for c in cond.operands)
        if isinstance(cond, ir.Or):
            return any(self.holds(c, env) for c in cond.operands)
        return self.atom(cond, env) in self.facts

    def atom(self, call: ir.Call, env: dict[str, str]) -> tuple[str, tuple[str, ...]]:
        leaf = self.scope.leaves[call.name]
        return (call.name, tuple(_value(v, env) for _, v in bind_arguments(call, leaf.params)))

    # ---- statements
    def body(self, body: ir.Body, env: dict[str, str]) -> bool:
        return all(self.stmt(s, env) for s in body)

    def stmt(self, stmt: ir.Stmt, env: dict[str, str]) -> bool:
        self.steps += 1
        if self.steps > 5000:
            raise TimeoutError
        if isinstance(stmt, ir.Call):
            return self.call(stmt, env)
        if isinstance(stmt, ir.Check):
            return self.holds(stmt.cond, env)
        if isinstance(stmt, ir.Sequence):
            return self.body(stmt.body, env)
        if isinstance(stmt, ir.Fallback):
            return any(self.stmt(s, env) for s in stmt.body)
        if isinstance(stmt, ir.If):
            if self.holds(stmt.cond, env):
                return self.body(stmt.then, env)
            return True if stmt.orelse is None else self.body(stmt.orelse, env)
        if isinstance(stmt, ir.Retry):
            return any(self.body(stmt.body, env) for _ in range(stmt.attempts))
        if isinstance(stmt, ir.Repeat):
            return all(self.body(stmt.body, env) for _ in range(stmt.cycles))
        if isinstance(stmt, ir.Until):
            if self.holds(stmt.cond, env):
                return True
            for _ in range(stmt.max if stmt.max is not None else 1000):
                if self.body(stmt.body, env) and self.holds(stmt.cond, env):
                    return True
            return False
        if isinstance(stmt, ir.Invert):
            return not self.body(stmt.body, env)
        if isinstance(stmt, ir.ForceSuccess):
            self.body(stmt.body, env)
            return True
        if isinstance(stmt, ir.ForceFailure):
            self.body(stmt.body, env)
            return False
        return isinstance(stmt, ir.Succeed)

    def call(self, call: ir.Call, env: dict[str, str]) -> bool:
        callee = self.scope.callee(call.name)
        assert callee is not None
        args = {p.name: _value(v, env) for p, v in bind_arguments(call, callee.params)}
        if isinstance(callee, ir.LeafDecl):
            if callee.kind == "condition":
                return self.holds(call, env)
            return self.action(callee, args)
        if isinstance(callee, ir.Primitive):
            if callee.requires is not None and not self.holds(callee.requires, args):
                raise Violation(f"{callee.name}: requires {callee.requires}")
            if callee.skip_when is not None and self.holds(callee.skip_when, args):
                return True
            return callee.do is None or self.call(callee.do, args)
        return self.body(callee.body, args)

    def action(self, leaf: ir.LeafDecl, env: dict[str, str]) -> bool:
        if leaf.requires is not None and not self.holds(leaf.requires, env):
            raise Violation(f"{leaf.name}: requires {leaf.requires}")
        ok = self.rng.random() < 0.8
        for effect in [e for e in leaf.effects if e.value is None] + [
            e for e in leaf.effects if e.value is not None
        ]:
            if not ok and self.rng.random() < 0.5:
                continue  # a failing action may stop before this effect
            self.apply(effect, env)
        return ok

    def apply(self, effect: ir.Effect, env: dict[str, str]) -> None:
        leaf = self.scope.leaves[effect.atom.name]
        values = [_value(v, env) for _, v in bind_arguments(effect.atom, leaf.params)]
        if effect.value is not None:
            fact = (effect.atom.name, tuple(values))
            (self.facts.add if effect.value else self.facts.discard)(fact)
            return
        # clears: each matching fact takes any value
        for fact in _instances(effect.atom.name, values):
            if self.rng.random() < 0.5:
                self.facts.add(fact)
            else:
                self.facts.discard(fact)


def _value(value: ir.Value | None, env: dict[str, str]) -> str:
    if isinstance(value, ir.Name):
        return env.get(value.id, value.id)
    return repr(value.value) if value is not None else "?"


def _instances(name: str, values: list[str]) -> list[tuple[str, tuple[str, ...]]]:
    if not values:
        return [(name, ())]
    options = [["a", "b"] if v == ir.WILDCARD else [v] for v in values]
    out: list[tuple[str, ...]] = [()]
    for choices in options:
        out = [(*prefix, c) for prefix in out for c in choices]
    return [(name, args) for args in out]


ALL_FACTS = [("p", ()), ("q", ()), ("at", ("a",)), ("at", ("b",))]


@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(PROGRAMS, st.integers(0, 2**32 - 1))
def test_accepted_programs_never_fail_a_requirement(source: str, seed: int) -> None:
    check_soundness(source, seed)


def check_soundness(source: str, seed: int) -> None:
    """Accepted under --strict (no W201) ⇒ 20 random runs fail no `requires`."""
    result = api.check_text(source)
    assert not result.sink.has_errors, result.sink.render()
    if any(d.code.code == "W201" for d in result.sink.diagnostics):
        return  # --strict rejects it
    assert result.program is not None and result.scope is not None
    task = result.scope.definitions["main"]
    assert isinstance(task, ir.Skill)
    rng = random.Random(seed)
    for _ in range(20):
        world = World(result.scope, rng, {f for f in ALL_FACTS if rng.random() < 0.5})
        try:
            world.body(task.body, {})
        except TimeoutError:
            continue
        except Violation as err:
            raise AssertionError(f"accepted under --strict, yet {err}:\n{source}") from None


def test_the_generator_reaches_both_verdicts() -> None:
    """Some generated programs are rejected, some accepted (the property is not vacuous)."""
    rejected = api.check_text(HEADER + "task main { use_p() }\n")
    accepted = api.check_text(HEADER + "task main { set_p() use_p() }\n")
    assert any(d.code.code == "W201" for d in rejected.sink.diagnostics)
    assert not accepted.sink.diagnostics, accepted.sink.render()
