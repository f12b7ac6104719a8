"""The options of ``skillc plan`` and ``skillc plan eval`` that choose the Decider's backend."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

BACKENDS = ("replay", "openai", "local")


def backend_options(fn: Any) -> Any:
    """The options that choose and configure the Decider's backend."""
    options = [
        click.option("--backend", type=click.Choice(BACKENDS), default=None,
                     help="the Decider's language model (default: replay with --replay, "
                          "else local)"),
        click.option("--replay", "replay_file", type=click.Path(path_type=Path, dir_okay=False),
                     help="replay backend: the transcript to answer from"),
        click.option("--record", "record_file", type=click.Path(path_type=Path, dir_okay=False),
                     help="append every request/response to this transcript (JSONL)"),
        click.option("--base-url", default="http://127.0.0.1:8080/v1", show_default=True,
                     help="openai backend: the endpoint"),
        click.option("--model", default="default", show_default=True,
                     help="openai backend: the model name"),
        click.option("--api-key-env", default="OPENAI_API_KEY", show_default=True,
                     help="openai backend: the environment variable holding the key"),
        click.option("--structured", type=click.Choice(("auto", "on", "off")), default="auto",
                     show_default=True,
                     help="ask for a JSON-Schema answer built from the library (off: plain "
                          "text, parse + repair)"),
        click.option("--grammar/--no-grammar", default=True, show_default=True,
                     help="local backend: mask decoding with the library's grammar"),
        click.option("--adapter", type=click.Path(path_type=Path, file_okay=False),
                     help="local backend: a LoRA adapter from `skillc plan train` (default: "
                          "$SKILLC_HOME/plan-model/adapter when it exists)"),
        click.option("--threads", type=click.IntRange(1, 64), default=1, show_default=True,
                     help="local backend: torch threads (the machine may be shared)"),
        click.option("--max-repairs", type=click.IntRange(0, 10), default=3, show_default=True,
                     help="rounds of Critic feedback after the first answer"),
    ]
    for option in reversed(options):
        fn = option(fn)
    return fn


def make_backend(kw: dict[str, Any]) -> Any:
    """The backend that the options name (wrapped in a recorder with --record)."""
    from .backends import OpenAIBackend, RecordingBackend, ReplayBackend

    backend: Any
    if kw["backend"] is None:
        kw["backend"] = "replay" if kw["replay_file"] is not None else "local"
    if kw["backend"] == "local":
        from .local import LocalBackend

        backend = LocalBackend(threads=kw["threads"], constrained=kw["grammar"],
                               adapter=kw["adapter"])
    elif kw["backend"] == "replay":
        if kw["replay_file"] is None:
            raise click.UsageError("--backend replay needs --replay FILE")
        backend = ReplayBackend(kw["replay_file"])
    else:
        backend = OpenAIBackend(kw["base_url"], kw["model"], kw["api_key_env"], kw["structured"])
    if kw["record_file"] is not None:
        backend = RecordingBackend(backend, kw["record_file"])
    return backend
