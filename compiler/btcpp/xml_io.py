"""The one safe reader of BehaviorTree.CPP XML, shared by the importer and the runtime loader.

Reading is safe by construction: lxml with entity resolution, DTD loading and
validation and network access off and ``huge_tree`` off; a DOCTYPE or entity
declaration is refused before the parser sees the document, so nothing the
input names is ever read.  Files over :data:`MAX_XML_BYTES` are refused before
they are parsed, and nesting is limited (libxml2 stops at 256 levels, the same
limit as BehaviorTree.CPP; the importer asks for :data:`MAX_DEPTH`).

Every problem becomes a diagnostic in the caller's sink (nothing raises), and
the decoded text is stored in the sink so that diagnostics can quote it.
:class:`Locator` turns an element or one of its attributes into a line *and*
column in that text, which lxml alone does not give.
"""

from __future__ import annotations

import re
from bisect import bisect_right
from dataclasses import dataclass

from lxml import etree

from ..diagnostics import (
    E_ENCODING,
    E_NESTING,
    E_TOO_LARGE,
    E_XML_FORBIDDEN,
    E_XML_MALFORMED,
    DiagnosticSink,
    Origin,
    decode_utf8,
)

MAX_XML_BYTES = 16 * 1024 * 1024
"""Larger files are refused (``E003``): no tree file written by hand or by skillc is that big."""

MAX_DEPTH = 200
"""Deepest element nesting the importer accepts (BT.CPP stops at 256; `.skill` source at 200)."""

_ENCODING_DECL = re.compile(
    rb"""\A(?:\xef\xbb\xbf)?\s*<\?xml[^>]*?encoding\s*=\s*["']([A-Za-z0-9._-]+)["']"""
)
_POSITION_SUFFIX = re.compile(r", line \d+, column \d+\s*\Z")


def safe_parser() -> etree.XMLParser:
    """An lxml parser that resolves no entity, loads no DTD and never touches the network."""
    return etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=True,
        remove_pis=True,
    )


def _origin(shown: str, line: int = 0, col: int = 0, end_col: int = 0) -> Origin:
    return Origin(shown, line, col, line if end_col else 0, end_col, kind="xml")


def parse_xml(
    data: bytes, shown: str, sink: DiagnosticSink, *, max_depth: int | None = None
) -> etree._Element | None:
    """The root element of safely parsed XML, or None after reporting the problem to ``sink``.

    ``shown`` names the input in diagnostics; its decoded text is stored in
    ``sink.sources[shown]``.  With ``max_depth``, deeper nesting is refused
    (``E005``) at the first element that is too deep.
    """
    whole = _origin(shown)
    if len(data) > MAX_XML_BYTES:
        sink.add(E_TOO_LARGE, f"the input is larger than {MAX_XML_BYTES // 2**20} MiB", whole)
        return None
    if not data.strip():
        sink.add(
            E_XML_MALFORMED,
            "the file is empty",
            whole,
            hint='a tree file starts with `<root BTCPP_format="4">`',
        )
        return None
    text = decode(data, shown, sink)
    if text is None:
        return None
    sink.sources[shown] = text
    forbidden = forbidden_prolog(text)
    if forbidden is not None:
        line, col, what = forbidden
        sink.add(
            E_XML_FORBIDDEN,
            f"{what} is not allowed in a tree file",
            _origin(shown, line, col),
            hint="BehaviorTree.CPP files need no DTD or entities; remove the <!DOCTYPE …> block",
        )
        return None
    try:
        root = etree.fromstring(data, safe_parser())
    except etree.XMLSyntaxError as err:
        _syntax_error(err, shown, text, sink)
        return None
    except (ValueError, etree.LxmlError) as err:  # pragma: no cover - other lxml failures
        sink.add(E_XML_MALFORMED, f"the XML cannot be parsed: {err}", whole)
        return None
    docinfo = root.getroottree().docinfo
    if docinfo.internalDTD is not None or docinfo.externalDTD is not None or docinfo.doctype:
        sink.add(E_XML_FORBIDDEN, "a DOCTYPE is not allowed in a tree file", _origin(shown, 1, 1))
        return None
    for node in root.iter():
        if isinstance(node, etree._Entity):
            sink.add(
                E_XML_FORBIDDEN,
                "entity references are not allowed in a tree file",
                _origin(shown, node.sourceline or 1, 1),
            )
            return None
    if max_depth is not None and not _check_depth(root, max_depth, shown, text, sink):
        return None
    return root


def _syntax_error(err: etree.XMLSyntaxError, shown: str, text: str, sink: DiagnosticSink) -> None:
    line, col = err.position if err.position else (0, 0)
    message = _POSITION_SUFFIX.sub("", str(err.msg or err))
    origin = _origin(shown, max(line, 1), max(col, 1))
    if message.startswith("Opening and ending tag mismatch"):
        origin = _end_tag_before(text, origin)
    if "Excessive depth" in message or "Maximum depth" in message:
        sink.add(
            E_NESTING,
            f"the XML is nested deeper than the parser's limit ({message})",
            origin,
            hint="split the tree into subtrees",
        )
    elif "Document is empty" in message or "Start tag expected" in message:
        sink.add(E_XML_MALFORMED, f"this is not an XML document ({message})", origin)
    elif "Entity" in message or "entity" in message:
        sink.add(
            E_XML_FORBIDDEN,
            f"entities are not allowed in a tree file ({message})",
            origin,
            hint="write the character itself, or a character reference such as `&#38;`",
        )
    else:
        sink.add(E_XML_MALFORMED, message, origin)


def _end_tag_before(text: str, origin: Origin) -> Origin:
    """The end tag libxml2 stopped after (it reports the column that follows it)."""
    lines = text.split("\n")
    if not 1 <= origin.line <= len(lines):
        return origin
    source = lines[origin.line - 1]
    start = source.rfind("</", 0, max(origin.col - 1, 0))
    if start < 0:
        return origin
    end = source.find(">", start)
    return _origin(origin.source, origin.line, start + 1, end + 2 if end >= 0 else start + 3)


def _check_depth(
    root: etree._Element, limit: int, shown: str, text: str, sink: DiagnosticSink
) -> bool:
    stack: list[tuple[etree._Element, int]] = [(root, 1)]
    while stack:
        el, depth = stack.pop()
        if depth > limit:
            sink.add(
                E_NESTING,
                f"the XML is nested deeper than {limit} levels",
                Locator(shown, text).element(el),
                hint="split the tree into subtrees",
            )
            return False
        stack.extend((child, depth + 1) for child in el)
    return True


def decode(data: bytes, shown: str, sink: DiagnosticSink) -> str | None:
    """The document's text (for quoting and the prolog check), or None after an encoding error."""
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        try:
            return data.decode("utf-16")
        except UnicodeDecodeError:
            sink.add(E_ENCODING, "the file is not valid UTF-16 text", _origin(shown, 1, 1))
            return None
    declared = _ENCODING_DECL.match(data)
    encoding = declared.group(1).decode("ascii").lower() if declared else "utf-8"
    if encoding.replace("_", "-") in ("utf-8", "utf8"):
        return decode_utf8(
            data, shown, sink, kind="xml", hint="tree files are UTF-8 XML; is this a binary file?"
        )
    try:
        return data.decode(encoding)
    except (LookupError, UnicodeDecodeError):
        sink.add(
            E_ENCODING,
            f"the file is not valid {encoding} text, as its XML declaration says",
            _origin(shown, 1, 1),
        )
        return None


def forbidden_prolog(text: str) -> tuple[int, int, str] | None:
    """(line, column, what) where the text declares a DOCTYPE or an entity, if it does."""
    pos = 0
    n = len(text)
    while pos < n:
        while pos < n and text[pos] in " \t\r\n\ufeff":
            pos += 1
        if text.startswith("<?", pos):
            end = text.find("?>", pos)
            pos = n if end < 0 else end + 2
        elif text.startswith("<!--", pos):
            end = text.find("-->", pos)
            pos = n if end < 0 else end + 3
        elif text.startswith("<!", pos):
            line, col = _line_col(text, pos)
            word = text[pos + 2 : pos + 10].upper()
            what = "an entity declaration" if word.startswith("ENTITY") else "a DOCTYPE declaration"
            return line, col, what
        else:
            break
    # Entity declarations outside a DOCTYPE are malformed anyway; refuse them outright too.
    index = text.find("<!ENTITY")
    if index >= 0:
        line, col = _line_col(text, index)
        return line, col, "an entity declaration"
    return None


def _line_col(text: str, pos: int) -> tuple[int, int]:
    return text.count("\n", 0, pos) + 1, pos - (text.rfind("\n", 0, pos) + 1) + 1


@dataclass
class Locator:
    """Line and column of elements and attributes in the text they were parsed from.

    lxml gives an element's line only (``sourceline``, which is the last line of
    a start tag that spans several).  The columns come from the text: its start
    tags, outside comments, CDATA and processing instructions, are in document
    order exactly the elements lxml returns, because a tree file holds no
    entities and no raw ``<`` in text or attribute values.
    """

    shown: str
    text: str

    def __post_init__(self) -> None:
        self._starts = [0, *(m.end() for m in re.finditer("\n", self.text))]
        self._tags: dict[etree._Element, int] = {}
        self._indexed: set[int] = set()

    def element(self, el: etree._Element | None) -> Origin:
        """Where an element starts: its line and the span of ``<tag``."""
        pos = self._tag_offset(el)
        if pos is None:
            return self._fallback(el)
        end = _TAG_NAME.match(self.text, pos + 1)
        return self._at(pos, (end.end() if end else pos + 1) - pos)

    def attribute(self, el: etree._Element | None, name: str) -> Origin:
        """Where the attribute ``name`` of ``el`` is written (the element when it is not found)."""
        pos = self._tag_offset(el)
        if pos is None:
            return self._fallback(el)
        tag = _TAG_NAME.match(self.text, pos + 1)
        cursor = tag.end() if tag else pos + 1
        while (match := _ATTRIBUTE.match(self.text, cursor)) is not None:
            if match.group(1) == name:
                return self._at(match.start(1), len(name))
            cursor = match.end()
        return self.element(el)

    def _tag_offset(self, el: etree._Element | None) -> int | None:
        if el is None or not isinstance(el.tag, str):
            return None
        root = el.getroottree().getroot()
        if id(root) not in self._indexed:
            self._index(root)
        return self._tags.get(el)

    def _index(self, root: etree._Element) -> None:
        self._indexed.add(id(root))
        elements = [el for el in root.iter() if isinstance(el.tag, str)]
        offsets = [m.start() for m in _MARKUP.finditer(self.text) if m.group(1) is not None]
        if len(offsets) != len(elements):
            return  # not the text this tree was parsed from: fall back to sourceline
        for el, pos in zip(elements, offsets, strict=True):
            line = el.sourceline if isinstance(el.sourceline, int) else 0
            if self._line_of(pos) > line:
                return
            self._tags[el] = pos

    def _line_of(self, pos: int) -> int:
        return bisect_right(self._starts, pos)

    def _at(self, pos: int, width: int) -> Origin:
        line = self._line_of(pos)
        col = pos - self._starts[line - 1] + 1
        return _origin(self.shown, line, col, col + max(width, 1))

    def _fallback(self, el: etree._Element | None) -> Origin:
        line = el.sourceline if el is not None and isinstance(el.sourceline, int) else 0
        return _origin(self.shown, line, 1 if line else 0)


_MARKUP = re.compile(r"<!--.*?-->|<!\[CDATA\[.*?\]\]>|<\?.*?\?>|<!|<([^\s/>!?])", re.DOTALL)
_TAG_NAME = re.compile(r"[^\s/>]+")
_ATTRIBUTE = re.compile(r"""\s*([^\s=/>"']+)\s*=\s*(?:"[^"]*"|'[^']*')""")


__all__ = [
    "MAX_DEPTH",
    "MAX_XML_BYTES",
    "Locator",
    "decode",
    "forbidden_prolog",
    "parse_xml",
    "safe_parser",
]
