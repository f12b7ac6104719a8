"""The openai backend against a real OpenAI-compatible server on 127.0.0.1; record and replay."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from skillc.compiler.apps.plan.backends import (
    BackendError,
    OpenAIBackend,
    RecordingBackend,
    ReplayBackend,
    Request,
)
from skillc.compiler.apps.plan.pipeline import Library, plan

from .chat_server import ChatServer
from .conftest import TEXT_TRANSCRIPTS, TRANSCRIPTS


def test_structured_output_over_http(server: ChatServer, library: Library) -> None:
    backend = OpenAIBackend(server.base_url, "scripted")
    out = plan("put the FFC on its connector, staging it on the platform first", library,
               backend)
    assert out.ok and out.repairs == 0
    assert "transfer(ffc, ffc_connector)" in (out.source or "")
    sent = server.requests[-1]
    assert sent["response_format"]["type"] == "json_schema"
    steps = sent["response_format"]["json_schema"]["schema"]["properties"]["steps"]
    assert any(v["properties"]["skill"]["const"] == "transfer" for v in steps["items"]["anyOf"])


def test_text_fallback_when_the_server_refuses_structured_output(
    text_server: ChatServer, library: Library
) -> None:
    backend = OpenAIBackend(text_server.base_url, "scripted", structured="auto")
    out = plan("assemble the FFC", library, backend)
    # round 0 forgets an argument: the type checker's diagnostic goes back, round 1 is right
    assert out.ok and out.repairs == 1
    repair = text_server.requests[-1]["messages"][-1]["content"]
    assert "line 4" in repair and "missing `des`" in repair
    assert all("response_format" not in r for r in text_server.requests[1::2])


def test_structured_on_insists(text_server: ChatServer, library: Library) -> None:
    backend = OpenAIBackend(text_server.base_url, "scripted", structured="on")
    with pytest.raises(BackendError, match="HTTP 400"):
        backend.complete(Request("x", 0, [{"role": "user", "content": "x"}], {"type": "object"}))


def test_unreachable_endpoint_is_a_backend_failure(library: Library) -> None:
    out = plan("assemble the FFC", library, OpenAIBackend("http://127.0.0.1:9/v1", "m",
                                                           timeout=2))
    assert not out.ok and "backend failed" in out.problems[0].message


def test_key_comes_from_the_environment(server: ChatServer, library: Library,
                                        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SKILLC_TEST_KEY", "sk-test")
    backend = OpenAIBackend(server.base_url, "scripted", key_env="SKILLC_TEST_KEY")
    assert plan("assemble the front camera", library, backend).ok


def test_record_then_replay_gives_the_same_plans(server: ChatServer, library: Library,
                                                 tmp_path: Path) -> None:
    transcript = tmp_path / "t.jsonl"
    live = RecordingBackend(OpenAIBackend(server.base_url, "scripted"), transcript)
    first = plan("assemble the FFC", library, live)
    again = plan("assemble the FFC", library, ReplayBackend(transcript))
    assert first.source == again.source and first.repairs == again.repairs == 1
    entry = json.loads(transcript.read_text().splitlines()[0])
    assert entry["response"]["choices"][0]["message"]["content"]


@pytest.mark.parametrize("path", [TRANSCRIPTS, TEXT_TRANSCRIPTS])
def test_shipped_transcripts_replay(path: Path, library: Library) -> None:
    out = plan("assemble the SIM card", library, ReplayBackend(path))
    assert out.ok


def test_replay_without_an_answer(library: Library) -> None:
    out = plan("do a backflip", library, ReplayBackend(TRANSCRIPTS))
    assert not out.ok and "no recorded answer" in out.problems[0].message
