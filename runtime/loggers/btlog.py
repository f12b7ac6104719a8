"""BehaviorTree.CPP's ``FileLogger2`` format (``.btlog``), which Groot2 opens and replays.

The layout, as ``bt_file_logger_v2.{h,cpp}`` write it (integers little endian):

- the 18 bytes ``BTCPP4-FileLogger2``, then one byte, the protocol version (1);
- 4 bytes: the length N of the XML (int32), then the N bytes of the XML (the
  tree as ``WriteTreeToXML(tree, true, true)`` prints it: see
  :func:`~.xmltree.logger_xml`);
- 8 bytes: the first timestamp, microseconds since the epoch (int64);
- then one 9-byte record per status transition: 6 bytes of microseconds since
  the first timestamp, 2 bytes of node UID, 1 byte of status (IDLE 0,
  RUNNING 1, SUCCESS 2, FAILURE 3, SKIPPED 4).  Transitions to IDLE are
  logged (the logger enables them).

Our runs are simulated: a transition's timestamp is the world's simulated
time, so that a replay shows the run's own time line; the first timestamp is
the wall clock when the log started.
"""

from __future__ import annotations

import struct
import time
from pathlib import Path
from typing import IO, Any

from ..nodes.base import Node
from ..status import Status
from ..tree import Tree
from .observer import observe
from .xmltree import logger_xml, tree_nodes

MAGIC = b"BTCPP4-FileLogger2"
PROTOCOL = 1
STATUS_CODES: dict[Status, int] = {
    Status.IDLE: 0, Status.RUNNING: 1, Status.SUCCESS: 2, Status.FAILURE: 3, Status.SKIPPED: 4,
}
"""BT.CPP's ``NodeStatus`` values."""

_MAX_USEC = (1 << 48) - 1
_MAX_UID = (1 << 16) - 1


class BtlogWriter:
    """Writes a ``.btlog`` of ``tree`` (built from ``doc``) while it runs; :meth:`close` at the end."""

    def __init__(self, path: str | Path, doc: Any, tree: Tree, *,
                 start_usec: int | None = None) -> None:
        if Path(path).suffix != ".btlog":  # Groot2 reads only this suffix (BT.CPP refuses others)
            raise ValueError(f"{path}: the file name must end in .btlog")
        infos = tree_nodes(doc, tree)
        if len(infos) > _MAX_UID:
            raise ValueError(f"{path}: {len(infos)} nodes do not fit the format's 16-bit UIDs")
        self.uids = {id(info.node): info.uid for info in infos}
        self.now = tree.ctx.now
        self.transitions: list[tuple[int, int, int]] = []
        """(microseconds, UID, status code) as written, for tests and callers."""
        xml = logger_xml(doc, infos).encode("utf-8")
        self._fh: IO[bytes] = open(path, "wb")  # noqa: SIM115 - closed by close()
        first = int(time.time() * 1e6) if start_usec is None else start_usec
        self._fh.write(MAGIC + bytes([PROTOCOL]) + struct.pack("<i", len(xml)) + xml
                       + struct.pack("<q", first))
        self._detach = observe(tree.root, self._changed)

    def _changed(self, node: Node, old: Status, new: Status) -> None:
        usec = min(max(round(self.now() * 1e6), 0), _MAX_USEC)
        uid = self.uids.get(id(node))
        if uid is None:
            return
        code = STATUS_CODES[new]
        self.transitions.append((usec, uid, code))
        self._fh.write(usec.to_bytes(6, "little") + uid.to_bytes(2, "little") + bytes([code]))

    def close(self) -> None:
        """Stop observing and close the file."""
        self._detach()
        self._fh.close()
