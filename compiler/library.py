"""The skill library graph: who calls whom, and each skill's level.

Levels follow the Fast Learner paper: leaves and primitives are level 0; a
skill (or task) is one more than the highest level it calls.  The graph is a
networkx DiGraph with an edge from each definition to each callee.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import networkx as nx

from . import ir
from .typecheck import Scope, call_graph, signature


@dataclass(frozen=True, slots=True)
class Entry:
    """One row of the library index."""

    name: str
    kind: str  # condition, action, primitive, skill, task
    level: int
    signature: str
    description: str | None
    callees: tuple[str, ...]
    aliases: tuple[str, ...]
    source: str
    line: int
    contract: str | None = None
    """``needs: …, ensures: …`` when actions have contracts (compiler/effects.py)."""

    def as_json(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {
            "name": self.name,
            "kind": self.kind,
            "level": self.level,
            "signature": self.signature,
            "description": self.description,
            "callees": list(self.callees),
            "aliases": list(self.aliases),
            "source": self.source,
            "line": self.line,
        }


def levels(scope: Scope, graph: nx.DiGraph | None = None) -> dict[str, int]:
    """The level of every leaf and definition (the call graph must be acyclic)."""
    graph = call_graph(scope) if graph is None else graph
    level: dict[str, int] = {}
    for name in reversed(list(nx.topological_sort(graph))):
        defn = scope.definitions.get(name)
        if defn is None or isinstance(defn, ir.Primitive):
            level[name] = 0
        else:
            level[name] = 1 + max((level[c] for c in graph.successors(name)), default=0)
    return level


def library_index(scope: Scope) -> list[Entry]:
    """Every leaf and definition with level, signature, description and callees."""
    graph = call_graph(scope)
    level = levels(scope, graph)
    aliases: dict[str, list[str]] = {}
    for alias in scope.aliases.values():
        aliases.setdefault(scope.resolve_alias(alias.name), []).append(alias.name)
    entries = []
    contracts = _contracts(scope)
    for leaf in scope.leaves.values():
        entries.append(
            Entry(
                leaf.name,
                leaf.kind,
                0,
                signature(leaf),
                leaf.description,
                (),
                tuple(sorted(aliases.get(leaf.name, []))),
                leaf.origin.source,
                leaf.origin.line,
                contracts.get(leaf.name) if leaf.requires is not None or leaf.effects else None,
            )
        )
    for defn in scope.definitions.values():
        kind = (
            "primitive" if isinstance(defn, ir.Primitive) else ("task" if defn.is_task else "skill")
        )
        callees = tuple(dict.fromkeys(scope.resolve_alias(c.name) for c in ir.calls_of(defn)))
        entries.append(
            Entry(
                defn.name,
                kind,
                level[defn.name],
                signature(defn),
                defn.description,
                callees,
                tuple(sorted(aliases.get(defn.name, []))),
                defn.origin.source,
                defn.origin.line,
                contracts.get(defn.name),
            )
        )
    entries.sort(key=lambda e: (-e.level, _KIND_ORDER[e.kind], e.name))
    return entries


def _contracts(scope: Scope) -> dict[str, str]:
    """Each summarised leaf's and definition's ``needs: …, ensures: …``."""
    if scope.effects is None or not scope.effects.tracked:
        return {}
    from .effects import contract_text

    return {name: contract_text(s) for name, s in scope.effects.summaries.items()}


_KIND_ORDER = {"task": 0, "skill": 1, "primitive": 2, "action": 3, "condition": 4}
