"""The Learner: store a plan that passed the Critic as a new skill of the library.

The plan ``task plan { … }`` becomes ``skill NAME(part: Object, …) { … }``:
every object or location the plan names becomes a parameter (first use
first), exactly as dialogue teaching generalises a taught procedure
(:func:`skillc.compiler.frontends.dialogue.generation.generalise`); enum
members (directions) stay constants.  A skill whose body equals an existing
one up to parameter names becomes an ``alias`` instead (teaching's equal-body
merge).  The skill is appended to the library file, which is re-checked and
rewritten atomically, with its XML next to it (``FILE.xml``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from ... import api, ir
from ...backends.skill_source import format_module
from ...fileio import write_atomically
from ...frontends.dialogue.generation import generalise
from ...frontends.plan import PLAN_TASK
from ...library import library_index
from ...passes.merge_subtrees import canonical_definition
from ...typecheck import Scope


class LearnError(Exception):
    """The plan cannot be stored (bad name, taken name, the library would not check)."""


@dataclass(frozen=True)
class Learned:
    """What :func:`learn` stored."""

    name: str
    signature: str
    level: int
    source: Path
    xml: Path
    alias_of: str | None = None


def generalised_skill(task: ir.Skill, scope: Scope, name: str, description: str) -> ir.Skill:
    """The plan's task as a skill ``name`` with one parameter per world symbol it names."""
    bindings: dict[str, str] = {}
    params: list[ir.Param] = []
    counts = {"Object": 0, "Location": 0}
    for call in ir.calls_of(task):
        for arg in call.args:
            value = arg.value
            if not isinstance(value, ir.Name) or value.id in bindings:
                continue
            symbol = scope.symbols.get(value.id)
            if symbol is None:
                continue
            type_name = "Object" if symbol.kind == "object" else "Location"
            counts[type_name] += 1
            stem = "part" if type_name == "Object" else "place"
            pname = stem if counts[type_name] == 1 else f"{stem}{counts[type_name]}"
            bindings[value.id] = pname
            params.append(ir.Param(pname, ir.TypeRef(type_name)))
    body = tuple(generalise(s, bindings) if isinstance(s, ir.Call) else s for s in task.body)
    return ir.Skill(name, tuple(params), body, description=description, is_task=False)


def learn(
    name: str, task: ir.Skill, scope: Scope, library_file: Path, instruction: str,
    include: tuple[Path, ...] = (),
) -> Learned:
    """Append the generalised plan to ``library_file`` as skill ``name`` (atomically)."""
    if not name.isidentifier() or name == PLAN_TASK:
        raise LearnError(f"`{name}` is not a usable skill name")
    if name in scope.all_names():
        raise LearnError(f"`{name}` is already declared in the library")
    skill = generalised_skill(task, scope, name, f"Learned from `skillc plan`: {instruction}")
    key = canonical_definition(skill)
    alias_of = next(
        (d.name for d in scope.definitions.values()
         if isinstance(d, ir.Skill) and not d.is_task and canonical_definition(
             dataclasses.replace(d, name=name, description=skill.description)) == key),
        None,
    )
    decl: ir.Decl = ir.Alias(name, alias_of) if alias_of else skill
    text = library_file.read_text(encoding="utf-8")
    addition = format_module(ir.Module(str(library_file), (decl,)))
    new_text = text.rstrip("\n") + "\n\n" + addition
    folder = library_file.resolve().parent
    checked = api.compile_text(new_text, shown=str(library_file), base_dir=folder,
                               include=include)
    if not checked.ok or checked.xml is None or checked.scope is None:
        raise LearnError(checked.render())
    xml_path = library_file.with_suffix(".xml")
    write_atomically(library_file, new_text.encode("utf-8"))
    write_atomically(xml_path, checked.xml.encode("utf-8"))
    target = alias_of or name  # an alias is listed under the skill it stands for
    entry = next(e for e in library_index(checked.scope) if e.name == target)
    return Learned(name, entry.signature, entry.level, library_file, xml_path, alias_of)
