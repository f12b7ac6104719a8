"""The Critic: type check (and effects), a dry run in the scripted world, a run in the simulator.

Every verdict carries its problems in *source terms* — the plan's line and
the call — so that the Decider can be told what to repair.  The static
contract check (``requires``/``ensures`` along the plan) is the analysis of
:mod:`skillc.compiler.effects`, which ``check_program`` runs; its warnings
W201 at the plan's lines (a ``requires`` that may not hold) is a *refusal*
here, as with ``--strict``: such a plan goes back to the Decider.
"""

from __future__ import annotations

import contextlib
import importlib.util
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ... import api
from ...diagnostics import Diagnostic
from ...frontends.plan import PLAN_TASK, Problem, line_offset

EFFECTS_AVAILABLE = importlib.util.find_spec("skillc.compiler.effects") is not None
"""Whether the static requires/ensures analysis is installed (it runs inside the checker)."""

PLAN_SHOWN = "<plan>"
DRY_RUN_MAX_TICKS = 10_000
SIM_MAX_TICKS = 20_000


@dataclass
class Verdict:
    """What the Critic found at one stage."""

    ok: bool
    problems: list[Problem] = field(default_factory=list)
    xml: str | None = None
    detail: str = ""


def typecheck(source: str, include: Sequence[Path], offset: int = 0) -> Verdict:
    """Parse and type-check the plan against the library; lower it to XML when it checks."""
    result = api.compile_text(source, main=PLAN_TASK, shown=PLAN_SHOWN, include=tuple(include))
    problems = []
    for diag in result.sink.sorted():
        origin = diag.origin
        in_plan = origin is not None and origin.source == PLAN_SHOWN
        if not (diag.is_error or (in_plan and _is_effect_warning(diag))):
            continue
        line = origin.line if in_plan and origin is not None else 0
        col = origin.col if in_plan and origin is not None else 0
        text = diag.message + (f" ({diag.hint})" if diag.hint else "")
        problems.append(Problem(text, line, col, offset + line_offset(source, line, col)))
    ok = result.ok and result.xml is not None and not problems
    return Verdict(ok, problems, result.xml if ok else None)


REFUSED_EFFECT_CODES = frozenset({"W201"})
"""Effect warnings that refuse a plan: a ``requires`` that may not hold (W201).  A step
that does nothing (W202) is left in: harmless, and often a safe re-check."""


def _is_effect_warning(diag: Diagnostic) -> bool:
    """A W201 of the effects analysis: in a plan, an unproven ``requires`` is refused."""
    return EFFECTS_AVAILABLE and diag.code.code in REFUSED_EFFECT_CODES


def _document_and_world(xml: str, world_name: str, seed: int, options: Mapping[str, Any]) -> Any:
    from skillc.runtime.loader import parse_string
    from skillc.runtime.worlds import make_world
    from skillc.runtime.worlds.history import with_history

    doc = parse_string(xml, source=PLAN_SHOWN)
    declared = doc.declared_leaves()
    world = with_history(make_world(world_name, seed=seed, leaves=declared, **options), declared)
    return doc, world


def _steps(source: str) -> list[tuple[int, str]]:
    """``(line, call text)`` of each top-level step of the plan (for messages)."""
    steps = []
    inside = False
    for number, raw in enumerate(source.splitlines(), start=1):
        text = raw.split("#", 1)[0].strip()
        if text.startswith("task "):
            inside = True
            continue
        if inside and text and text not in ("}", "{") and not text.startswith('"'):
            steps.append((number, text))
    return steps


def execute(
    xml: str, source: str, world_name: str, seed: int = 0, goal: str | None = None,
    options: Mapping[str, Any] | None = None, max_ticks: int = SIM_MAX_TICKS,
) -> Verdict:
    """Run the plan's tree in a world; with ``goal``, check it after the run.

    A failed run is reported at the plan step whose subtree failed (the trace's
    top-level calls), e.g. ``line 3: `ClosePump()` failed: ...``.
    """
    from skillc.runtime.executor import run
    from skillc.runtime.loader import build_tree
    from skillc.runtime.worlds.base import WorldError

    try:
        doc, world = _document_and_world(xml, world_name, seed, options or {})
    except WorldError as exc:
        return Verdict(False, [Problem(f"the {world_name} world cannot start: {exc}")])
    try:
        tree = build_tree(doc, world, main=PLAN_TASK, trace=True)
        result = run(tree, world, max_ticks)
        problems: list[Problem] = []
        detail = f"{result.status.value} after {result.ticks} ticks"
        if not result.ok:
            problems.append(_failed_step(source, result.trace or [], world_name, detail))
        if goal is not None:
            report = world.check_goal(goal)
            detail += f"; goal {goal}: {'PASS' if report.success else 'FAIL'}"
            if report.detail:
                detail += f" ({report.detail})"
            if not report.success:
                problems.append(Problem(
                    f"the plan ran ({result.status.value}) but goal `{goal}` does not hold: "
                    f"{report.detail}"))
        return Verdict(not problems, problems, xml, detail)
    except WorldError as exc:
        return Verdict(False, [Problem(f"the {world_name} world failed: {exc}")], xml)
    finally:
        with contextlib.suppress(Exception):  # closing must not hide the verdict
            world.close()


def _failed_step(source: str, trace: list[dict[str, Any]], world_name: str,
                 detail: str) -> Problem:
    """The step to blame: the last failing leaf of the trace, placed in the plan's steps."""
    steps = _steps(source)
    failed = [r for r in trace if str(r.get("status", "")).upper() == "FAILURE"]
    leaf = str(failed[-1].get("id") or failed[-1].get("name") or "") if failed else ""
    for record in reversed(failed):
        path = record.get("path") or record.get("tree") or ""
        for number, text in reversed(steps):
            callee = text.split("(", 1)[0]
            if callee and callee in str(path):
                return Problem(f"`{text}` failed in the {world_name} world "
                               f"(leaf `{leaf}`; {detail})", number, 1,
                               line_offset(source, number, 1))
    where = f" (last failing leaf `{leaf}`)" if leaf else ""
    return Problem(f"the plan failed in the {world_name} world{where}: {detail}")


def dry_run(xml: str, source: str) -> Verdict:
    """Run the tree in the scripted world (every leaf succeeds): it loads, binds and ends."""
    return execute(xml, source, "scripted", max_ticks=DRY_RUN_MAX_TICKS)


def scene_text(world_name: str, seed: int, options: Mapping[str, Any] | None = None) -> str | None:
    """The scene as text for the prompt (what the world exposes; None when nothing)."""
    if world_name != "assembly":
        return None
    from skillc.runtime.worlds import make_world

    world = make_world("assembly", seed=seed, **(options or {}))
    try:
        return assembly_scene(bool(getattr(world, "sim_card_face_down", False)))
    finally:
        world.close()


def assembly_scene(face_down: bool) -> str:
    """The assembly cell's scene text (what the Decider is told about the start state)."""
    return (
        "front_camera, ffc and sim_card lie in material_box; the suction cup is parked; "
        f"the pump is off. sim_card lies face {'down' if face_down else 'up'}"
        + (" (it must be flipped on the platform before it is assembled)." if face_down
           else ".")
    )
