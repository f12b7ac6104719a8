"""The sweep file of ``skillc eval``: programs × worlds × variants × seeds, in TOML.

::

    [sweep]
    name = "nl2bt"            # default: the file's stem
    seeds = "0-99"            # "0-9,20,30-39", or a list of integers
    max_ticks = 10000         # per episode (default: skillc run's --max-ticks default)
    timeout = 300             # seconds per episode attempt (--timeout overrides it)

    [[program]]
    file = "../sim_card.skill"   # .skill or .xml, relative to the sweep file
    name = "sim_card"            # default: the file's stem
    world = "assembly"           # or worlds = ["assembly", ...]
    goals = ["sim_card"]         # or goal = "sim_card"
    options = { sim_card_face_down = "none" }   # world options (skillc run --option)
    # seeds, max_ticks, main, outcomes (scripted world), include = ["dir"]

    [[variant]]                  # default: one variant "default" at -O0
    name = "O2"
    level = 2                    # skillc run -O
    options = { }                # world options, over the program's

Every problem is reported with the line and column it was found at, the way
the compiler reports its diagnostics (``file:line:col: error: message``).
:func:`load_sweep` raises :class:`SweepError` with all of them.
"""

from __future__ import annotations

import difflib
import re
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skillc.runtime.executor import DEFAULT_MAX_TICKS
from skillc.runtime.worlds.options import parse_option_value

DEFAULT_TIMEOUT = 300.0
"""Seconds one episode attempt may take before it is cancelled and retried."""
MAX_SEEDS = 1_000_000
"""A guard against a typo such as ``0-99999999``."""

SWEEP_KEYS = ("name", "seeds", "max_ticks", "timeout")
PROGRAM_KEYS = ("file", "name", "world", "worlds", "goal", "goals", "seeds", "options",
                "max_ticks", "main", "outcomes", "include")
VARIANT_KEYS = ("name", "level", "options", "max_ticks")
TOP_KEYS = ("sweep", "program", "variant")


class SweepError(Exception):
    """A sweep file that cannot be run; ``problems`` are rendered ``file:line:col: error: …``."""

    def __init__(self, problems: list[str]) -> None:
        self.problems = problems
        super().__init__("\n".join(problems))


@dataclass(frozen=True, slots=True)
class Program:
    """One ``[[program]]`` entry."""

    name: str
    file: Path
    worlds: tuple[str, ...]
    goals: tuple[str, ...]
    seeds: tuple[int, ...]
    options: Mapping[str, Any] = field(default_factory=dict)
    max_ticks: int | None = None
    main: str | None = None
    outcomes: Path | None = None
    include: tuple[Path, ...] = ()


@dataclass(frozen=True, slots=True)
class Variant:
    """One ``[[variant]]`` entry: how each program is compiled and its worlds configured."""

    name: str
    level: int = 0
    options: Mapping[str, Any] = field(default_factory=dict)
    max_ticks: int | None = None


@dataclass(frozen=True, slots=True)
class Sweep:
    """A parsed and validated sweep file."""

    name: str
    path: Path
    programs: tuple[Program, ...]
    variants: tuple[Variant, ...]
    max_ticks: int = DEFAULT_MAX_TICKS
    timeout: float = DEFAULT_TIMEOUT

    def size(self) -> int:
        """The number of episodes the sweep runs."""
        return sum(len(p.worlds) * len(p.seeds) for p in self.programs) * len(self.variants)


# --------------------------------------------------------------------------- positions


class _Locator:
    """Lines and columns of the tables and keys of a TOML text (tomllib gives none).

    A key is found by its table (``program`` and its index among the
    ``[[program]]`` tables, or ``sweep``) and its name; a key that is not
    found falls back to its table's header, then to line 1.
    """

    _HEADER = re.compile(r"\s*(\[\[?)\s*([A-Za-z0-9_.\-\"' ]+?)\s*\]\]?")
    _KEY = re.compile(r"\s*([A-Za-z0-9_\-]+|\"[^\"]*\")\s*[.=]")

    def __init__(self, text: str) -> None:
        self.tables: dict[tuple[str, int], tuple[int, int]] = {}
        self.keys: dict[tuple[str, int, str], tuple[int, int]] = {}
        counts: dict[str, int] = {}
        table: tuple[str, int] = ("", 0)
        for number, line in enumerate(text.splitlines(), start=1):
            header = self._HEADER.match(line)
            if header:
                name = header.group(2).split(".")[0].strip("\"' ")
                if header.group(1) == "[[" and "." not in header.group(2):
                    counts[name] = counts.get(name, -1) + 1
                table = (name, counts.get(name, 0))
                self.tables.setdefault(table, (number, header.start(1) + 1))
                continue
            key = self._KEY.match(line)
            if key:
                name = key.group(1).strip('"')
                spot = (number, key.start(1) + 1)
                if table[0]:
                    self.keys.setdefault((*table, name), spot)
                else:  # a top-level key, or a dotted table written as `program.x = …`
                    self.keys.setdefault(("", 0, name), spot)

    def find(self, table: str, index: int = 0, key: str | None = None) -> tuple[int, int]:
        """The position of ``key`` in the table, else of the table, else (1, 1)."""
        if key is not None and (table, index, key) in self.keys:
            return self.keys[(table, index, key)]
        if (table, index) in self.tables:
            return self.tables[(table, index)]
        if key is not None and ("", 0, table) in self.keys:
            return self.keys[("", 0, table)]
        return (1, 1)


class _Problems:
    """Collects the problems of one sweep file, with their positions."""

    def __init__(self, path: Path, text: str) -> None:
        self.path = path
        self.locator = _Locator(text)
        self.items: list[str] = []

    def add(self, where: tuple[str, int, str | None], message: str) -> None:
        table, index, key = where
        line, col = self.locator.find(table, index, key)
        label = f"{table}[{index}]" if table in ("program", "variant") else table
        label = f"{label}.{key}" if key else label
        self.items.append(f"{self.path}:{line}:{col}: error: {label}: {message}")


# --------------------------------------------------------------------------- values


def parse_seeds(value: Any) -> tuple[int, ...]:
    """Seeds from ``"0-99"``, ``"1,4,7-9"`` or a list of integers (raises ValueError)."""
    if isinstance(value, list):
        if not value or not all(isinstance(v, int) and not isinstance(v, bool) for v in value):
            raise ValueError("expected a non-empty list of integers")
        seeds = list(value)
    elif isinstance(value, str):
        seeds = []
        for part in value.split(","):
            part = part.strip()
            match = re.fullmatch(r"(\d+)(?:\s*-\s*(\d+))?", part)
            if not match:
                raise ValueError(f"`{part}` is not a seed or a range like 0-99")
            lo = int(match.group(1))
            hi = int(match.group(2)) if match.group(2) else lo
            if hi < lo:
                raise ValueError(f"the range `{part}` is empty")
            if hi - lo >= MAX_SEEDS:
                raise ValueError(f"the range `{part}` has more than {MAX_SEEDS} seeds")
            seeds.extend(range(lo, hi + 1))
    else:
        raise ValueError(f"expected a string like \"0-99\" or a list of integers, "
                         f"got {_type(value)}")
    if any(s < 0 for s in seeds):
        raise ValueError("seeds are non-negative")
    if len(set(seeds)) != len(seeds):
        raise ValueError("a seed is listed twice")
    return tuple(seeds)


def known_world(name: str) -> str | None:
    """Why ``name`` is not a world ``skillc run`` knows (None when it is one)."""
    if name in ("scripted", "assembly"):
        return None
    if name.startswith("metaworld:") and name.partition(":")[2]:
        from skillc.runtime.worlds.metaworld.tasks import TASKS

        task = name.partition(":")[2]
        if task in TASKS:
            return None
        return f"unknown MetaWorld task `{task}`; known tasks: {', '.join(sorted(TASKS))}"
    return "unknown world; known worlds: scripted, assembly, metaworld:<task>"


def _type(value: Any) -> str:
    return {bool: "a boolean", int: "an integer", float: "a number", str: "a string",
            list: "an array", dict: "a table"}.get(type(value), type(value).__name__)


def _unknown_keys(problems: _Problems, table: Mapping[str, Any], known: tuple[str, ...],
                  where: tuple[str, int]) -> None:
    for key in table:
        if key not in known:
            close = difflib.get_close_matches(key, known, n=1)
            hint = f"; did you mean `{close[0]}`?" if close else f"; known keys: {', '.join(known)}"
            problems.add((*where, key), f"unknown key{hint}")


class _Reader:
    """Typed reads of one table's keys, each problem reported at its key."""

    def __init__(self, problems: _Problems, table: Mapping[str, Any], where: tuple[str, int]):
        self.problems, self.table, self.where = problems, table, where

    def get(self, key: str, check: Callable[[Any], Any], expected: str, default: Any = None) -> Any:
        if key not in self.table:
            return default
        value = self.table[key]
        try:
            return check(value)
        except (TypeError, ValueError) as exc:
            detail = str(exc) if str(exc) else f"expected {expected}, got {_type(value)}"
            self.problems.add((*self.where, key), detail)
            return default

    def error(self, key: str | None, message: str) -> None:
        self.problems.add((*self.where, key), message)


def _positive_int(value: Any) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or value < 1:
        raise TypeError
    return value


def _positive_number(value: Any) -> float:
    if not isinstance(value, int | float) or isinstance(value, bool) or value <= 0:
        raise TypeError
    return float(value)


def _string(value: Any) -> str:
    if not isinstance(value, str) or not value:
        raise TypeError
    return value


def _strings(value: Any) -> tuple[str, ...]:
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
        raise TypeError
    return tuple(value)


def _options(value: Any) -> dict[str, Any]:
    """World options; a string is read as ``skillc run --option KEY=VALUE`` reads it
    (``"none"`` → None, ``"true"`` → True, ``"a,b"`` → a list), since TOML has no null."""
    if not isinstance(value, dict):
        raise TypeError
    for key in ("seed", "outcomes"):
        if key in value:
            raise ValueError(f"`{key}` is not a world option here: use the program's `seeds` "
                             "and `outcomes` keys")
    return {k: parse_option_value(v) if isinstance(v, str) else v for k, v in value.items()}


def _level(value: Any) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or not 0 <= value <= 2:
        raise ValueError("expected 0, 1 or 2 (skillc run -O)")
    return value


# --------------------------------------------------------------------------- tables


def _program(problems: _Problems, raw: Any, index: int, base: Path,
             default_seeds: tuple[int, ...] | None) -> Program | None:
    where = ("program", index)
    if not isinstance(raw, dict):
        problems.add((*where, None), f"expected a table, got {_type(raw)}")
        return None
    _unknown_keys(problems, raw, PROGRAM_KEYS, where)
    read = _Reader(problems, raw, where)
    file = read.get("file", _string, "a path")
    if "file" not in raw:
        read.error(None, "a program needs `file` (a .skill or .xml file)")
    path: Path | None = None
    if file is not None:
        path = (base / file).resolve()
        if path.suffix not in (".skill", ".xml"):
            read.error("file", f"`{file}` is neither a .skill nor an .xml file")
        elif not path.is_file():
            read.error("file", f"no such file `{file}` (relative to {base})")
    if "world" in raw and "worlds" in raw:
        read.error("worlds", "give `world` or `worlds`, not both")
    worlds = read.get("world", _strings, "a world name") or read.get(
        "worlds", _strings, "a list of world names") or ()
    if "world" not in raw and "worlds" not in raw:
        read.error(None, "a program needs `world` (or `worlds`)")
    key = "world" if "world" in raw else "worlds"
    for world in worlds:
        why = known_world(world)
        if why:
            read.error(key, f"`{world}`: {why}")
    if len(set(worlds)) != len(worlds):
        read.error(key, "a world is listed twice")
    if "goal" in raw and "goals" in raw:
        read.error("goals", "give `goal` or `goals`, not both")
    goals = read.get("goal", _strings, "a goal name") or read.get(
        "goals", _strings, "a list of goal names") or ()
    seeds = read.get("seeds", parse_seeds, "seeds") or default_seeds
    if seeds is None:
        read.error(None, "no seeds: give `seeds` here or in [sweep]")
    outcomes = read.get("outcomes", _string, "a path")
    outcomes_path = (base / outcomes).resolve() if outcomes else None
    if outcomes_path is not None:
        if worlds != ("scripted",):
            read.error("outcomes", "`outcomes` is only used by the scripted world")
        elif not outcomes_path.is_file():
            read.error("outcomes", f"no such file `{outcomes}`")
    include = read.get("include", _strings, "a list of folders") or ()
    if path is None or not worlds or seeds is None:
        return None
    return Program(
        name=read.get("name", _string, "a string", path.stem),
        file=path,
        worlds=tuple(worlds),
        goals=tuple(goals),
        seeds=seeds,
        options=read.get("options", _options, "a table of world options", {}),
        max_ticks=read.get("max_ticks", _positive_int, "a positive integer"),
        main=read.get("main", _string, "a tree name"),
        outcomes=outcomes_path,
        include=tuple((base / d).resolve() for d in include),
    )


def _variant(problems: _Problems, raw: Any, index: int) -> Variant | None:
    where = ("variant", index)
    if not isinstance(raw, dict):
        problems.add((*where, None), f"expected a table, got {_type(raw)}")
        return None
    _unknown_keys(problems, raw, VARIANT_KEYS, where)
    read = _Reader(problems, raw, where)
    level = read.get("level", _level, "0, 1 or 2", 0)
    return Variant(
        name=read.get("name", _string, "a string", f"O{level}"),
        level=level,
        options=read.get("options", _options, "a table of world options", {}),
        max_ticks=read.get("max_ticks", _positive_int, "a positive integer"),
    )


def _names(problems: _Problems, table: str, names: list[str]) -> None:
    seen: dict[str, int] = {}
    for index, name in enumerate(names):
        if name in seen:
            problems.add((table, index, "name"),
                         f"`{name}` is already the name of {table}[{seen[name]}]")
        seen.setdefault(name, index)


def parse_sweep(text: str, path: Path) -> Sweep:
    """Parse and validate a sweep (raises :class:`SweepError` listing every problem)."""
    problems = _Problems(path, text)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        line = getattr(exc, "lineno", None)
        col = getattr(exc, "colno", None)
        message = getattr(exc, "msg", str(exc))
        if line is None:  # Python < 3.14 puts the position in the message only
            found = re.search(r"\(at line (\d+), column (\d+)\)", str(exc))
            line, col = (int(found.group(1)), int(found.group(2))) if found else (1, 1)
            message = re.sub(r"\s*\(at (line \d+, column \d+|end of document)\)", "", str(exc))
        raise SweepError([f"{path}:{line}:{col}: error: invalid TOML: {message}"]) from None
    for key in data:
        if key not in TOP_KEYS:
            close = difflib.get_close_matches(key, TOP_KEYS, n=1)
            spelled = {"sweep": "[sweep]", "program": "[[program]]", "variant": "[[variant]]"}
            hint = (f"; did you mean `{spelled[close[0]]}`?" if close
                    else "; a sweep has [sweep], [[program]] and [[variant]] tables")
            problems.add((key, 0, None), f"unknown table{hint}")
    head = data.get("sweep", {})
    if not isinstance(head, dict):
        problems.add(("sweep", 0, None), "expected a table: [sweep]")
        head = {}
    _unknown_keys(problems, head, SWEEP_KEYS, ("sweep", 0))
    read = _Reader(problems, head, ("sweep", 0))
    name = read.get("name", _string, "a string", path.stem)
    seeds = read.get("seeds", parse_seeds, "seeds")
    max_ticks = read.get("max_ticks", _positive_int, "a positive integer", DEFAULT_MAX_TICKS)
    timeout = read.get("timeout", _positive_number, "a positive number of seconds",
                       DEFAULT_TIMEOUT)
    raw_programs = data.get("program", [])
    if not isinstance(raw_programs, list) or not raw_programs:
        problems.add(("program", 0, None), "a sweep needs at least one [[program]] table")
        raw_programs = []
    raw_variants = data.get("variant", [{"name": "default"}])
    if not isinstance(raw_variants, list) or not raw_variants:
        problems.add(("variant", 0, None), "expected [[variant]] tables")
        raw_variants = []
    base = path.parent
    programs = [_program(problems, raw, i, base, seeds) for i, raw in enumerate(raw_programs)]
    variants = [_variant(problems, raw, i) for i, raw in enumerate(raw_variants)]
    _names(problems, "program", [p.name for p in programs if p is not None])
    _names(problems, "variant", [v.name for v in variants if v is not None])
    for i, program in enumerate(programs):
        if program is not None and program.file.suffix == ".xml":
            for variant in variants:
                if variant is not None and variant.level:
                    problems.add(("program", i, "file"),
                                 f"variant `{variant.name}` optimises (-O{variant.level}), "
                                 "which applies to .skill files only")
    if problems.items:
        raise SweepError(problems.items)
    return Sweep(
        name=name,
        path=path,
        programs=tuple(p for p in programs if p is not None),
        variants=tuple(v for v in variants if v is not None),
        max_ticks=max_ticks,
        timeout=timeout,
    )


def load_sweep(path: Path) -> Sweep:
    """Read and validate the sweep file at ``path`` (raises :class:`SweepError`)."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise SweepError([f"{path}: error: cannot read the sweep: {exc.strerror or exc}"]) from None
    except UnicodeDecodeError as exc:
        raise SweepError([f"{path}: error: the sweep is not UTF-8 text: {exc.reason}"]) from None
    return parse_sweep(text, path)
