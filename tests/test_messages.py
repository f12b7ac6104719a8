"""One diagnostic model: the registry and the messages are foundation, and they are used."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest
from skillc.compiler import diagnostics, ir, messages
from skillc.compiler.diagnostics import Code, DiagnosticSink, Message, Origin, registry

COMPILER = Path(__file__).parent.parent / "compiler"

MIGRATED = ("typecheck.py", "api.py", "library.py")
"""Compiler modules whose every message comes from ``messages.py``."""


def _skillc_imports(path: Path) -> set[str]:
    """The modules of skillc that a file imports (relative imports spelt out)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                found.add("." * node.level + (node.module or ""))
            elif node.module and node.module.startswith("skillc"):
                found.add(node.module)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("skillc"))
    return found


def test_diagnostics_imports_nothing_from_skillc() -> None:
    assert _skillc_imports(COMPILER / "diagnostics.py") == set()


def test_messages_import_only_the_diagnostics() -> None:
    assert _skillc_imports(COMPILER / "messages.py") == {".diagnostics"}


def test_the_ir_takes_its_origin_from_the_diagnostics() -> None:
    assert ir.Origin is Origin is diagnostics.Origin


def _constants() -> list[tuple[str, object]]:
    return [
        (n, v)
        for n, v in vars(messages).items()
        if n.isupper() and not n.startswith("_") and not isinstance(v, Code)
    ]


def test_every_constant_is_a_message_of_a_registered_code_or_a_template() -> None:
    codes = set(registry())
    assert _constants()
    for name, value in _constants():
        if isinstance(value, Message):
            assert value.code in codes, name
            assert value.text, name
        else:
            assert isinstance(value, str) and value, name


@pytest.mark.parametrize(
    ("name", "message"), [c for c in _constants() if isinstance(c[1], Message)]
)
def test_every_template_formats_with_its_fields(name: str, message: Message) -> None:
    fields = _fields(message.text)
    if not fields:
        return  # a text without fields is used as it is (it may hold a literal brace)
    formatted = message.format(**{f: f"<{f}>" for f in fields})
    assert formatted.code is message.code
    assert all(f"<{f}>" in formatted.text for f in fields)


def _fields(text: str) -> set[str]:
    """The ``{name}`` fields of a template (``{{`` and ``}}`` are literal braces)."""
    return set(re.findall(r"\{(\w+)\}", text.replace("{{", "").replace("}}", "")))


def test_report_keeps_the_code_of_the_message() -> None:
    sink = DiagnosticSink()
    sink.report(messages.NOT_DEFINED.format(name="x"), Origin("f", 1, 1), hint="h")
    (d,) = sink.diagnostics
    assert d.code.code == "E010" and d.message == "`x` is not defined" and d.hint == "h"
    assert isinstance(d.code, Code)


@pytest.mark.parametrize("module", MIGRATED)
def test_migrated_modules_write_no_message_inline(module: str) -> None:
    tree = ast.parse((COMPILER / module).read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            assert node.func.attr != "add" or not _is_sink(node.func.value), (
                f"{module}:{node.lineno}: use sink.report(messages.X) instead of sink.add"
            )


def _is_sink(node: ast.expr) -> bool:
    return (isinstance(node, ast.Name) and node.id == "sink") or (
        isinstance(node, ast.Attribute) and node.attr == "sink"
    )


def test_check_value_has_no_dead_cache_parameter() -> None:
    from skillc.compiler.typecheck import _Checker

    assert "_cache" not in _Checker.check_value.__code__.co_varnames
