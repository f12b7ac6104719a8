"""The optional extras, and the one line a command prints when one is missing.

``pip install skillc`` installs the compiler only; the simulators, learning, the
NLU and sweeps come with extras (``pyproject.toml``).  A command that needs an
extra calls :func:`require` before doing anything, so that a missing package is
one line naming what to install and exit status 1, never a traceback::

    skillc learn: needs scikit-learn and pyeda: pip install 'skillc[learn]'

The check looks the modules up (``importlib.util.find_spec``) without importing
them, so it costs nothing when they are there.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Iterable, Mapping, Sequence
from typing import IO, Any

import click

SIM_MODULES: tuple[str, ...] = ("numpy", "mujoco")
"""What the assembly world needs (the ``sim`` extra)."""
METAWORLD_MODULES: tuple[str, ...] = ("numpy", "mujoco", "gymnasium", "metaworld")
"""What a ``metaworld:<task>`` world needs (the ``sim`` extra)."""
LEARN_MODULES: tuple[str, ...] = ("numpy", "sklearn")
"""What ``skillc learn`` needs whatever the minimiser (the ``learn`` extra); Espresso adds pyeda."""
EVAL_MODULES: tuple[str, ...] = ("ray",)
"""What ``skillc eval`` needs to run a sweep (the ``eval`` extra)."""

DISTRIBUTIONS: Mapping[str, str] = {"sklearn": "scikit-learn"}
"""Import name → the name pip knows the package by, where they differ."""


class MissingExtra(click.ClickException):
    """An extra a command needs is not installed; shown as one line, exit status 1."""

    exit_code = 1

    def __init__(self, command: str, extras: Sequence[str], missing: Sequence[str]) -> None:
        names = [DISTRIBUTIONS.get(m, m) for m in missing]
        needs = names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"
        super().__init__(
            f"skillc {command}: needs {needs}: pip install 'skillc[{','.join(extras)}]'"
        )
        self.command = command
        self.extras = tuple(extras)
        self.missing = tuple(missing)

    def show(self, file: IO[Any] | None = None) -> None:
        """The message alone (click would prefix it with ``Error:``)."""
        click.echo(self.format_message(), err=True, file=file)


def is_installed(module: str) -> bool:
    """True when the top-level ``module`` can be found (it is not imported)."""
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):  # a broken or half-imported package counts as missing
        return False


def missing_modules(modules: Iterable[str]) -> list[str]:
    """The modules of ``modules`` that cannot be found, in order, without repeats."""
    return [m for m in dict.fromkeys(modules) if not is_installed(m)]


def require(command: str, needs: Mapping[str, Sequence[str]] | str,
            modules: Sequence[str] = ()) -> None:
    """Raise :class:`MissingExtra` unless every module a command needs is installed.

    ``needs`` maps each extra to the modules of it that ``command`` (``"learn"``,
    ``"demo record"``) uses; ``require("learn", "learn", ("numpy", "sklearn"))`` is
    the short form for one extra.  The message names the missing packages and every
    extra that brings one of them.
    """
    table = {needs: tuple(modules)} if isinstance(needs, str) else dict(needs)
    missing = missing_modules(m for mods in table.values() for m in mods)
    if missing:
        extras = [e for e, mods in table.items() if any(m in missing for m in mods)]
        raise MissingExtra(command, extras, missing)


def world_modules(world: str) -> tuple[str, ...]:
    """The modules the world called ``world`` needs (none for ``scripted``)."""
    if world == "assembly":
        return SIM_MODULES
    if world.startswith("metaworld"):
        return METAWORLD_MODULES
    return ()


def require_world(command: str, world: str) -> None:
    """:func:`require` the ``sim`` extra when ``world`` is a simulated world."""
    require(command, "sim", world_modules(world))
