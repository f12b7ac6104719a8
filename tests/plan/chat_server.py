"""A real OpenAI-compatible HTTP server (``POST /v1/chat/completions``) over scripted answers.

Not a mock: it listens on a socket on 127.0.0.1 and speaks the chat
completions protocol, so the ``openai`` backend is tested over real HTTP.
Its "model" is a table (``examples/plans/answers.json``): per instruction,
the plan steps of each round (the round is the number of assistant turns in
the chat).  With ``response_format`` it answers JSON ``{"steps": [...]}``
(unless started with ``structured=False``: then it refuses such requests with
HTTP 400, like servers without structured output); otherwise `.skill` text.

    python -m tests.plan.chat_server --answers examples/plans/answers.json --port 8080
"""

from __future__ import annotations

import argparse
import json
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

ANSWERS = Path(__file__).resolve().parents[2] / "examples" / "plans" / "answers.json"


def _instruction(messages: list[dict[str, str]]) -> str:
    for message in messages:
        if message.get("role") == "user":
            for line in message.get("content", "").splitlines():
                if line.startswith("Instruction: "):
                    return line[len("Instruction: "):]
    return ""


def _step_json(step: list[Any]) -> dict[str, Any]:
    if step[0] == "retry":
        return {"skill": step[2], "args": step[3:], "retry": step[1]}
    return {"skill": step[0], "args": step[1:]}


def _step_text(step: list[Any]) -> str:
    if step[0] == "retry":
        return f"retry({step[1]}) {{ {_step_text(step[2:])} }}"
    return f"{step[0]}({', '.join(str(a) for a in step[1:])})"


def render(steps: list[list[Any]], structured: bool) -> str:
    """The answer's content: JSON steps, or a fenced `.skill` plan."""
    if structured:
        return json.dumps({"steps": [_step_json(s) for s in steps]})
    body = "".join(f"    {_step_text(s)}\n" for s in steps)
    return f'Here is the plan:\n```skill\nimport "transfer"\n\ntask plan {{\n{body}}}\n```\n'


class ChatServer(ThreadingHTTPServer):
    """The server; ``answers`` maps instruction → rounds → steps."""

    daemon_threads = True

    def __init__(self, answers: dict[str, Any], port: int = 0, structured: bool = True) -> None:
        super().__init__(("127.0.0.1", port), _Handler)
        self.answers = answers
        self.structured = structured
        self.requests: list[dict[str, Any]] = []

    @property
    def base_url(self) -> str:
        """``http://127.0.0.1:PORT/v1``."""
        return f"http://127.0.0.1:{self.server_address[1]}/v1"

    def start(self) -> ChatServer:
        """Serve on a background thread."""
        threading.Thread(target=self.serve_forever, daemon=True).start()
        return self


class _Handler(BaseHTTPRequestHandler):
    server: ChatServer

    def log_message(self, format: str, *args: Any) -> None:  # quiet
        del format, args

    def _send(self, status: int, body: dict[str, Any]) -> None:
        data = json.dumps(body).encode()
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def do_POST(self) -> None:
        if self.path.rstrip("/") != "/v1/chat/completions":
            self._send(404, {"error": {"message": f"no route {self.path}"}})
            return
        length = int(self.headers.get("Content-Length", "0"))
        body = json.loads(self.rfile.read(length))
        self.server.requests.append(body)
        wants_json = "response_format" in body
        if wants_json and not self.server.structured:
            self._send(400, {"error": {"message": "response_format is not supported"}})
            return
        messages = body.get("messages", [])
        rounds = self.server.answers.get(_instruction(messages), [[]])
        turn = min(sum(1 for m in messages if m.get("role") == "assistant"), len(rounds) - 1)
        content = render(rounds[turn], wants_json)
        self._send(200, {
            "id": "chatcmpl-scripted", "object": "chat.completion",
            "model": body.get("model", "scripted"),
            "choices": [{"index": 0, "finish_reason": "stop",
                         "message": {"role": "assistant", "content": content}}],
            "usage": {"prompt_tokens": sum(len(m.get("content", "")) // 4 for m in messages),
                      "completion_tokens": len(content) // 4},
        })


def load_answers(path: Path = ANSWERS) -> dict[str, Any]:
    """The answer table (the ``_comment`` key dropped)."""
    data = json.loads(path.read_text(encoding="utf-8"))
    return {k: v for k, v in data.items() if not k.startswith("_")}


def main() -> None:
    """Serve until interrupted."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--answers", type=Path, default=ANSWERS)
    ap.add_argument("--port", type=int, default=8080)
    ap.add_argument("--no-structured", action="store_true")
    args = ap.parse_args()
    server = ChatServer(load_answers(args.answers), args.port, not args.no_structured)
    print(server.base_url, flush=True)
    server.serve_forever()


if __name__ == "__main__":
    main()
