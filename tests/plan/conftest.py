"""Fixtures of the planner tests: the example library, a real chat server on 127.0.0.1."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from skillc.compiler.apps.plan.pipeline import Library

from .chat_server import ChatServer, load_answers

ROOT = Path(__file__).resolve().parents[2]
TRANSFER = ROOT / "examples" / "transfer.skill"
TRANSCRIPTS = ROOT / "examples" / "plans" / "transcripts.jsonl"
TEXT_TRANSCRIPTS = ROOT / "examples" / "plans" / "transcripts_text.jsonl"
SUITE = ROOT / "examples" / "suites" / "assembly.jsonl"


@pytest.fixture(scope="session")
def library() -> Library:
    """``examples/transfer.skill`` (and the assembly standard library), checked."""
    return Library.load([TRANSFER])


def _serve(structured: bool) -> Iterator[ChatServer]:
    server = ChatServer(load_answers(), 0, structured).start()
    try:
        yield server
    finally:
        server.shutdown()
        server.server_close()


@pytest.fixture
def server() -> Iterator[ChatServer]:
    """A real OpenAI-compatible server with structured output."""
    yield from _serve(True)


@pytest.fixture
def text_server() -> Iterator[ChatServer]:
    """A real OpenAI-compatible server that refuses ``response_format`` (HTTP 400)."""
    yield from _serve(False)
