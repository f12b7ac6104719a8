"""The VS Code extension's files (editors/vscode) and the `skillc lsp` command's registration.

The .vsix itself is built by CI (.ci/run: npm ci, vsce package); these tests
need neither node nor VS Code.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path
from types import ModuleType

from skillc.compiler.keywords import KEYWORDS

EXTENSION = Path(__file__).resolve().parents[2] / "editors" / "vscode"


def _generator() -> ModuleType:
    spec = importlib.util.spec_from_file_location("gen_grammar", EXTENSION / "gen_grammar.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_committed_grammar_is_generated_from_the_keywords() -> None:
    committed = (EXTENSION / "syntaxes" / "skill.tmLanguage.json").read_text(encoding="utf-8")
    assert committed == _generator().render(), "run python editors/vscode/gen_grammar.py"


def test_every_keyword_is_highlighted() -> None:
    grammar = _generator().generate()
    matches = " ".join(str(rule.get("match", "")) for rule in grammar["repository"].values())
    for word in KEYWORDS:
        assert word in matches, word


def test_manifest_points_at_its_files() -> None:
    manifest = json.loads((EXTENSION / "package.json").read_text(encoding="utf-8"))
    (language,) = manifest["contributes"]["languages"]
    assert language["id"] == "skill" and language["extensions"] == [".skill"]
    (grammar,) = manifest["contributes"]["grammars"]
    assert (EXTENSION / grammar["path"]).is_file() and grammar["scopeName"] == "source.skill"
    config = json.loads((EXTENSION / language["configuration"]).read_text(encoding="utf-8"))
    assert config["comments"]["lineComment"] == "#"
    assert ["{", "}"] in config["brackets"] and ["(", ")"] in config["brackets"]
    assert (EXTENSION / manifest["main"]).is_file()
    assert "vscode-languageclient" in manifest["dependencies"]
    assert (EXTENSION / "package-lock.json").is_file()  # `npm ci` in CI needs it
    assert manifest["contributes"]["configuration"]["properties"]["skillc.server.command"][
        "default"
    ] == ["skillc", "lsp"]


def test_cli_registers_lsp_without_importing_pygls() -> None:
    code = (
        "import sys\n"
        "import click\n"
        "from skillc.compiler.apps.cli import cli\n"
        "ctx = click.Context(cli)\n"
        "assert 'lsp' in cli.list_commands(ctx)\n"
        "assert cli.get_command(ctx, 'lsp') is not None\n"
        "assert not any(m.split('.')[0] in ('pygls', 'lsprotocol') for m in sys.modules)\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
