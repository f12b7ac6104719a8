"""The Decider's language models: ``replay``, ``openai`` (any compatible endpoint), recording.

A backend turns chat messages into one answer.  Every backend returns the
OpenAI-shaped response it got (``{"choices": [{"message": {"content": …}}],
"usage": …}``), so transcripts, JSON pointers and token counts look the same
whatever produced them.  Responses are data: only their text is read.
"""

from __future__ import annotations

import json
import os
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from ...fileio import write_atomically

MAX_RESPONSE_BYTES = 1 << 20
"""A response body longer than this is refused unread."""


class BackendError(Exception):
    """The backend could not produce an answer (the message says why)."""


@dataclass
class Request:
    """What the Decider asks: the chat, and the JSON Schema of a structured answer."""

    instruction: str
    round: int
    messages: list[dict[str, str]]
    schema: dict[str, Any] | None = None
    grammar: str | None = None
    """The library's lark grammar of plans (:func:`~skillc.compiler.frontends.plan.grammar.plan_grammar`),
    for backends that constrain decoding."""
    compact: str = ""
    """A short prompt (skills, symbols, scene, instruction, repairs) for small local models."""


@dataclass
class Completion:
    """One answer: its text, whether it is structured JSON, and the raw response."""

    text: str
    structured: bool
    response: dict[str, Any]
    tokens: int = 0


class Backend(Protocol):
    """Anything that answers a :class:`Request`."""

    name: str

    def complete(self, request: Request) -> Completion:
        """The model's answer to ``request``."""
        ...


def completion_from_response(response: dict[str, Any], structured: bool) -> Completion:
    """Read the answer text and token count out of an OpenAI-shaped response."""
    try:
        text = response["choices"][0]["message"]["content"]
    except (KeyError, IndexError, TypeError):
        raise BackendError("the response has no /choices/0/message/content") from None
    if not isinstance(text, str):
        raise BackendError("/choices/0/message/content is not text")
    usage = response.get("usage") if isinstance(response.get("usage"), dict) else {}
    tokens = usage.get("completion_tokens", 0) if isinstance(usage, dict) else 0
    return Completion(text, structured, response, tokens if isinstance(tokens, int) else 0)


@dataclass
class ReplayBackend:
    """Answers from a transcript that ``--record`` wrote, matched by instruction and round."""

    path: Path
    name: str = "replay"
    _entries: dict[tuple[str, int], dict[str, Any]] = field(default_factory=dict, init=False)

    def __post_init__(self) -> None:
        try:
            text = self.path.read_text(encoding="utf-8")
        except OSError as exc:
            raise BackendError(f"{self.path}: cannot read the transcript: {exc.strerror}") from None
        for number, line in enumerate(text.splitlines(), start=1):
            if not line.strip():
                continue
            try:
                entry = json.loads(line)
                key = (str(entry["instruction"]), int(entry["round"]))
                entry["response"]["choices"]
            except (ValueError, KeyError, TypeError):
                raise BackendError(f"{self.path}:{number}: not a transcript entry") from None
            self._entries[key] = entry

    def complete(self, request: Request) -> Completion:
        """The recorded response to this instruction's round."""
        entry = self._entries.get((request.instruction, request.round))
        if entry is None:
            raise BackendError(
                f"{self.path}: no recorded answer for round {request.round} of "
                f"{request.instruction!r}"
            )
        return completion_from_response(entry["response"], bool(entry.get("structured")))


@dataclass
class OpenAIBackend:
    """An OpenAI-compatible ``/chat/completions`` endpoint (stdlib HTTP, no SDK).

    ``structured``: ``auto`` asks for a JSON-Schema answer and falls back to
    plain text when the server refuses ``response_format``; ``on`` insists;
    ``off`` never asks.  The key is read from the environment variable
    ``key_env`` (none sent when it is unset).
    """

    base_url: str
    model: str
    key_env: str = "OPENAI_API_KEY"
    structured: str = "auto"
    timeout: float = 60.0
    temperature: float = 0.0
    name: str = "openai"

    def _post(self, body: dict[str, Any]) -> dict[str, Any]:
        url = self.base_url.rstrip("/") + "/chat/completions"
        if not url.startswith(("http://", "https://")):
            raise BackendError(f"--base-url must be an http(s) URL, not {self.base_url!r}")
        headers = {"Content-Type": "application/json"}
        key = os.environ.get(self.key_env)
        if key:
            headers["Authorization"] = f"Bearer {key}"
        data = json.dumps(body).encode("utf-8")
        req = urllib.request.Request(url, data=data, headers=headers, method="POST")
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as resp:
                raw = resp.read(MAX_RESPONSE_BYTES + 1)
        except urllib.error.HTTPError as exc:
            detail = exc.read(4096).decode("utf-8", "replace")
            raise _HTTPStatus(exc.code, detail) from None
        except (urllib.error.URLError, OSError) as exc:
            raise BackendError(f"{url}: {getattr(exc, 'reason', exc)}") from None
        if len(raw) > MAX_RESPONSE_BYTES:
            raise BackendError(f"{url}: the response is larger than {MAX_RESPONSE_BYTES} bytes")
        try:
            parsed = json.loads(raw)
        except ValueError:
            raise BackendError(f"{url}: the response is not JSON") from None
        if not isinstance(parsed, dict):
            raise BackendError(f"{url}: the response is not a JSON object")
        return parsed

    def complete(self, request: Request) -> Completion:
        """POST the chat; ask for structured output when the schema is given and allowed."""
        body: dict[str, Any] = {
            "model": self.model,
            "messages": request.messages,
            "temperature": self.temperature,
        }
        if request.schema is not None and self.structured != "off":
            structured_body = dict(body, response_format={
                "type": "json_schema",
                "json_schema": {"name": "plan", "schema": request.schema, "strict": True},
            })
            try:
                return completion_from_response(self._post(structured_body), True)
            except _HTTPStatus as exc:
                if self.structured == "on" or exc.status not in (400, 404, 415, 422, 501):
                    raise BackendError(f"HTTP {exc.status}: {exc.detail[:200]}") from None
        try:
            return completion_from_response(self._post(body), False)
        except _HTTPStatus as exc:
            raise BackendError(f"HTTP {exc.status}: {exc.detail[:200]}") from None


class _HTTPStatus(BackendError):
    def __init__(self, status: int, detail: str) -> None:
        super().__init__(f"HTTP {status}")
        self.status = status
        self.detail = detail


@dataclass
class RecordingBackend:
    """Wraps a backend and appends each exchange to a transcript (``--record``)."""

    inner: Backend
    path: Path
    entries: list[dict[str, Any]] = field(default_factory=list)
    _base: str | None = field(default=None, init=False)
    """The transcript's text before this run (a recording appends to it)."""

    @property
    def name(self) -> str:
        """The wrapped backend's name."""
        return self.inner.name

    def complete(self, request: Request) -> Completion:
        """Ask the wrapped backend, keep the exchange, rewrite the transcript atomically."""
        completion = self.inner.complete(request)
        self.entries.append({
            "instruction": request.instruction,
            "round": request.round,
            "backend": self.inner.name,
            "structured": completion.structured,
            "request": {"messages": request.messages},
            "response": completion.response,
        })
        if self._base is None:
            old = self.path.read_text(encoding="utf-8") if self.path.exists() else ""
            self._base = old if not old or old.endswith("\n") else old + "\n"
        lines = "".join(json.dumps(e, sort_keys=True) + "\n" for e in self.entries)
        write_atomically(self.path, (self._base + lines).encode("utf-8"))
        return completion
