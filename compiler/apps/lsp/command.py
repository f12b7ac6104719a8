"""The `skillc lsp` command; the server (and pygls) load only when it runs."""

from __future__ import annotations

from pathlib import Path

import click


@click.command("lsp")
@click.option(
    "--stdio", is_flag=True, help="Talk LSP over stdin/stdout (the default and only mode)."
)
@click.option(
    "-I",
    "include",
    multiple=True,
    type=click.Path(path_type=Path, file_okay=False),
    metavar="DIR",
    help="Search DIR for imports, as `skillc check -I DIR` does.",
)
def lsp_command(stdio: bool, include: tuple[Path, ...]) -> None:
    """Run the language server for editors (LSP over stdio; needs the `lsp` extra)."""
    del stdio  # stdio is the only transport: the flag is accepted because editors pass it
    try:
        from .server import serve
    except ImportError as err:  # pygls is an optional dependency
        raise click.ClickException(
            f"the language server needs pygls: pip install 'skillc[lsp]' ({err})"
        ) from err
    serve(include)
