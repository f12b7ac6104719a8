"""The layers of ``docs/architecture.md``, enforced: import contracts and no import cycle.

* The import-linter contracts in ``pyproject.toml`` ([tool.importlinter]) hold, run by the
  real tool (``lint-imports``), and they do catch the violations they are meant to catch.
* The import graph of ``compiler/`` and ``runtime/``, built here from the AST (every
  ``import``, the lazy ones inside functions and ``TYPE_CHECKING`` blocks included), has no
  cycle; grimp's graph (the one import-linter checks) has none either.
* Every package is installed (``[tool.setuptools] packages``), and importing the command
  line loads none of the heavy optional dependencies.
"""

from __future__ import annotations

import ast
import copy
import os
import subprocess
import sys
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import grimp
import networkx as nx
import pytest

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = ROOT / "pyproject.toml"
# the Python parts of the `skillc` namespace package: top-level package → folder
PACKAGES = {"skillc.compiler": ROOT / "compiler", "skillc.runtime": ROOT / "runtime"}
FOUNDATION = (
    "skillc.compiler.diagnostics",
    "skillc.compiler.messages",
    "skillc.compiler.fileio",
    "skillc.compiler.btcpp",
)
"""What the runtime may import from the compiler (also in pyproject's contracts)."""

HEAVY = ("torch", "transformers", "numpy", "mujoco", "metaworld", "gymnasium", "sklearn", "pyeda")
"""Optional dependencies that must load only when a command needs them."""


def _pyproject() -> dict[str, Any]:
    with PYPROJECT.open("rb") as fh:
        return tomllib.load(fh)


# --------------------------------------------------------------------------- the AST graph


def _modules() -> dict[str, Path]:
    """Every module of compiler/ and runtime/: dotted name → file."""
    out: dict[str, Path] = {}
    for package, folder in PACKAGES.items():
        for path in sorted(folder.rglob("*.py")):
            rel = path.relative_to(folder).with_suffix("")
            parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
            if "__pycache__" in parts:
                continue
            out[".".join((package, *parts))] = path
    return out


def _imports(tree: ast.AST, module: str, is_package: bool) -> Iterator[tuple[str, str | None]]:
    """(module, name or None) for every import statement anywhere in ``tree``."""
    for node in ast.walk(tree):  # walks function bodies too: lazy imports count
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, None
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                package = module if is_package else module.rpartition(".")[0]
                for _ in range(node.level - 1):
                    package = package.rpartition(".")[0]
                base = f"{package}.{base}" if base else package
            for alias in node.names:
                yield base, alias.name


def _resolve(target: str, modules: dict[str, Path]) -> str | None:
    """The module of ours that ``target`` names, or its nearest enclosing one; None if external."""
    while target and target not in modules:
        target = target.rpartition(".")[0]
    return target or None


def ast_import_graph() -> nx.DiGraph:
    """Module → module, one edge per import of one of our modules by another.

    ``from P import n`` imports the submodule ``P.n`` when there is one (else the
    package ``P``), as Python (and grimp) resolve it.
    """
    modules = _modules()
    graph = nx.DiGraph()
    graph.add_nodes_from(modules)
    for module, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for base, name in _imports(tree, module, path.name == "__init__.py"):
            full = f"{base}.{name}" if name is not None else base
            imported = full if full in modules else _resolve(base, modules)
            if imported is not None and imported != module:
                graph.add_edge(module, imported)
    return graph


def _cycles_message(graph: nx.DiGraph) -> str:
    cycles = sorted(nx.simple_cycles(graph, length_bound=8), key=len)[:20]
    return "import cycles:\n" + "\n".join(" -> ".join([*c, c[0]]) for c in cycles)


def test_the_ast_import_graph_has_no_cycle() -> None:
    graph = ast_import_graph()
    assert graph.number_of_edges() > 100  # the graph was really built
    assert nx.is_directed_acyclic_graph(graph), _cycles_message(graph)


def test_lazy_imports_are_edges() -> None:
    graph = ast_import_graph()
    # `skillc run` compiles a .skill file with a lazy import of the compiler's API
    assert graph.has_edge("skillc.compiler.apps.run", "skillc.compiler.api")


# --------------------------------------------------------------------------- grimp


@pytest.fixture(scope="module")
def grimp_graph() -> grimp.ImportGraph:
    """The graph import-linter checks (lazy imports included, as grimp counts them)."""
    return grimp.build_graph(*PACKAGES, include_external_packages=False, cache_dir=None)


def test_the_grimp_import_graph_has_no_cycle(grimp_graph: grimp.ImportGraph) -> None:
    graph = nx.DiGraph()
    for module in grimp_graph.modules:
        for imported in grimp_graph.find_modules_directly_imported_by(module):
            graph.add_edge(module, imported)
    assert nx.is_directed_acyclic_graph(graph), _cycles_message(graph)


def test_the_ast_graph_and_grimp_agree(grimp_graph: grimp.ImportGraph) -> None:
    ours = ast_import_graph()
    theirs = {
        (m, i)
        for m in grimp_graph.modules
        for i in grimp_graph.find_modules_directly_imported_by(m)
    }
    assert set(ours.edges) == theirs


# --------------------------------------------------------------------------- import-linter


def test_the_import_contracts_hold() -> None:
    """``lint-imports`` (the real tool, as a developer runs it) keeps every contract."""
    code = "import sys; from importlinter.cli import lint_imports_command; sys.exit(lint_imports_command())"
    proc = subprocess.run(
        [sys.executable, "-c", code, "--no-cache", "--config", str(PYPROJECT)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env={**os.environ, "NO_COLOR": "1"},
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "0 broken" in proc.stdout


def _contracts() -> list[Any]:
    from importlinter import api  # configures import-linter (contract types, readers)
    from importlinter.contracts.forbidden import ForbiddenContract

    config = api.read_configuration(str(PYPROJECT))
    contracts = []
    for options in config["contracts_options"]:
        assert options["type"] == "forbidden", options["name"]
        contracts.append(
            ForbiddenContract(
                name=options["name"],
                session_options=config["session_options"],
                contract_options=options,
            )
        )
    return contracts


def _broken(graph: grimp.ImportGraph) -> set[str]:
    return {c.name for c in _contracts() if not c.check(copy.deepcopy(graph), verbose=False).kept}


def test_the_contracts_name_the_foundation() -> None:
    contracts = _pyproject()["tool"]["importlinter"]["contracts"]
    foundation = next(c for c in contracts if c["name"].startswith("The foundation"))
    assert tuple(foundation["source_modules"]) == FOUNDATION


@pytest.mark.parametrize(
    ("importer", "imported", "broken"),
    [
        (
            "skillc.compiler.ir",
            "skillc.runtime.executor",
            {"The compiler core does not import the runtime"},
        ),
        (
            "skillc.compiler.passes.manager",
            "skillc.compiler.apps.teach.library",
            {"Nothing outside the applications imports an application"},
        ),
        (
            "skillc.runtime.loader",
            "skillc.compiler.ir",
            {"The runtime imports only the foundation of the compiler"},
        ),
        (
            "skillc.runtime.executor",
            "skillc.compiler.apps.run",
            {
                "Nothing outside the applications imports an application",
                "The runtime imports only the foundation of the compiler",
            },
        ),
        (
            "skillc.compiler.diagnostics",
            "skillc.compiler.ir",
            {"The foundation imports nothing else of skillc"},
        ),
        (
            "skillc.compiler.fileio",
            "skillc.runtime.status",
            {
                "The foundation imports nothing else of skillc",
                "The compiler core does not import the runtime",  # the foundation is core too
            },
        ),
        (
            "skillc.compiler.apps.run",
            "skillc.compiler.apps.cli",
            {"Nothing imports the command line (only the console script does)"},
        ),
    ],
)
def test_the_contracts_catch_a_forbidden_import(
    grimp_graph: grimp.ImportGraph, importer: str, imported: str, broken: set[str]
) -> None:
    graph = copy.deepcopy(grimp_graph)
    graph.add_import(importer=importer, imported=imported, line_number=1, line_contents="import")
    assert _broken(graph) == broken


def test_the_runtime_may_import_the_foundation(grimp_graph: grimp.ImportGraph) -> None:
    graph = copy.deepcopy(grimp_graph)
    for module in FOUNDATION:
        graph.add_import(importer="skillc.runtime.loader", imported=module)
    assert _broken(graph) == set()


# --------------------------------------------------------------------------- packaging, startup


def test_every_package_is_installed() -> None:
    packages = _pyproject()["tool"]["setuptools"]["packages"]
    listed = set(packages)
    assert len(listed) == len(packages), "a package is listed twice"
    found = {name for name, path in _modules().items() if path.name == "__init__.py"}
    assert found - listed == set(), "add these to [tool.setuptools] packages in pyproject.toml"
    assert {p for p in listed if p.startswith(tuple(PACKAGES))} - found == set(), "stale entries"


def test_the_command_line_imports_no_heavy_dependency() -> None:
    code = (
        "import sys, skillc.compiler.apps.cli; "
        f"print(' '.join(sorted(m for m in {HEAVY!r} if m in sys.modules)))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == ""
