"""The ``metaworld:<task>`` world: leaves driven directly, without the compiler.

The example tasks of ``examples/metaworld/`` run through a sequential reference
driver (``run_plan`` over ``REFERENCE_PLANS`` from ``tests/worlds/metaworld_mirror.py``,
the Python mirror of each task's statements); one test checks that the mirror
matches the `.skill` files when the compiler's front end can load them.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pytest
from skillc.runtime.status import Status
from skillc.runtime.worlds.base import LeafSpec, WorldError
from skillc.runtime.worlds.metaworld import (
    AXES,
    TARGETS,
    TASKS,
    MetaWorldWorld,
    leaf_ports,
    resolve_inputs,
)

from tests.worlds.metaworld_mirror import REFERENCE_PLANS, Call, If, Not, Prim, run_plan

pytest.importorskip("metaworld", reason="needs the simulation extra (metaworld, mujoco)")
np = pytest.importorskip("numpy")

pytestmark = pytest.mark.sim

ROOT = Path(__file__).resolve().parents[2]
STDLIB = ROOT / "stdlib_skills" / "metaworld.skill"
EXAMPLES = ROOT / "examples" / "metaworld"

# A few seeds per task; for bin-picking they cover the three branches of its `if`
# (cube in the middle of the bin, near its near wall, near its far wall).
SUCCESS_CASES = [
    ("assembly", 0),
    ("assembly", 5),
    ("bin-picking", 0),
    ("bin-picking", 1),
    ("bin-picking", 9),
    ("button-press", 0),
    ("button-press", 6),
    ("drawer-open", 0),
    ("drawer-open", 7),
    ("hammer", 0),
    ("hammer", 4),
]


def spec(leaf: str, kind: str = "Action") -> LeafSpec:
    return LeafSpec(leaf, kind, {}, f"test/{leaf}")


def run_leaf(world: MetaWorldWorld, leaf_id: str, **inputs: Any) -> tuple[Status, Any]:
    """Run one action leaf to completion; return its status and the leaf."""
    leaf = world.make_leaf(spec(leaf_id))
    status = leaf.on_start(inputs)
    while status is Status.RUNNING:
        world.advance()
        status = leaf.on_running(inputs)
    return status, leaf


def cond(world: MetaWorldWorld, leaf_id: str, **inputs: Any) -> bool:
    return world.make_leaf(spec(leaf_id, "Condition")).on_start(inputs) is Status.SUCCESS


@pytest.fixture(scope="module")
def assembly() -> Any:
    world = MetaWorldWorld("assembly", seed=0)
    yield world
    world.close()


# --------------------------------------------------------------------------- the example tasks


@pytest.mark.parametrize(("task", "seed"), SUCCESS_CASES)
def test_example_task_succeeds(task: str, seed: int) -> None:
    world = MetaWorldWorld(task, seed)
    log: list[str] = []
    try:
        status = run_plan(world, REFERENCE_PLANS[task], log.append)
        report = world.check_goal(task)
        assert status is Status.SUCCESS, "\n".join(log)
        assert report.success, report.detail + "\n" + "\n".join(log)
        assert world.steps <= 500
    finally:
        world.close()


def test_same_seed_same_trajectory() -> None:
    def trajectory(seed: int) -> list[tuple[float, ...]]:
        world = MetaWorldWorld("hammer", seed)
        out: list[tuple[float, ...]] = [tuple(world.obs)]
        plan = REFERENCE_PLANS["hammer"][:1]  # pick the hammer up
        original = world.advance

        def advance() -> None:
            original()
            out.append(tuple(world.obs))

        world.advance = advance  # type: ignore[method-assign]
        assert run_plan(world, plan) is Status.SUCCESS
        world.close()
        return out

    first, second = trajectory(3), trajectory(3)
    assert len(first) > 20
    assert first == second
    assert trajectory(4)[0] != first[0]


# --------------------------------------------------------------------------- the World API


def test_world_identity_and_clock(assembly: MetaWorldWorld) -> None:
    assert assembly.name == "metaworld:assembly"
    assert assembly.tick_period == pytest.approx(0.0125)
    assert "reach" in assembly.leaf_ids() and "solved" in assembly.leaf_ids()


def test_task_names() -> None:
    world = MetaWorldWorld("drawer_open-v3", seed=2, max_steps=3)
    try:
        assert world.name == "metaworld:drawer-open"
        assert world.env_name == "drawer-open-v3"
        before = world.check_goal("drawer-open")
        assert not before.success and "no step" in before.detail
        for _ in range(5):
            world.advance()
        assert world.steps == 3 and world.episode_over
        assert world.sim_time() == pytest.approx(3 * world.tick_period)
        assert not world.check_goal("anything").success
        status, leaf = run_leaf(world, "reach", target="handle")
        assert status is Status.FAILURE and "episode is over" in leaf.message
    finally:
        world.close()
    with pytest.raises(WorldError, match="unknown MetaWorld task"):
        MetaWorldWorld("door-open")


def test_unknown_leaf_and_bad_ports(assembly: MetaWorldWorld) -> None:
    with pytest.raises(WorldError, match="no leaf `fly`"):
        assembly.make_leaf(spec("fly"))
    with pytest.raises(WorldError, match="Condition"):
        assembly.make_leaf(spec("reach", "Condition"))
    with pytest.raises(WorldError, match="not one of"):
        assembly.make_leaf(spec("near", "Condition")).on_start({"target": "moon"})
    with pytest.raises(WorldError, match="needs port `target`"):
        assembly.make_leaf(spec("reach")).on_start({})


def test_conditions(assembly: MetaWorldWorld) -> None:
    assert cond(assembly, "exists", target="nut")
    assert not cond(assembly, "exists", target="cube")
    assert cond(assembly, "near", target="hand")
    assert not cond(assembly, "near", target="hand", dz=0.05)
    assert cond(assembly, "near", target="hand", dz=0.05, axes="xy")
    assert cond(assembly, "at", item="peg", to="goal", tol=1e-9)
    assert not cond(assembly, "at", item="cube", to="goal")
    assert cond(assembly, "gripper_open")
    assert not cond(assembly, "holding")
    assert not cond(assembly, "solved")


# --------------------------------------------------------------------------- leaf behaviour


def test_reach_is_a_p_controller_that_latches_its_goal() -> None:
    world = MetaWorldWorld("button-press", seed=1)
    try:
        start = world.hand()
        status, leaf = run_leaf(world, "reach", target="hand", dz=0.05)
        assert status is Status.SUCCESS
        assert world.hand()[2] == pytest.approx(start[2] + 0.05, abs=0.01)
        assert world.hand()[:2] == pytest.approx(start[:2], abs=0.01)
        # One tick: the motion is gain * (goal clipped to the workspace - hand).
        leaf = world.make_leaf(spec("reach"))
        hand = world.hand()
        expected = 10.0 * (world.clip_to_workspace(hand + np.array([0.01, 0.0, 0.0])) - hand)
        assert leaf.on_start({"target": "hand", "dx": 0.01, "gain": 10.0}) is Status.RUNNING
        assert world._pending == pytest.approx(expected, abs=1e-9)
        assert expected[0] == pytest.approx(0.1)
        leaf.on_halted()
        assert world._pending is None
    finally:
        world.close()


def test_reach_times_out_with_failure() -> None:
    world = MetaWorldWorld("button-press", seed=0)
    try:
        status, leaf = run_leaf(world, "reach", target="button", dy=0.3, budget=12)
        assert status is Status.FAILURE
        assert "budget of 12 steps" in leaf.message
        assert world.steps == 12
    finally:
        world.close()


def test_push_without_contact_and_grasp_on_nothing_fail() -> None:
    world = MetaWorldWorld("bin-picking", seed=0)
    try:
        status, leaf = run_leaf(world, "push", item="cube", to="bin", budget=15)
        assert status is Status.FAILURE and "budget" in leaf.message
        status, leaf = run_leaf(world, "grasp")
        assert status is Status.FAILURE and "nothing" in leaf.message
        status, _ = run_leaf(world, "carry", item="cube", to="bin")
        assert status is Status.FAILURE  # not holding it
        status, _ = run_leaf(world, "release")
        assert status is Status.SUCCESS and cond(world, "gripper_open")
        status, _ = run_leaf(world, "reach", target="peg")
        assert status is Status.FAILURE  # bin-picking has no peg
        before = world.steps
        status, _ = run_leaf(world, "wait", steps=7)
        assert status is Status.SUCCESS and world.steps == before + 7
    finally:
        world.close()


# --------------------------------------------------------------------------- declarations


_DECL = re.compile(r"^(condition|action)\s+(\w+)\((.*?)\)", re.M)
_PARAM = re.compile(r"(\w+)\s*:\s*\w+(?:\s*=\s*([^,]+))?")


def _literal(text: str | None) -> Any:
    if text is None:
        return None
    text = text.strip()
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def test_stdlib_declarations_match_the_leaves() -> None:
    source = STDLIB.read_text(encoding="utf-8")
    declared = {
        name: (
            "Condition" if kind == "condition" else "Action",
            {m.group(1): _literal(m.group(2)) for m in _PARAM.finditer(params)},
        )
        for kind, name, params in _DECL.findall(source)
    }
    assert declared == leaf_ports()
    enums = dict(re.findall(r"enum\s+(\w+)\s*\{([^}]*)\}", source))
    members = {
        name: [m for m in re.sub(r"#[^\n]*", "", body).replace(",", " ").split()]
        for name, body in enums.items()
    }
    assert members["Target"] == list(TARGETS)
    assert members["Axes"] == list(AXES)


def test_every_task_has_an_example() -> None:
    for task in TASKS:
        path = EXAMPLES / f"{task.replace('-', '_')}.skill"
        text = path.read_text(encoding="utf-8")
        assert text.lstrip("# \n").count('import "metaworld"') == 1
        assert f"task {task.replace('-', '_')} {{" in text


# ---- the reference plans are the example files, statement for statement


def _flatten(task: str) -> tuple[Any, ...]:
    """Expand an example task's IR (skills, primitives) into a reference plan."""
    from skillc.compiler import ir
    from skillc.compiler.diagnostics import DiagnosticSink
    from skillc.compiler.frontends.loader import load_program

    sink = DiagnosticSink()
    program = load_program(EXAMPLES / f"{task.replace('-', '_')}.skill", sink)
    assert program is not None and not sink.has_errors, sink.sorted()
    decls = {d.name: d for d in program.decls() if hasattr(d, "name")}

    def value(v: Any, env: Mapping[str, Any]) -> Any:
        if isinstance(v, ir.Name):
            return env.get(v.id, v.id)
        return v.value

    def bind(
        params: tuple[Any, ...], args: tuple[Any, ...], env: Mapping[str, Any]
    ) -> dict[str, Any]:
        bound: dict[str, Any] = {}
        positional = [a for a in args if a.keyword is None]
        for param, arg in zip(params, positional, strict=False):
            bound[param.name] = value(arg.value, env)
        for arg in args:
            if arg.keyword is not None:
                bound[arg.keyword] = value(arg.value, env)
        for param in params:
            if param.name not in bound and param.default is not None:
                bound[param.name] = value(param.default, {})
        return bound

    def leaf_call(call: Any, env: Mapping[str, Any]) -> Call:
        return Call(call.name, **bind(decls[call.name].params, call.args, env))

    def condition(c: Any, env: Mapping[str, Any]) -> Any:
        if isinstance(c, ir.Not):
            return Not(leaf_call(c.operand, env))
        return leaf_call(c, env)

    def conjuncts(c: Any, env: Mapping[str, Any]) -> tuple[Any, ...]:
        if c is None:
            return ()
        if isinstance(c, ir.And):
            return tuple(condition(op, env) for op in c.operands)
        return (condition(c, env),)

    def body(stmts: tuple[Any, ...], env: Mapping[str, Any]) -> tuple[Any, ...]:
        out: list[Any] = []
        for stmt in stmts:
            if isinstance(stmt, ir.Check):
                out.append(condition(stmt.cond, env))
            elif isinstance(stmt, ir.If):
                out.append(
                    If(
                        condition(stmt.cond, env),
                        body(stmt.then, env),
                        body(stmt.orelse or (), env),
                    )
                )
            elif isinstance(stmt, ir.Call):
                callee = decls[stmt.name]
                if isinstance(callee, ir.LeafDecl):
                    out.append(leaf_call(stmt, env))
                elif isinstance(callee, ir.Primitive):
                    inner = bind(callee.params, stmt.args, env)
                    out.append(
                        Prim(
                            do=leaf_call(callee.do, inner),
                            requires=conjuncts(callee.requires, inner),
                            skip_when=conjuncts(callee.skip_when, inner)[0]
                            if callee.skip_when is not None
                            else None,
                        )
                    )
                else:
                    out.append(body(callee.body, bind(callee.params, stmt.args, env)))
            else:  # pragma: no cover - the examples use nothing else
                raise AssertionError(f"unexpected statement {stmt!r}")
        return tuple(out)

    tasks = [d for d in program.root_module.decls if isinstance(d, ir.Skill) and d.is_task]
    assert [t.name for t in tasks] == [task.replace("-", "_")]
    return body(tasks[0].body, {})


def _normal(step: Any) -> Any:
    """A plan with every leaf call's inputs resolved (types converted, defaults filled)."""
    if isinstance(step, tuple):
        return tuple(_normal(s) for s in step)
    if isinstance(step, Call):
        return (step.leaf, tuple(sorted(resolve_inputs(step.leaf, step.args).items())))
    if isinstance(step, Not):
        return ("not", _normal(step.call))
    if isinstance(step, Prim):
        return ("prim", _normal(step.do), _normal(step.requires), _normal(step.skip_when))
    if isinstance(step, If):
        return ("if", _normal(step.cond), _normal(step.then), _normal(step.orelse))
    return step


@pytest.mark.parametrize("task", sorted(TASKS))
def test_reference_plan_matches_the_example_file(task: str) -> None:
    pytest.importorskip("skillc.compiler.frontends.loader", reason="the compiler front end")
    assert _normal(_flatten(task)) == _normal(REFERENCE_PLANS[task])


# --------------------------------------------------------------------------- through the executor


@pytest.mark.parametrize("task", sorted(TASKS))
def test_compiled_example_runs_in_the_executor(task: str) -> None:
    """The real pipeline: compile the example, load the XML against the world, run it."""
    api = pytest.importorskip("skillc.compiler.api", reason="the compiler")
    loader = pytest.importorskip("skillc.runtime.loader", reason="the executor")
    executor = pytest.importorskip("skillc.runtime.executor", reason="the executor")
    compiled = api.compile_path(EXAMPLES / f"{task.replace('-', '_')}.skill")
    assert compiled.ok and compiled.xml is not None, compiled.render()
    document = loader.parse_string(compiled.xml, source=f"{task} (compiled)")
    world = MetaWorldWorld(task, seed=0)
    try:
        result = executor.run(loader.build_tree(document, world), world, 600)
        report = world.check_goal(task)
        assert result.status is Status.SUCCESS, result.messages
        assert report.success, report.detail
    finally:
        world.close()
