"""``python -m skillc.compiler.apps.lsp``: the language server without the rest of the CLI."""

from __future__ import annotations

from .command import lsp_command

if __name__ == "__main__":
    lsp_command(prog_name="skillc lsp")
