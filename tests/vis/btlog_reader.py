"""A reader of BehaviorTree.CPP's FileLogger2 files, written from the format's definition.

The definition is ``include/behaviortree_cpp/loggers/bt_file_logger_v2.h`` and
``src/loggers/bt_file_logger_v2.cpp`` of BehaviorTree.CPP: the text
``BTCPP4-FileLogger2``, a protocol byte, a little-endian int32 N, N bytes of
XML, a little-endian int64 first timestamp (µs since the epoch), then records
of 9 bytes: 6 bytes of µs since the first timestamp, a 2-byte node UID, a
1-byte NodeStatus (IDLE 0, RUNNING 1, SUCCESS 2, FAILURE 3, SKIPPED 4).  It
shares no code with the writer (``skillc.runtime.loggers.btlog``).
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path

from lxml import etree
from skillc.compiler.btcpp.xml_io import safe_parser

STATUS_NAMES = {0: "IDLE", 1: "RUNNING", 2: "SUCCESS", 3: "FAILURE", 4: "SKIPPED"}


@dataclass
class Btlog:
    protocol: int
    xml: str
    first_usec: int
    transitions: list[tuple[int, int, str]]  # (µs, UID, status name)

    def nodes(self) -> dict[int, etree._Element]:
        """Every element of the XML that carries a ``_uid``, by UID."""
        root = etree.fromstring(self.xml.encode("utf-8"), safe_parser())
        return {int(el.get("_uid")): el for el in root.iter() if el.get("_uid") is not None}


def read_btlog(data: bytes | Path) -> Btlog:
    if isinstance(data, Path):
        data = data.read_bytes()
    magic = b"BTCPP4-FileLogger2"
    assert data[: len(magic)] == magic, "not a FileLogger2 file"
    pos = len(magic)
    protocol = data[pos]
    pos += 1
    (size,) = struct.unpack_from("<i", data, pos)
    pos += 4
    xml = data[pos: pos + size].decode("utf-8")
    pos += size
    (first,) = struct.unpack_from("<q", data, pos)
    pos += 8
    body = data[pos:]
    assert len(body) % 9 == 0, "truncated transition record"
    transitions = []
    for k in range(0, len(body), 9):
        usec = int.from_bytes(body[k: k + 6], "little")
        uid = int.from_bytes(body[k + 6: k + 8], "little")
        transitions.append((usec, uid, STATUS_NAMES[body[k + 8]]))
    return Btlog(protocol, xml, first, transitions)
