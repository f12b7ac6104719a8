"""The results file of ``skillc eval``: JSON Lines, one record per finished episode.

Records are appended as episodes finish, each as one whole line written with
one ``write`` to a file opened for appending, then flushed to disk
(``fsync``): a sweep killed at any point leaves every finished episode on disk,
at worst followed by one torn last line.  Opening the file again for a resume
drops that line (it is no record) and cuts the file back to its last complete
line, so new records never glue onto it.  A record's ``key`` says which
episode it is (:attr:`.episodes.Episode.key`); when a key appears twice (a
re-run of errors with ``--retry-errors``), the later record counts.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

VOLATILE = ("wall_time", "worker", "attempts")
"""Record fields that differ between two runs of the same episode."""


def outcome(record: dict[str, Any]) -> dict[str, Any]:
    """A record without its volatile fields: what two runs of one episode must agree on."""
    return {k: v for k, v in record.items() if k not in VOLATILE}


def _lines(data: bytes) -> Iterator[tuple[int, dict[str, Any] | None]]:
    for number, line in enumerate(data.split(b"\n"), start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except (UnicodeDecodeError, json.JSONDecodeError):
            yield number, None
            continue
        yield number, record if isinstance(record, dict) and "key" in record else None


def read_records(path: Path) -> tuple[list[dict[str, Any]], list[int]]:
    """Every record of a results file (the later one of a key wins), and the bad lines' numbers.

    A torn last line (no newline at the end) is not a record and is not counted as bad.
    """
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        data = data[: data.rfind(b"\n") + 1]
    records: dict[str, dict[str, Any]] = {}
    bad = []
    for number, record in _lines(data):
        if record is None:
            bad.append(number)
        else:
            records.pop(record["key"], None)  # keeps the file's order of the latest records
            records[record["key"]] = record
    return list(records.values()), bad


class ResultStore:
    """The results file, open for appending (a context manager)."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.torn = False
        """Whether opening cut off a torn last line."""
        self.records: dict[str, dict[str, Any]] = {}
        """The records already in the file, by key."""
        self.bad_lines: list[int] = []
        if path.exists():
            self._repair()
        path.parent.mkdir(parents=True, exist_ok=True)
        self._fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)

    def _repair(self) -> None:
        data = self.path.read_bytes()
        if data and not data.endswith(b"\n"):
            # a kill in the middle of a write: the unfinished line is dropped for good
            keep = data.rfind(b"\n") + 1
            with open(self.path, "r+b") as fh:
                fh.truncate(keep)
                fh.flush()
                os.fsync(fh.fileno())
            self.torn = True
        records, self.bad_lines = read_records(self.path)
        self.records = {r["key"]: r for r in records}

    def append(self, record: dict[str, Any]) -> None:
        """Write ``record`` as one line and make it durable before returning."""
        line = (json.dumps(record, sort_keys=True, default=str) + "\n").encode("utf-8")
        view = memoryview(line)
        while view:  # one write in practice; a short write is continued, never interleaved
            written = os.write(self._fd, view)
            view = view[written:]
        os.fsync(self._fd)
        self.records[record["key"]] = record

    def close(self) -> None:
        """Close the file."""
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
