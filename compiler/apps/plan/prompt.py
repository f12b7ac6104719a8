"""The Decider's prompt: the library top-down by level under a token budget, symbols, scene.

As in the Fast Learner paper (section III-B) the context lists the library's
skills from the highest level down, so that when the budget runs out it is the
primitives' details that are cut, never the composite skills that do most of
the work.  Tokens are estimated as characters / 4 (no tokenizer needed).
"""

from __future__ import annotations

from collections.abc import Sequence

from ...library import Entry, library_index
from ...typecheck import Scope

DEFAULT_BUDGET = 1500
"""Estimated tokens for the library part of the prompt."""

SYSTEM = (
    "You are the Decider of a robot planner. You write plans in the .skill language: "
    "one `task plan { ... }` whose body is a sequence of calls to the skills listed below, "
    "one call per line, with arguments from the listed symbols and enum members. "
    "Use only the listed skills and symbols. Answer with the plan only, in a ```skill block."
)


def estimate_tokens(text: str) -> int:
    """A tokenizer-free estimate: about four characters per token."""
    return (len(text) + 3) // 4


def library_context(scope: Scope, budget: int = DEFAULT_BUDGET) -> tuple[str, int]:
    """The callable skills, highest level first, as long as they fit ``budget``; and how many."""
    lines: list[str] = []
    used = 0
    shown = 0
    entries = [e for e in library_index(scope) if e.kind in ("skill", "primitive")]
    for entry in entries:
        line = _entry_line(entry)
        cost = estimate_tokens(line)
        if used + cost > budget and shown:
            lines.append(f"# ... {len(entries) - shown} lower-level skills left out (budget)")
            break
        lines.append(line)
        used += cost
        shown += 1
    return "\n".join(lines), shown


def _entry_line(entry: Entry) -> str:
    text = f"[level {entry.level}] {entry.signature}"
    if entry.description:
        text += f"  -- {entry.description}"
    return text


def symbols_context(scope: Scope) -> str:
    """The world's objects, locations and enums, one line each."""
    objects = sorted(n for n, d in scope.symbols.items() if d.kind == "object")
    places = sorted(n for n, d in scope.symbols.items() if d.kind == "location")
    lines = []
    if objects:
        lines.append(f"objects (type Object, also usable as Location): {', '.join(objects)}")
    if places:
        lines.append(f"locations (type Location): {', '.join(places)}")
    for enum in scope.enums.values():
        lines.append(f"enum {enum.name}: {', '.join(enum.members)}")
    return "\n".join(lines)


def build_messages(
    instruction: str,
    scope: Scope,
    imports: Sequence[str],
    scene: str | None = None,
    feedback: Sequence[tuple[str, str]] = (),
    budget: int = DEFAULT_BUDGET,
) -> list[dict[str, str]]:
    """The chat for one round: system, library, symbols, scene, instruction, then repairs.

    ``feedback`` holds ``(previous answer, the Critic's diagnostics)`` pairs, in order.
    """
    library, _ = library_context(scope, budget)
    head = "".join(f'import "{name}"\n' for name in imports)
    user = [
        "Skills (highest level first):",
        library,
        "",
        "Symbols:",
        symbols_context(scope),
    ]
    if scene:
        user += ["", "Scene:", scene]
    user += [
        "",
        "Write the plan as:",
        f"```skill\n{head}task plan {{\n    SKILL(ARG, ...)\n}}\n```",
        "",
        f"Instruction: {instruction}",
    ]
    messages = [
        {"role": "system", "content": SYSTEM},
        {"role": "user", "content": "\n".join(user)},
    ]
    for answer, diagnostics in feedback:
        messages.append({"role": "assistant", "content": answer})
        messages.append({
            "role": "user",
            "content": "The Critic rejected that plan:\n" + diagnostics
            + "\nWrite the corrected plan.",
        })
    return messages


def compact_prompt(
    instruction: str, scope: Scope, scene: str | None = None,
    feedback: Sequence[tuple[str, str]] = (),
) -> str:
    """The short prompt of the local model (and of its training pairs): no prose, no examples."""
    from ...frontends.plan.grammar import plan_callables

    skills = ", ".join(
        f"{c.name}({', '.join(t for _, t in c.params)})" for c in plan_callables(scope)
    )
    lines = [f"Skills: {skills}", symbols_context(scope)]
    if scene:
        lines.append(f"Scene: {scene}")
    lines.append(f"Instruction: {instruction}")
    for answer, diagnostics in feedback[-1:]:  # only the last repair: the context is small
        lines.append(f"Rejected plan:\n{answer}\nBecause:\n{diagnostics}")
    return "\n".join(lines)
