"""A small local web server for the live view (stdlib ``http.server`` in a thread).

It binds 127.0.0.1 only and serves

* ``/`` — the page (``page.html``; no CDN, no network: one file of HTML,
  CSS and JavaScript, with the current state embedded so that it draws at
  once);
* ``/api/state`` — JSON: the running tree's structure and node statuses,
  the runs so far, the dialogue;
* ``/api/library`` — JSON: every tree of the library (from its XML);
* ``/api/picture.svg`` — the last run's tree as ``skillc render`` draws it,
  each node coloured by its status (404 before a run or without Graphviz).
"""

from __future__ import annotations

import json
import threading
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from typing import Any
from urllib.parse import urlsplit

from .view import LiveView

HOST = "127.0.0.1"
DEFAULT_PORT = 8765


def _page() -> str:
    return resources.files(__package__).joinpath("page.html").read_text(encoding="utf-8")


def _json_for_script(data: Any) -> str:
    """JSON that is safe inside a ``<script>`` element."""
    return json.dumps(data).replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


class _Handler(BaseHTTPRequestHandler):
    server: _Server

    def do_GET(self) -> None:
        path = urlsplit(self.path).path
        view = self.server.view
        if path in ("/", "/index.html"):
            initial = {"state": view.state(), "library": view.library()}
            body = self.server.page.replace("/*__INITIAL__*/null", _json_for_script(initial))
            self._send(HTTPStatus.OK, "text/html; charset=utf-8", body.encode("utf-8"))
        elif path == "/api/state":
            self._json(view.state())
        elif path == "/api/library":
            self._json(view.library())
        elif path == "/api/picture.svg":  # the running tree as `skillc render` draws it
            svg = view.picture_svg()
            if svg is None:
                self._send(HTTPStatus.NOT_FOUND, "text/plain; charset=utf-8", b"no picture\n")
            else:
                self._send(HTTPStatus.OK, "image/svg+xml", svg)
        elif path == "/favicon.ico":
            self._send(HTTPStatus.NO_CONTENT, "image/x-icon", b"")
        else:
            self._send(HTTPStatus.NOT_FOUND, "text/plain; charset=utf-8", b"not found\n")

    def _json(self, data: Any) -> None:
        self._send(HTTPStatus.OK, "application/json", json.dumps(data).encode("utf-8"))

    def _send(self, status: HTTPStatus, content_type: str, body: bytes) -> None:
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        if body:
            self.wfile.write(body)

    def log_message(self, format: str, *args: Any) -> None:
        """Quiet: the terminal belongs to the dialogue."""


class _Server(ThreadingHTTPServer):
    daemon_threads = True
    allow_reuse_address = True

    def __init__(self, view: LiveView, port: int) -> None:
        super().__init__((HOST, port), _Handler)
        self.view = view
        self.page = _page()


class LiveServer:
    """Serve a :class:`LiveView` on ``http://127.0.0.1:PORT/`` from a daemon thread.

    ``port=0`` picks a free port (see :attr:`port`).  Raises ``OSError`` when
    the port is taken.
    """

    def __init__(self, view: LiveView, port: int = DEFAULT_PORT) -> None:
        self.view = view
        self._server = _Server(view, port)
        self._thread = threading.Thread(
            target=self._server.serve_forever, name="skillc-live-view", daemon=True
        )

    @property
    def port(self) -> int:
        """The port actually bound."""
        return int(self._server.server_address[1])

    @property
    def url(self) -> str:
        """The page's address."""
        return f"http://{HOST}:{self.port}/"

    def start(self) -> LiveServer:
        """Start serving (returns self)."""
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop serving and close the socket."""
        if self._thread.is_alive():
            self._server.shutdown()
            self._thread.join(timeout=5)
        self._server.server_close()

    def __enter__(self) -> LiveServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()
