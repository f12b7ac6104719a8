"""A small evaluator of IR policies: which actions one decision runs in a given state.

It gives the statements BehaviorTree.CPP's meaning for synchronous leaves
that succeed at once (conditions answer from a function, actions and calls
succeed and are recorded), which is all a learned decision needs: Sequence,
Fallback, Parallel (``success``/``failure`` counts), ``check``, ``succeed``,
``fail``, calls.  The XML check in :mod:`.verify` runs the compiled tree in
the executor instead; this one is fast enough for exhaustive property tests.
"""

from __future__ import annotations

from collections.abc import Callable

from ... import ir

ConditionValue = Callable[[ir.Call], bool]


def eval_cond(cond: ir.Cond, value: ConditionValue) -> bool:
    """The truth of a condition expression."""
    if isinstance(cond, ir.Call):
        return value(cond)
    if isinstance(cond, ir.Not):
        return not eval_cond(cond.operand, value)
    if isinstance(cond, ir.And):
        return all(eval_cond(op, value) for op in cond.operands)
    if isinstance(cond, ir.Or):
        return any(eval_cond(op, value) for op in cond.operands)
    if isinstance(cond, ir.Const):
        return cond.value
    raise TypeError(f"not a condition: {type(cond).__name__}")


def run_decision(stmt: ir.Stmt, value: ConditionValue) -> tuple[bool, list[ir.Call]]:
    """(success, the calls run in order) for one tick of ``stmt`` whose calls all succeed."""
    calls: list[ir.Call] = []
    ok = _run(stmt, value, calls)
    return ok, calls


def _run(stmt: ir.Stmt, value: ConditionValue, calls: list[ir.Call]) -> bool:
    if isinstance(stmt, ir.Call):
        calls.append(stmt)
        return True
    if isinstance(stmt, ir.Check):
        return eval_cond(stmt.cond, value)
    if isinstance(stmt, ir.Succeed):
        return True
    if isinstance(stmt, ir.Fail):
        return False
    if isinstance(stmt, ir.Sequence):
        return all(_run(s, value, calls) for s in stmt.body)
    if isinstance(stmt, ir.Fallback):
        return any(_run(s, value, calls) for s in stmt.body)
    if isinstance(stmt, ir.Parallel):
        n = len(stmt.body)
        need = n if stmt.success is None or stmt.success < 0 else stmt.success
        fail_at = 1 if stmt.failure is None else (n if stmt.failure < 0 else stmt.failure)
        successes = failures = 0
        for s in stmt.body:
            if _run(s, value, calls):
                successes += 1
            else:
                failures += 1
            if successes >= need:
                return True
            if failures >= fail_at or n - failures < need:
                return False
        return successes >= need
    raise TypeError(f"the evaluator does not run {type(stmt).__name__}")
