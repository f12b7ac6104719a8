"""Rules → IR: the learned policy as a behavior tree, and the module around it.

Shapes of the policy (one *decision*: run the action picked for the current state):

* ``parallel`` — BT-Espresso (Algorithm 2): a Parallel root; per action a
  Sequence of the action's condition (a Fallback over its minterms, each a
  Sequence of conditions — what ``check`` of a DNF lowers to) and the action.
  The conditions are mutually exclusive, so exactly one branch runs; the
  root uses ``success=1, failure=N`` so that it returns that branch's status.
* ``fallback`` — a Fallback root with the same branches in priority order
  (the order the demonstrations first used each action).  It evaluates one
  branch after the other and runs one action.  When that action fails, the
  Fallback goes on with the branches after it, evaluated on the state as it
  is then, so at most the policy's choice for the new state runs next.
* ``tree`` — the paper's naive Algorithm 1 (DT_TO_BT) on the decision tree
  itself: per test a Fallback of ``Sequence[c, …]`` and ``Sequence[not c, …]``.

With history features each branch first calls ``note_action("A")`` so that
``last_action_is`` can see the decision on later ticks.  A final-state class
(``DONE``) is a branch that just succeeds.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import PurePath

from ... import ir
from .cart import Predicate, Rules
from .data import HISTORY_ACTION, HISTORY_CONDITION, Demonstrations
from .features import DONE, FeatureSpace

SHAPES: tuple[str, ...] = ("parallel", "fallback", "tree")
"""The policy shapes :func:`policy_statement` builds."""

_GEN = ir.Origin("<learned>", kind="generated")


def numeric_leaf_name(name: str) -> str:
    """The condition that compares numeric feature ``name(...)`` with a limit."""
    return f"{name}_at_most"


@dataclass(frozen=True, slots=True)
class Vocabulary:
    """How predicates and labels become IR calls."""

    space: FeatureSpace
    rules: Rules
    calls: dict[str, ir.Call]
    """Action label → call."""
    history: bool
    variables: tuple[Predicate, ...]
    """The variables of the minimised cubes (the tree's predicates, or more)."""
    factor: bool = True
    """Factor common literals out of a condition's terms (:meth:`dnf`); False keeps the
    sum of products as it is (``--minimizer none``: the decision tree's paths)."""

    def predicate(self, p: Predicate) -> ir.Call:
        """The condition call of a predicate."""
        col = self.space.columns[p.column]
        if p.limit is None:
            return col.call
        call = col.call
        return ir.Call(
            numeric_leaf_name(call.name), (*call.args, ir.Arg(ir.Literal(float(p.limit))))
        )

    def literal(self, index: int, value: bool) -> ir.Cond:
        """A predicate or its negation."""
        call = self.predicate(self.variables[index])
        return call if value else ir.Not(call)

    def cube(self, cube: str) -> ir.Cond:
        """A minterm: the conjunction of its literals (``true`` for the empty cube)."""
        lits = [self.literal(i, c == "1") for i, c in enumerate(cube) if c != "-"]
        if not lits:
            return ir.Const(True)
        return lits[0] if len(lits) == 1 else ir.And(tuple(lits))

    def dnf(self, cubes: Sequence[str]) -> ir.Cond:
        """A disjunction of minterms (``false`` for none), common literals factored out.

        ``a and b or a and c`` is written ``a and (b or c)``: greedily, the literal
        shared by most terms first (then the lowest variable, positive first).
        """
        if not cubes:
            return ir.Const(False)
        if any(c.count("-") == len(c) for c in cubes):
            return ir.Const(True)
        if len(cubes) == 1:
            return self.cube(cubes[0])
        if not self.factor:
            return ir.Or(tuple(self.cube(c) for c in cubes))
        counts: dict[tuple[int, str], int] = {}
        for c in cubes:
            for i, ch in enumerate(c):
                if ch != "-":
                    counts[(i, ch)] = counts.get((i, ch), 0) + 1
        (index, value), n = min(counts.items(), key=lambda kv: (-kv[1], kv[0][0], kv[0][1] != "1"))
        if n < 2:
            return ir.Or(tuple(self.cube(c) for c in cubes))
        shared = [c[:index] + "-" + c[index + 1 :] for c in cubes if c[index] == value]
        others = [c for c in cubes if c[index] != value]
        rest = self.dnf(shared)
        literal = self.literal(index, value == "1")
        factored = literal if isinstance(rest, ir.Const) else _join(ir.And, (literal, rest))
        if not others:
            return factored
        return _join(ir.Or, (factored, self.dnf(others)))

    def act(self, label: str) -> tuple[ir.Stmt, ...]:
        """What a branch does: note the action and run it; succeed for a final state."""
        if label == DONE:
            return (ir.Succeed(),)
        call = self.calls[label]
        run = ir.Call(call.name, call.args)
        if not self.history:
            return (run,)
        note = ir.Call(HISTORY_ACTION, (ir.Arg(ir.Literal(label)),))
        return (note, run)


def _join(kind: type[ir.And | ir.Or], parts: Sequence[ir.Cond]) -> ir.Cond:
    """``kind`` of ``parts``, nested ``kind``s flattened."""
    flat: list[ir.Cond] = []
    for part in parts:
        flat.extend(part.operands if isinstance(part, kind) else (part,))
    return flat[0] if len(flat) == 1 else kind(tuple(flat))


def branch(vocab: Vocabulary, cond: ir.Cond, label: str) -> ir.Stmt:
    """``sequence { check cond; note_action(...); A }`` (no check when cond is ``true``)."""
    body = vocab.act(label)
    if isinstance(cond, ir.Const) and cond.value:
        return body[0] if len(body) == 1 else ir.Sequence(body)
    return ir.Sequence((ir.Check(cond), *body))


def class_order(rules: Rules, demos: Demonstrations | None) -> list[int]:
    """Classes in the order the demonstrations first use them, final state last."""
    first: dict[str, int] = {}
    if demos is not None:
        for step in demos.steps:
            label = step.action if step.action is not None else DONE
            first.setdefault(label, len(first))
    return sorted(
        range(len(rules.classes)),
        key=lambda i: (rules.classes[i] == DONE, first.get(rules.classes[i], len(first)), rules.classes[i]),
    )


def policy_statement(
    vocab: Vocabulary, dnfs: dict[int, list[str]], shape: str, order: Sequence[int]
) -> ir.Stmt:
    """The learned decision as one statement, in ``shape``."""
    if shape == "tree":
        return algorithm1(vocab, vocab.rules.tree)
    branches = [branch(vocab, vocab.dnf(dnfs[i]), vocab.rules.classes[i]) for i in order if dnfs.get(i)]
    if len(branches) == 1:
        return branches[0]
    if shape == "parallel":
        return ir.Parallel(tuple(branches), success=1, failure=len(branches))
    if shape == "fallback":
        return ir.Fallback(tuple(branches))
    raise ValueError(f"unknown shape {shape!r}; known: {', '.join(SHAPES)}")


def algorithm1(vocab: Vocabulary, node: tuple[object, ...]) -> ir.Stmt:
    """DT_TO_BT: a leaf is its action; a test is Fallback[Seq[c, true], Seq[not c, false]]."""
    if len(node) == 1:
        body = vocab.act(vocab.rules.classes[int(node[0])])  # type: ignore[call-overload]
        return body[0] if len(body) == 1 else ir.Sequence(body)
    index, if_true, if_false = node
    cond = vocab.predicate(vocab.rules.predicates[int(index)])  # type: ignore[call-overload]

    def side(c: ir.Cond, child: tuple[object, ...]) -> ir.Stmt:
        sub = algorithm1(vocab, child)
        inner = sub.body if isinstance(sub, ir.Sequence) else (sub,)
        return ir.Sequence((ir.Check(c), *inner))

    return ir.Fallback((side(cond, if_true), side(ir.Not(cond), if_false)))  # type: ignore[arg-type]


# --------------------------------------------------------------------------- the module


def history_declarations() -> tuple[ir.LeafDecl, ...]:
    """``last_action_is`` and ``note_action``: the action history that worlds keep."""
    return (
        ir.LeafDecl(
            "condition",
            HISTORY_CONDITION,
            (ir.Param("k", ir.TypeRef("Int")), ir.Param("action", ir.TypeRef("String"))),
            "The k-th most recent action noted with note_action is `action` (k = 1: the last one).",
        ),
        ir.LeafDecl(
            "action",
            HISTORY_ACTION,
            (ir.Param("action", ir.TypeRef("String")),),
            "Note that the learned policy chose `action` (for last_action_is).",
        ),
    )


def numeric_declarations(vocab: Vocabulary, demos: Demonstrations) -> list[ir.LeafDecl]:
    """One ``NAME_at_most(args..., limit: Float)`` condition per numeric feature the tree tests."""
    seen: dict[str, ir.LeafDecl] = {}
    for p in (*vocab.rules.predicates, *vocab.variables):
        if p.limit is None:
            continue
        call = vocab.space.columns[p.column].call
        name = numeric_leaf_name(call.name)
        if name in seen:
            continue
        params = demos.param_types.get(call.name, ())
        seen[name] = ir.LeafDecl(
            "condition",
            name,
            (*params, ir.Param("limit", ir.TypeRef("Float"))),
            f"The numeric feature {call.name}(...) is at most `limit` (learned threshold).",
        )
    return [seen[k] for k in sorted(seen)]


def learned_module(
    *,
    demos: Demonstrations,
    vocab: Vocabulary,
    policy: ir.Stmt,
    done: ir.Cond | None,
    name: str,
    max_decisions: int,
    path: str,
) -> ir.Module:
    """The learned file: imports, declarations, ``task NAME`` and ``skill NAME_episode``."""
    decls: list[ir.Decl] = [ir.Import(lib) for lib in demos.imports]
    decls.extend(demos.declarations)
    decls.extend(numeric_declarations(vocab, demos))
    if vocab.history:
        decls.extend(history_declarations())
    decls.append(
        ir.Skill(
            name,
            (),
            (policy,),
            f"One decision of the policy learned from {PurePath(demos.path).name}: run the action it picks "
            "for the current state.",
            is_task=True,
        )
    )
    if done is not None:
        decls.append(
            ir.Skill(
                f"{name}_episode",
                (),
                (ir.Until(done, (ir.Call(name),), max=max_decisions),),
                f"Decide and act with `{name}` until the demonstrations' final state holds "
                f"(at most {max_decisions} decisions).",
            )
        )
    return ir.Module(path, tuple(decls), origin=_GEN)
