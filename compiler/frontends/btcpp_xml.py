"""Front end: BehaviorTree.CPP v4 XML → IR module (the importer behind ``skillc decompile``).

:func:`import_xml` inverts :mod:`skillc.compiler.backends.btcpp_xml`: printing the
module it returns as `.skill` source and compiling that gives back the same trees
(modulo formatting, ``name=`` attributes and attribute order).  Anything that
cannot be expressed in the skill language is reported, never silently changed.

Parsing is safe: lxml with entities, DTD loading and network access off and
``huge_tree`` off; a DOCTYPE or entity declaration is refused (``E041``) before
the parser sees the document, so nothing the input names is ever read.  Bad
input of any kind (empty, binary, invalid UTF-8, malformed, too deep, too big)
becomes a diagnostic; nothing raises to the caller.

Mapping (each line the inverse of a lowering):

* ``<BehaviorTree ID>`` → a skill; the tree ``main_tree_to_execute`` names → the
  task; a tree that is exactly NL2BT's primitive shape ``Sequence[requires,
  Fallback[skip when, do]]`` (or a reduced form: no ``requires``, no ``skip
  when``, a lone action) whose conditions are condition leaves and whose ``do``
  is an action leaf → a primitive; ``_description`` → the description.
* a leaf element, compact ``<move_to target="{des}"/>`` or explicit
  ``<Action ID="move_to" …/>`` / ``<Condition ID=…/>`` → a call (a condition
  leaf as a statement → ``check``); ``<SubTree ID=T p="…"/>`` → a call of ``T``.
* ``{p}`` (and ``{=}``) → the parameter or local ``p``; a literal → a typed
  literal by the port's type, or a bare name for Object/Location ports (with the
  ``object``/``location`` declarations it needs) and enum ports (the port text
  ``Name: one of a, b`` declares the enum).
* controls and decorators → the statement that lowers to them; a Sequence of
  conditions (or a Fallback of conditions, an Inverter over one) in statement
  position → ``check a and b`` (``or``, ``not``); ``Fallback[c,
  RetryUntilSuccessful(N)[Sequence[B…, c]]]`` → ``until c max N { B }``
  (``N = -1``: no ``max``).  A body is a Sequence: a root (or decorator child)
  ``<Sequence>`` with two or more children is the statement list itself, one
  with a single child is an explicit ``sequence { … }``.

Declarations:

* ``<TreeNodesModel>`` leaves → ``action``/``condition`` declarations with their
  ``input_port`` parameters (type from the port text when it names a language
  type, else from ``type=``: ``bool``/``int``/``double``/``std::string``; other
  C++ types are read as String), defaults from ``default=``, descriptions from
  ``_description``.
* A leaf used but not declared gets an inferred declaration and a warning
  (``W102``): its ports are the attributes seen (every use must give every
  port), each String unless all its literal values read back exactly as Bool,
  Int or Float, or unless it is only given parameters of one known type; it is a
  condition when it is written ``<Condition ID=…>`` or used where a condition is
  required (the condition of IfThenElse/WhileDoElse: an action can never be
  tested, while a condition may also stand as a statement), else an action.
* A ``<SubTree>`` model entry gives a tree's parameters.  A tree without one
  gets as parameters the ``{key}`` references it reads that no SetBlackboard in
  it writes, in document order, then any other port its callers remap; each
  parameter's type is the type of the ports it is passed to inside the tree, or
  else what its callers pass.  The same rule types a model port that has no
  type.

Refused (``E043`` unless noted): nodes other than the standard ones listed in
DESIGN.md ("Switch2", "Script", "Delay", "TryCatch", custom controls …);
pre/post-condition scripts; ``_autoremap``; ``{@key}``; blackboard references as
counts; output ports; ``<include>``; IDs and port names that are not skill
identifiers (``Move-To``, ``a.b``); conditions of IfThenElse/WhileDoElse that are
not condition expressions; inconsistent files (``E042``: missing ``<root>``, a
tree with no or two children, an unknown port, a missing mandatory remap,
recursive trees …).  Every problem in the file is reported in one run.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from .. import ir
from ..diagnostics import (
    E_ENCODING,
    E_NESTING,
    E_READ,
    E_TOO_LARGE,
    E_XML_FORBIDDEN,
    E_XML_MALFORMED,
    E_XML_STRUCTURE,
    E_XML_UNSUPPORTED,
    W_INFERRED_LEAF,
    Code,
    DiagnosticSink,
)
from ..typecheck import BTCPP_BUILTIN_IDS, check_program

MAX_XML_BYTES = 16 * 1024 * 1024
"""Larger files are refused (``E003``): no tree file written by hand or by skillc is that big."""

MAX_DEPTH = 200
"""Deepest element nesting accepted (BT.CPP stops at 256; `.skill` source at 200 braces)."""

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_INT = re.compile(r"[+-]?[0-9]+\Z")
_ENUM_TEXT = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\s*:\s*one of\s+(.*)\Z", re.DOTALL)
_ENCODING_DECL = re.compile(
    rb"""\A(?:\xef\xbb\xbf)?\s*<\?xml[^>]*?encoding\s*=\s*["']([A-Za-z0-9._-]+)["']"""
)
_POSITION_SUFFIX = re.compile(r", line \d+, column \d+\s*\Z")

STATEMENT_KEYWORDS = frozenset(
    "check sequence memory fallback reactive parallel if while until retry repeat timeout "
    "invert force keep set succeed fail".split()
)
"""Words that start a statement: a leaf or tree with such a name cannot be called."""

RESERVED_CALL_NAMES = STATEMENT_KEYWORDS | {"true", "false", "not"}
"""Names a leaf, primitive or skill cannot have in the skill language."""

RESERVED_VALUE_NAMES = frozenset({"true", "false"})
"""Names a parameter, symbol, enum or enum member cannot have."""

CHILD_LIST_NODES: dict[str, type] = {
    "Sequence": ir.Sequence,
    "SequenceWithMemory": ir.MemorySequence,
    "Fallback": ir.Fallback,
    "ReactiveSequence": ir.ReactiveSequence,
    "ReactiveFallback": ir.ReactiveFallback,
}
"""Controls whose children are a statement list, one statement each."""

DECORATOR_NODES: dict[str, type] = {
    "Inverter": ir.Invert,
    "ForceSuccess": ir.ForceSuccess,
    "ForceFailure": ir.ForceFailure,
    "KeepRunningUntilFailure": ir.KeepRunning,
}
"""Decorators without ports: their child is a body."""

COUNTED_NODES: dict[str, tuple[type, str]] = {
    "RetryUntilSuccessful": (ir.Retry, "num_attempts"),
    "Repeat": (ir.Repeat, "num_cycles"),
    "Timeout": (ir.Timeout, "msec"),
}
"""Decorators with one required integer port."""

NODE_PORTS: dict[str, frozenset[str]] = {
    **{tag: frozenset() for tag in CHILD_LIST_NODES},
    **{tag: frozenset() for tag in DECORATOR_NODES},
    **{tag: frozenset({port}) for tag, (_, port) in COUNTED_NODES.items()},
    "Parallel": frozenset({"success_count", "failure_count"}),
    "IfThenElse": frozenset(),
    "WhileDoElse": frozenset(),
    "SetBlackboard": frozenset({"output_key", "value"}),
    "AlwaysSuccess": frozenset(),
    "AlwaysFailure": frozenset(),
}
"""The standard nodes the skill language can express, with the ports each takes."""

_LEAF_NODES = frozenset({"SetBlackboard", "AlwaysSuccess", "AlwaysFailure"})
_SCRIPT_ATTRIBUTES = frozenset(
    "_failureIf _successIf _skipIf _while _onHalted _onFailure _onSuccess _post".split()
)
_EXPLICIT_TAGS = {"Action": "action", "Condition": "condition", "Decorator": None, "Control": None}
_BT_BOOLS = {
    "true": True,
    "false": False,
    "TRUE": True,
    "FALSE": False,
    "True": True,
    "False": False,
}
_CPP_INT = re.compile(
    r"(?:unsigned|signed|short|int|long|long long|unsigned int|unsigned long|size_t|"
    r"u?int(?:8|16|32|64)_t|unsigned long long|long int)\Z"
)
_CPP_FLOAT = frozenset({"double", "float", "long double"})


# --------------------------------------------------------------------------- results


@dataclass
class DecompileResult:
    """The diagnostics of an import and the module it produced (None after an error)."""

    sink: DiagnosticSink = field(default_factory=DiagnosticSink)
    module: ir.Module | None = None
    source: str | None = None
    """The module printed as canonical `.skill` source (None when the import failed)."""

    @property
    def ok(self) -> bool:
        """True when no error was reported."""
        return not self.sink.has_errors

    def render(self) -> str:
        """The diagnostics as text (empty when there are none)."""
        return self.sink.render()


def decompile_path(path: Path) -> DecompileResult:
    """Import a BehaviorTree.CPP v4 XML file as an IR module, with its canonical source."""
    from .loader import display_path

    result = DecompileResult()
    shown = display_path(path)
    try:
        size = path.stat().st_size
        if size > MAX_XML_BYTES:
            result.sink.add(
                E_TOO_LARGE,
                f"`{shown}` is {size / 1e6:.1f} MB; the limit is {MAX_XML_BYTES // 2**20} MiB",
                ir.Origin(shown, kind="xml"),
            )
            return result
        data = path.read_bytes()
    except IsADirectoryError:
        result.sink.add(
            E_READ, f"`{shown}` is a directory, not an XML file", ir.Origin(shown, kind="xml")
        )
        return result
    except OSError as err:
        result.sink.add(
            E_READ, f"cannot read `{shown}`: {err.strerror or err}", ir.Origin(shown, kind="xml")
        )
        return result
    return decompile_bytes(data, shown, result)


def decompile_bytes(
    data: bytes, shown: str = "<input>", result: DecompileResult | None = None
) -> DecompileResult:
    """Import XML bytes that are not on disk (``shown`` names them in diagnostics)."""
    result = result or DecompileResult()
    result.module = import_xml(data, shown, result.sink)
    if result.module is not None:
        from ..backends.skill_source import format_module

        result.source = format_module(result.module)
    return result


# --------------------------------------------------------------------------- entry point


def import_xml(data: bytes, shown_path: str, sink: DiagnosticSink) -> ir.Module | None:
    """BehaviorTree.CPP v4 XML → an IR module, or None after reporting why it cannot be imported.

    Warnings (inferred leaves, unused parameters) may be reported with a module.
    The module is checked like parsed source before it is returned.
    """
    root = _parse(data, shown_path, sink)
    if root is None:
        return None
    importer = _Importer(shown_path, sink, sink.sources.get(shown_path, ""))
    try:
        module = importer.run(root)
    except RecursionError:
        sink.add(E_NESTING, "the tree is nested too deeply", ir.Origin(shown_path, kind="xml"))
        return None
    if module is None or sink.has_errors:
        return None
    try:
        check_program(ir.Program((module,), module.path), sink)
    except RecursionError:
        sink.add(E_NESTING, "the tree is nested too deeply", ir.Origin(shown_path, kind="xml"))
        return None
    return None if sink.has_errors else module


# --------------------------------------------------------------------------- parsing


def _parser() -> etree.XMLParser:
    return etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        huge_tree=False,
        remove_comments=True,
        remove_pis=True,
        dtd_validation=False,
    )


def _parse(data: bytes, shown: str, sink: DiagnosticSink) -> etree._Element | None:
    """The root element of safely parsed XML, or None after reporting the problem."""
    whole = ir.Origin(shown, kind="xml")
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
    text = _decode(data, shown, sink)
    if text is None:
        return None
    sink.sources[shown] = text
    forbidden = _forbidden_prolog(text)
    if forbidden is not None:
        line, col, what = forbidden
        sink.add(
            E_XML_FORBIDDEN,
            f"{what} is not allowed in a tree file",
            ir.Origin(shown, line, col, kind="xml"),
            hint="BehaviorTree.CPP files need no DTD or entities; remove the <!DOCTYPE …> block",
        )
        return None
    try:
        root = etree.fromstring(data, _parser())
    except etree.XMLSyntaxError as err:
        line, col = err.position if err.position else (0, 0)
        message = _POSITION_SUFFIX.sub("", str(err.msg or err))
        origin = ir.Origin(shown, max(line, 1), max(col, 1), kind="xml")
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
        return None
    except (
        ValueError,
        etree.LxmlError,
    ) as err:  # pragma: no cover - lxml reports other failures this way
        sink.add(E_XML_MALFORMED, f"the XML cannot be parsed: {err}", whole)
        return None
    docinfo = root.getroottree().docinfo
    if docinfo.internalDTD is not None or docinfo.externalDTD is not None or docinfo.doctype:
        sink.add(
            E_XML_FORBIDDEN,
            "a DOCTYPE is not allowed in a tree file",
            ir.Origin(shown, 1, 1, kind="xml"),
        )
        return None
    for node in root.iter():
        if isinstance(node, etree._Entity):
            sink.add(
                E_XML_FORBIDDEN,
                "entity references are not allowed in a tree file",
                ir.Origin(shown, node.sourceline or 1, 1, kind="xml"),
            )
            return None
    return root


def _decode(data: bytes, shown: str, sink: DiagnosticSink) -> str | None:
    """The document's text (for quoting and the prolog check), or None after an encoding error."""
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        try:
            return data.decode("utf-16")
        except UnicodeDecodeError:
            sink.add(
                E_ENCODING, "the file is not valid UTF-16 text", ir.Origin(shown, 1, 1, kind="xml")
            )
            return None
    declared = _ENCODING_DECL.match(data)
    encoding = declared.group(1).decode("ascii").lower() if declared else "utf-8"
    if encoding.replace("_", "-") in ("utf-8", "utf8"):
        try:
            return data.decode("utf-8").removeprefix("\ufeff")
        except UnicodeDecodeError as err:
            line = data.count(b"\n", 0, err.start) + 1
            col = err.start - (data.rfind(b"\n", 0, err.start) + 1) + 1
            sink.add(
                E_ENCODING,
                f"byte 0x{data[err.start]:02x} at offset {err.start} is not valid UTF-8",
                ir.Origin(shown, line, col, line, col + 1, kind="xml"),
                hint="tree files are UTF-8 XML; is this a binary file?",
            )
            return None
    try:
        return data.decode(encoding)
    except (LookupError, UnicodeDecodeError):
        sink.add(
            E_ENCODING,
            f"the file is not valid {encoding} text, as its XML declaration says",
            ir.Origin(shown, 1, 1, kind="xml"),
        )
        return None


def _forbidden_prolog(text: str) -> tuple[int, int, str] | None:
    """Where the prolog declares a DOCTYPE or an entity (the only places they can be), if it does."""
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
            line = text.count("\n", 0, pos) + 1
            col = pos - (text.rfind("\n", 0, pos) + 1) + 1
            word = text[pos + 2 : pos + 10].upper()
            what = "an entity declaration" if word.startswith("ENTITY") else "a DOCTYPE declaration"
            return line, col, what
        else:
            break
    # Entity declarations outside a DOCTYPE are malformed anyway; refuse them outright too.
    index = text.find("<!ENTITY")
    if index >= 0:
        line = text.count("\n", 0, index) + 1
        return line, index - (text.rfind("\n", 0, index) + 1) + 1, "an entity declaration"
    return None


# --------------------------------------------------------------------------- model data


@dataclass
class _Port:
    """A port of a leaf or a tree: its language type (None: to be inferred) and raw default."""

    name: str
    type: str | None
    default: str | None
    origin: ir.Origin


@dataclass
class _Leaf:
    name: str
    kind: ir.LeafKind
    ports: list[_Port]
    description: str | None
    declared: bool
    origin: ir.Origin
    bad: bool = False


@dataclass
class _LeafUse:
    element: etree._Element
    in_condition: bool
    explicit: str | None


@dataclass
class _Tree:
    id: str
    element: etree._Element
    child: etree._Element | None
    description: str | None
    origin: ir.Origin
    model: list[_Port] | None = None
    params: list[_Port] = field(default_factory=list)
    set_keys: dict[str, str] = field(default_factory=dict)
    leaf_elements: list[etree._Element] = field(default_factory=list)
    calls: list[tuple[etree._Element, str]] = field(default_factory=list)
    sets: list[etree._Element] = field(default_factory=list)

    def key_type(self, key: str) -> str | None:
        """The type of a parameter or SetBlackboard key of the tree (None if neither)."""
        for param in self.params:
            if param.name == key:
                return param.type
        return self.set_keys.get(key)

    locals: frozenset[str] = frozenset()
    """Names that ``{name}`` may reference inside the tree (set with the parameters)."""


# --------------------------------------------------------------------------- the importer


class _Importer:
    """One import: collects declarations, infers what the file leaves out, converts the trees."""

    def __init__(self, shown: str, sink: DiagnosticSink, text: str) -> None:
        self.shown = shown
        self.sink = sink
        self.lines = text.splitlines()
        self.trees: dict[str, _Tree] = {}
        self.leaves: dict[str, _Leaf] = {}
        self.tree_models: dict[str, list[_Port]] = {}
        self.custom_nodes: set[str] = set()
        self.enums: dict[str, tuple[tuple[str, ...], ir.Origin]] = {}
        self.symbols: dict[str, tuple[ir.SymbolKind, ir.Origin]] = {}
        self.main: str | None = None
        self._ids: dict[etree._Element, tuple[str | None, str | None]] = {}
        self._cond_cache: dict[etree._Element, bool] = {}
        self._uses: dict[str, list[_LeafUse]] = {}
        self._reported: set[tuple[int, str]] = set()
        self._inferred: list[tuple[_Leaf, str]] = []
        self._tree_by_element: dict[etree._Element, _Tree] = {}
        self._callers: dict[str, list[etree._Element]] = {}
        self._origins: dict[etree._Element, ir.Origin] = {}

    # ---- diagnostics
    def origin(self, el: etree._Element | None) -> ir.Origin:
        """Where an element starts: its line and the column of ``<tag``."""
        if el is None or not el.sourceline:
            return ir.Origin(self.shown, kind="xml")
        cached = self._origins.get(el)
        if cached is None:
            cached = self._origins[el] = self._find_origin(el)
        return cached

    def _find_origin(self, el: etree._Element) -> ir.Origin:
        line = el.sourceline if isinstance(el.sourceline, int) else 0
        tag = el.tag if isinstance(el.tag, str) else ""
        if tag.startswith("{"):
            local = tag.rpartition("}")[2]
            tag = f"{el.prefix}:{local}" if el.prefix else local
        needle = "<" + tag
        for candidate in range(line, max(line - 50, 0), -1):
            if candidate > len(self.lines):
                continue
            text = self.lines[candidate - 1]
            col = text.find(needle)
            if col >= 0:
                return ir.Origin(
                    self.shown, candidate, col + 1, candidate, col + 1 + len(needle), kind="xml"
                )
        return ir.Origin(self.shown, line, 1, kind="xml")

    def error(
        self, code: Code, message: str, el: etree._Element | None, hint: str | None = None
    ) -> None:
        """Report one problem at an element (the same message at the same element only once)."""
        key = (id(el), message)
        if key in self._reported:
            return
        self._reported.add(key)
        self.sink.add(code, message, self.origin(el), hint=hint)

    def unsupported(self, message: str, el: etree._Element | None, hint: str | None = None) -> None:
        """Report something the skill language cannot express."""
        self.error(E_XML_UNSUPPORTED, message, el, hint)

    def structure(self, message: str, el: etree._Element | None, hint: str | None = None) -> None:
        """Report something BehaviorTree.CPP itself would reject."""
        self.error(E_XML_STRUCTURE, message, el, hint)

    def valid_name(
        self, name: str, what: str, el: etree._Element | None, *, callable_: bool = False
    ) -> bool:
        """Whether ``name`` can be written in the skill language; reports it when it cannot."""
        if not _IDENT.match(name):
            fixed = re.sub(r"[^A-Za-z0-9_]", "_", name) or "_"
            if not re.match(r"[A-Za-z_]", fixed):
                fixed = "_" + fixed
            self.unsupported(
                f"{what} `{name}` is not a valid skill identifier",
                el,
                hint=f"identifiers are letters, digits and `_`; rename it in the XML, e.g. to `{fixed}`",
            )
            return False
        reserved = RESERVED_CALL_NAMES if callable_ else RESERVED_VALUE_NAMES
        if name in reserved:
            self.unsupported(
                f"{what} `{name}` is a keyword of the skill language",
                el,
                hint=f"rename it in the XML, e.g. to `{name}_`",
            )
            return False
        return True

    # ---- the run
    def run(self, root: etree._Element) -> ir.Module | None:
        """The module of a parsed document, or None after reporting errors."""
        if not self.read_root(root):
            return None
        if not self.check_depth(root):
            return None
        for tree in self.trees.values():
            if tree.child is not None:
                self.scan(tree)
        self.infer_leaves()
        order = self.tree_order()
        if order is None:
            return None
        for _ in range(1 + sum(len(leaf.ports) for leaf in self.leaves.values())):
            for name in order:
                self.infer_params(self.trees[name])
            if not self.close_open_ports():
                break
        self.warn_inferred()
        definitions: list[ir.Decl] = []
        for tree in self.trees.values():
            defn = self.convert_tree(tree)
            if defn is not None:
                definitions.append(defn)
        leaf_decls = [d for leaf in self.leaves.values() if (d := self.leaf_decl(leaf)) is not None]
        self.check_name_clashes()
        if self.sink.has_errors:
            return None
        decls: list[ir.Decl] = []
        for name, (members, origin) in self.enums.items():
            decls.append(ir.EnumDecl(name, members, origin=origin))
        for kind in ("object", "location"):
            for name, (symbol_kind, origin) in self.symbols.items():
                if symbol_kind == kind:
                    decls.append(ir.SymbolDecl(symbol_kind, name, origin=origin))
        decls.extend(leaf_decls)
        decls.extend(definitions)
        return ir.Module(self.shown, tuple(decls), origin=ir.Origin(self.shown, 1, 1, kind="xml"))

    # ---- file structure
    def read_root(self, root: etree._Element) -> bool:
        """Collect the trees and the model; False when the file is not a tree file at all."""
        if root.tag != "root":
            self.structure(
                f"the root element is <{root.tag}>, not <root>",
                root,
                hint='a BehaviorTree.CPP file is `<root BTCPP_format="4"> <BehaviorTree ID="…"> … </root>`',
            )
            return False
        fmt = root.get("BTCPP_format")
        if fmt is not None and fmt.strip() != "4":
            self.structure(
                f'this is a BTCPP_format="{fmt}" file; only version 4 is read',
                root,
                hint="convert it with BehaviorTree.CPP's convert_v3_to_v4.py",
            )
            return False
        models = []
        elements = [child for child in root if isinstance(child.tag, str)]
        trees = [el for el in elements if el.tag == "BehaviorTree"]
        for el in elements:
            if el.tag == "TreeNodesModel":
                models.append(el)
            elif el.tag == "include":
                self.unsupported(
                    "<include> is not supported: the importer never reads other files",
                    el,
                    hint="merge the included trees into this file",
                )
            elif el.tag != "BehaviorTree":
                self.structure(f"<{el.tag}> cannot appear under <root>", el)
        for extra in models[1:]:
            self.structure("a file can hold only one <TreeNodesModel>", extra)
        if not trees:
            self.structure("the file has no <BehaviorTree>", root)
            return False
        for el in trees:
            self.read_tree(el, single=len(trees) == 1)
        if models:
            self.read_model(models[0])
        main = root.get("main_tree_to_execute")
        if main is not None:
            if main in self.trees:
                self.main = main
            else:
                self.structure(
                    f"main_tree_to_execute names `{main}`, but there is no such <BehaviorTree>",
                    root,
                )
        elif len(trees) == 1 and trees[0].get("ID") is None and "MainTree" in self.trees:
            self.main = "MainTree"
        return True

    def read_tree(self, el: etree._Element, *, single: bool) -> None:
        tree_id = el.get("ID")
        if tree_id is None:
            if not single:
                self.structure("a <BehaviorTree> needs an ID when the file has several", el)
                return
            tree_id = "MainTree"
        if tree_id in self.trees:
            self.structure(f"two trees are called `{tree_id}`", el)
            return
        if not self.valid_name(tree_id, "the tree ID", el, callable_=True):
            return
        if tree_id in BTCPP_BUILTIN_IDS:
            self.structure(
                f"the tree ID `{tree_id}` is the name of a built-in node",
                el,
                hint=f"rename it, e.g. `{tree_id}_`",
            )
            return
        children = [child for child in el if isinstance(child.tag, str)]
        child: etree._Element | None = None
        if len(children) != 1:
            self.structure(f"tree `{tree_id}` must have exactly one child, not {len(children)}", el)
        else:
            child = children[0]
        description = el.get("_description") or None  # the back end writes no empty description
        self.trees[tree_id] = _Tree(tree_id, el, child, description, self.origin(el))

    def read_model(self, model: etree._Element) -> None:
        for entry in model:
            if not isinstance(entry.tag, str):
                continue
            kind = entry.tag
            entry_id = entry.get("ID")
            if kind not in ("Action", "Condition", "SubTree", "Decorator", "Control"):
                self.structure(f"<{kind}> cannot appear in <TreeNodesModel>", entry)
                continue
            if entry_id is None:
                if kind == "SubTree":
                    self.structure("a <SubTree> model entry needs an ID", entry)
                continue  # BT.CPP accepts an Action/Condition entry without ID, and so do we
            if kind in ("Decorator", "Control"):
                self.custom_nodes.add(entry_id)
                continue
            if entry_id in self.leaves or entry_id in self.tree_models:
                self.structure(f"`{entry_id}` is declared twice in <TreeNodesModel>", entry)
                continue
            if kind == "SubTree":
                self.tree_models[entry_id] = self.read_ports(entry, for_tree=True)
                tree = self.trees.get(entry_id)
                if tree is not None:
                    tree.model = self.tree_models[entry_id]
                continue
            if entry_id in self.trees:
                self.structure(
                    f"`{entry_id}` is both a <BehaviorTree> and a leaf in <TreeNodesModel>", entry
                )
                continue
            ok = self.valid_name(entry_id, "the leaf ID", entry, callable_=True)
            if ok and entry_id in BTCPP_BUILTIN_IDS:
                self.structure(f"the leaf `{entry_id}` has the name of a built-in node", entry)
                ok = False
            ports = self.read_ports(entry, for_tree=False)
            leaf_kind: ir.LeafKind = "action" if kind == "Action" else "condition"
            self.leaves[entry_id] = _Leaf(
                entry_id,
                leaf_kind,
                ports,
                entry.get("_description") or None,
                True,
                self.origin(entry),
                bad=not ok,
            )

    def read_ports(self, entry: etree._Element, *, for_tree: bool) -> list[_Port]:
        ports: list[_Port] = []
        seen: set[str] = set()
        for port in entry:
            if not isinstance(port.tag, str) or port.tag == "MetadataFields":
                continue
            if port.tag in ("output_port", "inout_port"):
                self.unsupported(
                    f"<{port.tag}> `{port.get('name', '?')}` of `{entry.get('ID')}`: "
                    "the skill language has no output ports",
                    port,
                )
                continue
            if port.tag != "input_port":
                self.structure(f"<{port.tag}> cannot appear in a model entry", port)
                continue
            name = port.get("name")
            if name is None:
                self.structure(f"a port of `{entry.get('ID')}` has no name", port)
                continue
            if name.startswith("_"):
                self.structure(
                    f"`{name}` cannot be a port: BehaviorTree.CPP reads attributes starting with `_` as metadata",
                    port,
                )
                continue
            if not self.valid_name(name, "the port name", port):
                continue
            if name in seen:
                self.structure(f"`{entry.get('ID')}` declares the port `{name}` twice", port)
                continue
            seen.add(name)
            port_type = self.port_type(port, for_tree=for_tree)
            ports.append(_Port(name, port_type, port.get("default"), self.origin(port)))
        return ports

    def port_type(self, port: etree._Element, *, for_tree: bool) -> str | None:
        """A model port's language type: from its text (``Location``, ``Dir: one of a, b``) or ``type=``."""
        text = " ".join((port.text or "").split())
        cpp = port.get("type")
        cpp_type = _cpp_type(cpp) if cpp is not None else None
        match = _ENUM_TEXT.fullmatch(text)
        if match is not None and cpp_type in (None, "String"):
            name = match.group(1)
            members = tuple(m.strip() for m in match.group(2).split(",") if m.strip())
            if self.register_enum(name, members, port):
                return name
            return "String"
        if text in ir.BUILTIN_TYPES and (cpp_type is None or _compatible(text, cpp_type)):
            return text
        if cpp_type is not None:
            return cpp_type
        return None if for_tree else "String"

    def register_enum(self, name: str, members: tuple[str, ...], el: etree._Element) -> bool:
        if not self.valid_name(name, "the enum name", el):
            return False
        if not members or not all(
            self.valid_name(m, f"the member of `{name}`", el) for m in members
        ):
            if not members:
                self.unsupported(f"enum `{name}` has no members", el)
            return False
        if name in ir.BUILTIN_TYPES:
            self.unsupported(f"`{name}` is a built-in type and cannot be an enum", el)
            return False
        known = self.enums.get(name)
        if known is None:
            self.enums[name] = (members, self.origin(el))
        elif known[0] != members:
            self.unsupported(
                f"enum `{name}` is listed with different members here ({', '.join(members)}) "
                f"than before ({', '.join(known[0])})",
                el,
            )
            return False
        return True

    def check_depth(self, root: etree._Element) -> bool:
        stack: list[tuple[etree._Element, int]] = [(root, 1)]
        while stack:
            el, depth = stack.pop()
            if depth > MAX_DEPTH:
                self.error(
                    E_NESTING,
                    f"the XML is nested deeper than {MAX_DEPTH} levels",
                    el,
                    hint="split the tree into subtrees",
                )
                return False
            stack.extend((child, depth + 1) for child in el)
        return True

    # ---- scanning
    def node_id(self, el: etree._Element) -> tuple[str | None, str | None]:
        """The node type an element names (compact or explicit form) and the explicit leaf kind."""
        cached = self._ids.get(el)
        if cached is not None:
            return cached
        tag = el.tag
        result: tuple[str | None, str | None]
        if not isinstance(tag, str) or tag.startswith("{"):
            self.structure(f"unexpected element {tag!r}", el)
            result = (None, None)
        elif tag in _EXPLICIT_TAGS:
            node = el.get("ID")
            if node is None:
                self.structure(f"<{tag}> needs an ID attribute", el)
                result = (None, None)
            else:
                result = (node, _EXPLICIT_TAGS[tag])
        else:
            if tag != "SubTree" and el.get("ID") is not None:
                self.structure(
                    f"the attribute ID is not allowed in <{tag}>",
                    el,
                    hint=f'write <{tag} …/> or <Action ID="{tag}" …/>',
                )
            result = (tag, None)
        self._ids[el] = result
        return result

    def scan(self, tree: _Tree) -> None:
        """Find the leaves, subtree calls and SetBlackboard nodes of a tree; report unknown nodes."""
        assert tree.child is not None
        stack: list[tuple[etree._Element, bool]] = [(tree.child, False)]
        while stack:
            el, in_cond = stack.pop()
            node, explicit = self.node_id(el)
            if node is None:
                continue
            children = [c for c in el if isinstance(c.tag, str)]
            for name in el.attrib:
                if name in _SCRIPT_ATTRIBUTES:
                    self.unsupported(
                        f"the script attribute `{name}` on <{el.tag}> cannot be expressed",
                        el,
                        hint="pre- and post-condition scripts have no skill-language form",
                    )
            if node in NODE_PORTS:
                if node in _LEAF_NODES and children:
                    self.structure(f"<{node}> cannot have children", el)
                    continue
                if node == "SetBlackboard":
                    tree.sets.append(el)
                if node in ("IfThenElse", "WhileDoElse"):
                    flags = [i == 0 for i in range(len(children))]
                elif node in ("Inverter", "Sequence", "Fallback"):
                    flags = [in_cond] * len(children)
                else:
                    flags = [False] * len(children)
                stack.extend(reversed(list(zip(children, flags, strict=True))))
            elif node in self.leaves and children:
                self.structure(f"the leaf `{node}` cannot have children", el)
            elif node == "SubTree":
                if children:
                    self.structure("<SubTree> cannot have children", el)
                target = el.get("ID")
                if target is None:
                    self.structure("<SubTree> needs an ID", el)
                elif target not in self.trees:
                    self.structure(
                        f"there is no tree `{target}` in this file",
                        el,
                        hint="the importer reads one file; merge the tree into it",
                    )
                else:
                    tree.calls.append((el, target))
            elif node in BTCPP_BUILTIN_IDS or node in self.custom_nodes or children:
                kind = "standard node" if node in BTCPP_BUILTIN_IDS else "custom node"
                self.unsupported(
                    f"the {kind} `{node}` cannot be expressed in the skill language",
                    el,
                    hint=_unsupported_hint(node),
                )
                stack.extend(reversed([(c, False) for c in children]))
            elif node in self.trees:
                self.structure(f'`{node}` is a tree: call it with <SubTree ID="{node}"/>', el)
            else:
                tree.leaf_elements.append(el)
                if node not in self.leaves:
                    self._uses.setdefault(node, []).append(_LeafUse(el, in_cond, explicit))

    # ---- inference of undeclared leaves
    def infer_leaves(self) -> None:
        for name, uses in self._uses.items():
            first = uses[0].element
            if not self.valid_name(name, "the leaf ID", first, callable_=True):
                self.leaves[name] = _Leaf(
                    name, "action", [], None, False, self.origin(first), bad=True
                )
                continue
            explicit = {u.explicit for u in uses if u.explicit is not None}
            if "action" in explicit:
                kind: ir.LeafKind = "action"
                why = "it is written <Action ID=…>"
            elif "condition" in explicit:
                kind, why = "condition", "it is written <Condition ID=…>"
            elif all(u.in_condition for u in uses):
                kind, why = "condition", "it is only used where a condition is required"
            elif any(u.in_condition for u in uses):
                # A condition may stand as a statement (``check``); an action can never be tested.
                kind, why = "condition", "it is used where a condition is required"
            else:
                kind, why = "action", "it is used as a statement"
            ports, ok = self.infer_ports(name, uses)
            leaf = _Leaf(name, kind, ports, None, False, self.origin(first), bad=not ok)
            self.leaves[name] = leaf
            if ok:
                self._inferred.append((leaf, why))

    def warn_inferred(self) -> None:
        """One warning per inferred leaf, once its ports have their types."""
        for leaf, why in self._inferred:
            article = "an" if leaf.kind == "action" else "a"
            self.sink.add(
                W_INFERRED_LEAF,
                f"`{leaf.name}` is not declared in <TreeNodesModel>; inferred "
                f"`{_leaf_signature(leaf)}` from its uses ({article} {leaf.kind}: {why})",
                leaf.origin,
                hint="declare it in <TreeNodesModel> to give its ports their real types",
            )

    def infer_ports(self, name: str, uses: list[_LeafUse]) -> tuple[list[_Port], bool]:
        names: list[str] = []
        for use in uses:
            for attr in _port_attributes(use.element):
                if attr not in names:
                    names.append(attr)
        ok = True
        ports: list[_Port] = []
        for port in names:
            if not self.valid_name(port, "the port name", uses[0].element):
                ok = False
                continue
            texts: list[str] = []
            for use in uses:
                text = use.element.get(port)
                if text is None:
                    self.unsupported(
                        f"`{name}` is used without its port `{port}` here, and with it elsewhere",
                        use.element,
                        hint="declare the leaf in <TreeNodesModel> with a default for the port",
                    )
                    ok = False
                else:
                    texts.append(text)
            key_types = [
                self.explicit_key_type(use.element, text)
                for use in uses
                if (text := use.element.get(port)) is not None and _is_reference(text)
            ]
            open_port = all(_is_reference(t) for t in texts) and not any(key_types)
            port_type = None if open_port else _provided_type(texts, key_types)
            ports.append(_Port(port, port_type, None, self.origin(uses[0].element)))
        return ports, ok

    def close_open_ports(self) -> bool:
        """Type the inferred ports that are only passed ``{key}``: by the types of those keys.

        When the keys passed to one port have types no single type accepts, the port
        becomes String and True is returned: the parameters must then be inferred again.
        """
        decided: list[tuple[_Port, str]] = []
        forced = False
        for name, uses in self._uses.items():
            leaf = self.leaves.get(name)
            if leaf is None or leaf.declared:
                continue
            for port in leaf.ports:
                if port.type is not None:
                    continue
                key_types: set[str] = set()
                for use in uses:
                    text = use.element.get(port.name)
                    tree = self.tree_of(use.element)
                    key = _reference_key(text, port.name) if text is not None else None
                    if tree is not None and key is not None and (key_type := tree.key_type(key)):
                        key_types.add(key_type)
                if len(key_types) > 1 and not (
                    key_types <= {"Object", "Location"} or key_types <= {"Int", "Float"}
                ):
                    port.type = "String"
                    forced = True
                else:
                    decided.append((port, _provided_type([], list(key_types))))
        if not forced:
            for port, port_type in decided:
                port.type = port_type
        return forced

    def explicit_key_type(self, el: etree._Element, text: str) -> str | None:
        """The declared type of the parameter ``{key}`` names in the tree holding ``el``, if declared."""
        key = _reference_key(text)
        tree = self.tree_of(el)
        if key is None or tree is None or tree.model is None:
            return None
        for port in tree.model:
            if port.name == key:
                return port.type
        return None

    def tree_of(self, el: etree._Element) -> _Tree | None:
        """The tree an element belongs to."""
        if not self._tree_by_element:
            self._tree_by_element = {tree.element: tree for tree in self.trees.values()}
        node: etree._Element | None = el
        while node is not None and node.tag != "BehaviorTree":
            node = node.getparent()
        return self._tree_by_element.get(node) if node is not None else None

    # ---- parameters of trees
    def tree_order(self) -> list[str] | None:
        """Trees callees first; None after reporting a cycle (BT.CPP rejects recursive trees)."""
        order: list[str] = []
        state: dict[str, int] = {}
        for start in self.trees:
            if start in state:
                continue
            stack: list[tuple[str, Iterator[tuple[etree._Element, str]]]] = [
                (start, iter(self.trees[start].calls))
            ]
            state[start] = 1
            while stack:
                name, it = stack[-1]
                step = next(it, None)
                if step is None:
                    stack.pop()
                    state[name] = 2
                    order.append(name)
                    continue
                el, target = step
                if state.get(target) == 1:
                    path = [n for n, _ in stack]
                    cycle = [*path[path.index(target) :], target]
                    self.structure(
                        f"trees call each other in a cycle: {' → '.join(cycle)}",
                        el,
                        hint="behavior trees cannot recurse",
                    )
                    return None
                if target not in state:
                    state[target] = 1
                    stack.append((target, iter(self.trees[target].calls)))
        return order

    def slot_type(self, el: etree._Element, port: str) -> str | None:
        """The type of the port ``port`` of the leaf or subtree call ``el`` (None if unknown)."""
        node, _ = self.node_id(el)
        if node == "SubTree":
            callee = self.trees.get(el.get("ID", ""))
            ports = callee.params if callee is not None else []
        elif node is not None and node in self.leaves:
            ports = self.leaves[node].ports
        else:
            return None
        for p in ports:
            if p.name == port:
                return p.type
        return None

    def references(self, tree: _Tree) -> Iterator[tuple[etree._Element, str, str]]:
        """(element, port, key) for every ``{key}`` a leaf or subtree call of the tree passes."""
        elements = sorted(
            [*tree.leaf_elements, *(el for el, _ in tree.calls), *tree.sets],
            key=_document_position(tree),
        )
        for el in elements:
            for port, text in _port_items(el):
                if port == "output_key" and el in tree.sets:
                    continue
                if _is_reference(text):
                    key = _reference_key(text, port)
                    if key is not None:
                        yield el, port, key

    def infer_params(self, tree: _Tree) -> None:
        """Set a tree's parameters (model or inferred) and the types of its SetBlackboard keys."""
        for el in tree.sets:
            key = el.get("output_key")
            if key is not None and not _is_reference(key) and _IDENT.match(key):
                tree.set_keys.setdefault(key, "String")
        required: dict[str, list[str]] = {}
        for el, port, key in self.references(tree):
            slot = self.slot_type(el, port)
            required.setdefault(key, [])
            if slot is not None:
                required[key].append(slot)
        if not self._callers:
            for caller in self.trees.values():
                for el, target in caller.calls:
                    self._callers.setdefault(target, []).append(el)
            self._callers.setdefault("", [])
        callers = self._callers.get(tree.id, [])
        if tree.model is not None:
            names = [p.name for p in tree.model]
            params = [_Port(p.name, p.type, p.default, p.origin) for p in tree.model]
        else:
            names = [k for k in required if k not in tree.set_keys]
            for el in callers:
                for port, _text in _port_items(el):
                    if port not in names and _IDENT.match(port):
                        names.append(port)
            params = [_Port(n, None, None, tree.origin) for n in names]
        for param in params:
            if param.type is not None:
                continue
            need = required.get(param.name, [])
            if need:
                param.type = _required_type(need)
            else:
                texts = [t for el in callers if (t := el.get(param.name)) is not None]
                key_types = [
                    self.explicit_key_type(el, t)
                    for el in callers
                    if (t := el.get(param.name)) is not None and _is_reference(t)
                ]
                param.type = _provided_type(texts, key_types)
        tree.params = params
        for key in tree.set_keys:
            if key in names:
                tree.set_keys[key] = next(p.type or "String" for p in params if p.name == key)
            elif required.get(key):
                tree.set_keys[key] = _required_type(required[key])
            else:
                texts = [
                    v
                    for el in tree.sets
                    if el.get("output_key") == key and (v := el.get("value")) is not None
                ]
                tree.set_keys[key] = _provided_type([t for t in texts if not _is_reference(t)], [])
        tree.locals = frozenset({p.name for p in params} | set(tree.set_keys))

    # ---- conversion of trees
    def convert_tree(self, tree: _Tree) -> ir.Primitive | ir.Skill | None:
        if tree.child is None:
            return None
        params = self.params(tree.params, tree, f"tree `{tree.id}`")
        is_task = tree.id == self.main
        if not is_task and not tree.set_keys:
            shape = self.primitive_shape(tree.child)
            if shape is not None:
                requires_el, skip_el, do_el = shape
                requires = self.cond(requires_el, tree) if requires_el is not None else None
                skip = self.cond(skip_el, tree) if skip_el is not None else None
                do = self.call(do_el, tree)
                return ir.Primitive(
                    tree.id, params, requires, skip, do, tree.description, origin=tree.origin
                )
        body = self.body(tree.child, tree)
        return ir.Skill(tree.id, params, body, tree.description, is_task, origin=tree.origin)

    def params(self, ports: list[_Port], tree: _Tree | None, owner: str) -> tuple[ir.Param, ...]:
        out: list[ir.Param] = []
        for port in ports:
            type_name = port.type or "String"
            default = None
            if port.default is not None:
                default = self.literal_value(
                    port.default, type_name, None, port.name, owner, port.origin
                )
            out.append(
                ir.Param(
                    port.name,
                    ir.TypeRef(type_name, origin=port.origin),
                    default,
                    origin=port.origin,
                )
            )
        return tuple(out)

    def primitive_shape(
        self, el: etree._Element
    ) -> tuple[etree._Element | None, etree._Element | None, etree._Element] | None:
        """(requires, skip when, do) when a tree root is exactly NL2BT's primitive shape, else None."""
        if self.is_action_leaf(el):
            return None, None, el
        node, _ = self.node_id(el)
        children = _element_children(el)
        if node not in ("Sequence", "Fallback") or len(children) != 2 or _port_attributes(el):
            return None
        first, second = children
        if not self.is_cond(first):
            return None
        if node == "Fallback":
            return (None, first, second) if self.is_action_leaf(second) else None
        if self.is_action_leaf(second):
            return first, None, second
        inner = self.primitive_shape(second)
        if inner is not None and inner[0] is None and inner[1] is not None:
            return first, inner[1], inner[2]
        return None

    def is_action_leaf(self, el: etree._Element) -> bool:
        node, _ = self.node_id(el)
        leaf = self.leaves.get(node or "")
        return leaf is not None and leaf.kind == "action" and not _element_children(el)

    def is_cond(self, el: etree._Element) -> bool:
        """Whether an element is a condition expression (no diagnostics)."""
        cached = self._cond_cache.get(el)
        if cached is not None:
            return cached
        node, _ = self.node_id(el)
        children = _element_children(el)
        result = False
        if node in self.leaves:
            result = self.leaves[node].kind == "condition" and not children
        elif _port_attributes(el) or node is None:
            result = False
        elif node == "Inverter":
            result = len(children) == 1 and self.is_cond(children[0])
        elif node in ("Sequence", "Fallback"):
            result = len(children) >= 2 and all(self.is_cond(c) for c in children)
        elif node in ("AlwaysSuccess", "AlwaysFailure"):
            result = not children
        self._cond_cache[el] = result
        return result

    def is_cond_statement(self, el: etree._Element) -> bool:
        """A condition expression that tests at least one leaf (constants alone stay statements)."""
        return self.is_cond(el) and any(
            self.node_id(d)[0] in self.leaves for d in el.iter() if isinstance(d.tag, str)
        )

    def body(self, el: etree._Element, tree: _Tree) -> ir.Body:
        """The statement list an element lowers from (``lower_body``'s inverse)."""
        node, _ = self.node_id(el)
        children = _element_children(el)
        if node == "Sequence" and len(children) >= 2 and not self.is_cond_statement(el):
            self.check_ports(el, node)
            return self.stmts(children, tree)
        stmt = self.stmt(el, tree)
        return (stmt,) if stmt is not None else ()

    def stmts(self, elements: Iterable[etree._Element], tree: _Tree) -> ir.Body:
        out = []
        for child in elements:
            stmt = self.stmt(child, tree)
            if stmt is not None:
                out.append(stmt)
        return tuple(out)

    def check_ports(self, el: etree._Element, node: str) -> None:
        allowed = NODE_PORTS.get(node, frozenset())
        for name in _port_attributes(el):
            if name not in allowed:
                ports = ", ".join(sorted(allowed)) or "none"
                self.structure(f"<{node}> has no port `{name}` (its ports: {ports})", el)

    def stmt(self, el: etree._Element, tree: _Tree) -> ir.Stmt | None:
        """One statement (None after reporting why the element is not one)."""
        node, _ = self.node_id(el)
        if node is None:
            return None
        origin = self.origin(el)
        children = _element_children(el)
        if node in self.leaves:
            call = self.call(el, tree)
            if call is None:
                return None
            return ir.Check(call, origin=origin) if self.leaves[node].kind == "condition" else call
        if node == "SubTree":
            return self.call(el, tree)
        if node not in NODE_PORTS:
            return None  # reported by the scan
        self.check_ports(el, node)
        if node in ("Sequence", "Fallback") and self.is_cond_statement(el):
            cond = self.cond(el, tree)
            return ir.Check(cond, origin=origin) if cond is not None else None
        if node == "Fallback":
            until = self.until(el, tree)
            if until is not None:
                return until
        if node in CHILD_LIST_NODES or node == "Parallel":
            if not children:
                self.structure(f"<{node}> needs at least one child", el)
                return None
            body = self.stmts(children, tree)
            if node == "Parallel":
                success = self.count(el, "success_count", required=False)
                failure = self.count(el, "failure_count", required=False)
                return ir.Parallel(body, success, failure, origin=origin)
            cls = CHILD_LIST_NODES[node]
            return cls(body, origin=origin)  # type: ignore[no-any-return]
        if node in ("IfThenElse", "WhileDoElse"):
            return self.branching(el, node, children, tree)
        if node in DECORATOR_NODES or node in COUNTED_NODES:
            if len(children) != 1:
                self.structure(f"<{node}> must have exactly one child, not {len(children)}", el)
                return None
            child = children[0]
            if node == "Inverter" and self.is_cond_statement(child):
                cond = self.cond(child, tree)
                return (
                    ir.Check(ir.Not(cond, origin=origin), origin=origin)
                    if cond is not None
                    else None
                )
            body = self.body(child, tree)
            if node in COUNTED_NODES:
                cls, port = COUNTED_NODES[node]
                value = self.count(el, port, required=True)
                if value is None:
                    return None
                return cls(value, body, origin=origin)  # type: ignore[no-any-return]
            return DECORATOR_NODES[node](body, origin=origin)  # type: ignore[no-any-return]
        if node == "SetBlackboard":
            return self.set_stmt(el, tree)
        if node == "AlwaysSuccess":
            return ir.Succeed(origin=origin)
        return ir.Fail(origin=origin)

    def branching(
        self, el: etree._Element, node: str, children: list[etree._Element], tree: _Tree
    ) -> ir.Stmt | None:
        if len(children) not in (2, 3):
            self.structure(f"<{node}> needs 2 or 3 children, not {len(children)}", el)
            return None
        cond = self.cond(children[0], tree, where=f"the first child of <{node}>")
        then = self.body(children[1], tree)
        orelse = self.body(children[2], tree) if len(children) == 3 else None
        if cond is None:
            return None
        if node == "IfThenElse":
            return ir.If(cond, then, orelse, origin=self.origin(el))
        return ir.While(cond, then, orelse, origin=self.origin(el))

    def until(self, el: etree._Element, tree: _Tree) -> ir.Until | None:
        """``Fallback[c, RetryUntilSuccessful(N)[Sequence[B…, c]]]`` → ``until c max N { B }``."""
        children = _element_children(el)
        if len(children) != 2 or not self.is_cond(children[0]):
            return None
        retry = children[1]
        if self.node_id(retry)[0] != "RetryUntilSuccessful" or set(_port_attributes(retry)) != {
            "num_attempts"
        }:
            return None
        attempts = retry.get("num_attempts", "").strip()
        if not _INT.match(attempts) or not (int(attempts) == -1 or int(attempts) >= 1):
            return None
        inner = _element_children(retry)
        if len(inner) != 1 or self.node_id(inner[0])[0] != "Sequence" or _port_attributes(inner[0]):
            return None
        steps = _element_children(inner[0])
        if len(steps) < 2 or not _same_xml(steps[-1], children[0]):
            return None
        cond = self.cond(children[0], tree)
        body = self.stmts(steps[:-1], tree)
        if cond is None:
            return None
        n = int(attempts)
        return ir.Until(cond, body, None if n == -1 else n, origin=self.origin(el))

    def cond(self, el: etree._Element, tree: _Tree, where: str = "") -> ir.Cond | None:
        """A condition expression (None after reporting why the element is not one)."""
        node, _ = self.node_id(el)
        if node is None:
            return None
        origin = self.origin(el)
        if not self.is_cond(el):
            if where and (node in self.leaves or node in NODE_PORTS or node == "SubTree"):
                self.unsupported(
                    f"{where} is <{el.tag}>, which is not a condition",
                    el,
                    hint=_condition_hint(node, self.leaves),
                )
            return None
        children = _element_children(el)
        if node in self.leaves:
            return self.call(el, tree)
        if node == "Inverter":
            operand = self.cond(children[0], tree)
            return ir.Not(operand, origin=origin) if operand is not None else None
        if node in ("Sequence", "Fallback"):
            operands = [self.cond(c, tree) for c in children]
            if any(op is None for op in operands):
                return None
            ops = tuple(op for op in operands if op is not None)
            return ir.And(ops, origin=origin) if node == "Sequence" else ir.Or(ops, origin=origin)
        return ir.Const(node == "AlwaysSuccess", origin=origin)

    def count(self, el: etree._Element, port: str, *, required: bool) -> int | None:
        text = el.get(port)
        if text is None:
            if required:
                self.structure(f"<{self.node_id(el)[0]}> needs the port `{port}`", el)
            return None
        text = text.strip()
        if _is_reference(text):
            self.unsupported(
                f"`{port}` of <{el.tag}> reads the blackboard (`{text}`)",
                el,
                hint="counts and durations are literal numbers in the skill language",
            )
            return None
        if not _INT.match(text):
            self.structure(f"`{port}` of <{el.tag}> is `{text}`, not an integer", el)
            return None
        return int(text)

    def set_stmt(self, el: etree._Element, tree: _Tree) -> ir.Set | None:
        key = el.get("output_key")
        text = el.get("value")
        if key is None or text is None:
            self.structure("<SetBlackboard> needs `output_key` and `value`", el)
            return None
        if _is_reference(key):
            self.unsupported(
                f"output_key `{key}` is a blackboard reference; `set` takes a key name",
                el,
                hint=f'write output_key="{key.strip("{} ")}"',
            )
            return None
        if not self.valid_name(key, "the blackboard key", el):
            return None
        value = self.value(text, tree.set_keys.get(key, "String"), el, "value", tree)
        if value is None:
            return None
        return ir.Set(key, value, origin=self.origin(el))

    # ---- calls and values
    def call(self, el: etree._Element, tree: _Tree) -> ir.Call | None:
        """A leaf call or a subtree call, arguments in parameter order, defaults left out."""
        node, _ = self.node_id(el)
        if node == "SubTree":
            target = el.get("ID")
            callee = self.trees.get(target or "")
            if callee is None:
                return None  # reported by the scan
            name, ports, what = callee.id, callee.params, f"tree `{callee.id}`"
            if (auto := el.get("_autoremap")) is not None and _BT_BOOLS.get(
                auto.strip(), auto.strip() == "1"
            ):
                self.unsupported(
                    f"`_autoremap` on the call of `{name}` cannot be expressed",
                    el,
                    hint="remap every port explicitly: the skill language passes every argument",
                )
                return None
            missing_code = E_XML_STRUCTURE if callee.model is not None else E_XML_UNSUPPORTED
        else:
            leaf = self.leaves.get(node or "")
            if leaf is None or leaf.bad:
                return None
            name, ports, what = leaf.name, leaf.ports, f"leaf `{leaf.name}`"
            missing_code = E_XML_UNSUPPORTED
        given = dict(_port_items(el))
        known = {p.name for p in ports}
        ok = True
        for attr in given:
            if attr not in known:
                self.structure(
                    f"{what} has no port `{attr}`",
                    el,
                    hint=f"its ports are {', '.join(sorted(known))}"
                    if known
                    else f"{what} has no ports",
                )
                ok = False
        values: list[ir.Value | None] = []
        for port in ports:
            text = given.get(port.name)
            if text is None:
                if port.default is None:
                    self.error(
                        missing_code,
                        f"the call of {what} does not set its port `{port.name}`, which has no default",
                        el,
                        hint=f'add {port.name}="…"',
                    )
                    ok = False
                values.append(None)
                continue
            value = self.value(text, port.type or "String", el, port.name, tree)
            if value is None:
                ok = False
            elif port.default is not None:
                default = self.literal_value(
                    port.default,
                    port.type or "String",
                    None,
                    port.name,
                    what,
                    port.origin,
                    report=False,
                )
                if default is not None and default == value:
                    value = None  # the default: leave it out, the back end fills it in again
            values.append(value)
        if not ok:
            return None
        while values and values[-1] is None:
            values.pop()
        args: list[ir.Arg] = []
        keywords = False
        for port, value in zip(ports, values, strict=False):
            if value is None:
                keywords = True
                continue
            args.append(ir.Arg(value, port.name if keywords else None, origin=value.origin))
        return ir.Call(name, tuple(args), origin=self.origin(el))

    def value(
        self, text: str, type_name: str, el: etree._Element, port: str, tree: _Tree
    ) -> ir.Value | None:
        """A port value: ``{key}`` → the local ``key``; anything else a literal of the port's type."""
        origin = self.origin(el)
        if _is_reference(text):
            inner = text.strip()[1:-1].strip()
            if inner.startswith("@"):
                self.unsupported(
                    f"`{text}` reads the root blackboard, which the skill language cannot express",
                    el,
                    hint="pass the value down as a parameter",
                )
                return None
            key = _reference_key(text, port)
            if key is None or not self.valid_name(key, "the blackboard key", el):
                return None
            if key not in tree.locals:
                self.unsupported(
                    f"`{text}` in tree `{tree.id}` is neither one of its ports nor set in it",
                    el,
                    hint=f'add <input_port name="{key}"/> to the <SubTree ID="{tree.id}"> model entry',
                )
                return None
            return ir.Name(key, origin=origin)
        return self.literal_value(text, type_name, tree, port, f"<{el.tag}>", origin, el=el)

    def literal_value(
        self,
        text: str,
        type_name: str,
        tree: _Tree | None,
        port: str,
        owner: str,
        origin: ir.Origin,
        *,
        el: etree._Element | None = None,
        report: bool = True,
    ) -> ir.Value | None:
        """A literal port text as a value of ``type_name`` (bare names for symbols and enum members)."""

        def bad(message: str, code: Code = E_XML_STRUCTURE, hint: str | None = None) -> None:
            if report:
                self.sink.add(code, message, origin if el is None else self.origin(el), hint=hint)

        if type_name in ("Object", "Location") or type_name in self.enums:
            name = text.strip()
            if not _IDENT.match(name) or name in RESERVED_VALUE_NAMES:
                what = (
                    "a world symbol"
                    if type_name in ("Object", "Location")
                    else f"a member of `{type_name}`"
                )
                bad(
                    f"`{port}` of {owner} is `{text}`, which cannot be {what}",
                    E_XML_UNSUPPORTED,
                    hint="symbols and enum members are identifiers: letters, digits and `_`",
                )
                return None
            if tree is not None and name in tree.locals:
                bad(
                    f"`{port}` of {owner} is the symbol `{name}`, but `{name}` is also a port of tree `{tree.id}`",
                    E_XML_UNSUPPORTED,
                    hint="in the skill language the bare name would mean the port; rename one of them",
                )
                return None
            if report and type_name in ("Object", "Location"):
                self.add_symbol(name, "object" if type_name == "Object" else "location", origin)
            return ir.Name(name, origin=origin)
        if type_name == "Bool":
            stripped = text.strip()
            if stripped in _BT_BOOLS or stripped in ("1", "0"):
                return ir.Literal(_BT_BOOLS.get(stripped, stripped == "1"), origin=origin)
            bad(f"`{port}` of {owner} is `{text}`, not a bool")
            return None
        if type_name == "Int":
            if _INT.match(text.strip()):
                return ir.Literal(int(text.strip()), origin=origin)
            bad(f"`{port}` of {owner} is `{text}`, not an integer")
            return None
        if type_name == "Float":
            stripped = text.strip()
            if _INT.match(stripped):
                return ir.Literal(int(stripped), origin=origin)
            try:
                number = float(stripped)
            except ValueError:
                bad(f"`{port}` of {owner} is `{text}`, not a number")
                return None
            if not math.isfinite(number) or stripped.lower().startswith(
                ("nan", "inf", "+inf", "-inf", "+nan", "-nan")
            ):
                bad(
                    f"`{port}` of {owner} is `{text}`, which the skill language cannot write",
                    E_XML_UNSUPPORTED,
                )
                return None
            return ir.Literal(number, origin=origin)
        return ir.Literal(text, origin=origin)

    def add_symbol(self, name: str, kind: ir.SymbolKind, origin: ir.Origin) -> None:
        known = self.symbols.get(name)
        if known is None:
            self.symbols[name] = (kind, origin)
        elif kind == "object" and known[0] == "location":
            self.symbols[name] = (
                "object",
                known[1],
            )  # an object may stand where a location is expected

    # ---- declarations
    def leaf_decl(self, leaf: _Leaf) -> ir.LeafDecl | None:
        if leaf.bad:
            return None
        params = self.params(leaf.ports, None, f"leaf `{leaf.name}`")
        return ir.LeafDecl(leaf.kind, leaf.name, params, leaf.description, origin=leaf.origin)

    def check_name_clashes(self) -> None:
        """World symbols and enums share the top-level namespace with leaves and trees."""
        callables = {**{n: "a leaf" for n in self.leaves}, **{n: "a tree" for n in self.trees}}
        for name, (_, origin) in self.symbols.items():
            other = callables.get(name) or ("an enum" if name in self.enums else None)
            if other is not None:
                self.sink.add(
                    E_XML_UNSUPPORTED,
                    f"`{name}` is used as a world symbol and is also {other}",
                    origin,
                    hint="the skill language has one namespace for these; rename one of them in the XML",
                )
        for name, (_, origin) in self.enums.items():
            if name in callables:
                self.sink.add(
                    E_XML_UNSUPPORTED,
                    f"`{name}` names an enum and is also {callables[name]}",
                    origin,
                    hint="rename one of them in the XML",
                )


# --------------------------------------------------------------------------- helpers


def _cpp_type(cpp: str) -> str:
    """The language type of a BT.CPP port type string (unknown C++ types are read as String)."""
    text = " ".join(cpp.split())
    if text == "bool":
        return "Bool"
    if _CPP_INT.match(text.removeprefix("std::")):
        return "Int"
    if text in _CPP_FLOAT:
        return "Float"
    return "String"


def _compatible(language: str, cpp: str) -> bool:
    """Whether a port text naming a language type agrees with its ``type=`` attribute."""
    expected = {"Bool": "Bool", "Int": "Int", "Float": "Float"}.get(language, "String")
    return expected == cpp


def _element_children(el: etree._Element) -> list[etree._Element]:
    return [c for c in el if isinstance(c.tag, str)]


def _port_attributes(el: etree._Element) -> list[str]:
    """The attributes of a node that are ports (not ``name``, ``ID`` or ``_…`` metadata)."""
    return [name for name, _ in _port_items(el)]


def _port_items(el: etree._Element) -> list[tuple[str, str]]:
    out = []
    for raw_name, raw_value in el.attrib.items():
        name, value = str(raw_name), str(raw_value)
        if name in ("name", "ID") or name.startswith("_"):
            continue
        out.append((name, value))
    return out


def _is_reference(text: str) -> bool:
    stripped = text.strip()
    return len(stripped) >= 2 and stripped.startswith("{") and stripped.endswith("}")


def _reference_key(text: str, port: str | None = None) -> str | None:
    """The key ``{key}`` names (``{=}``: the port's own name); None for ``{@key}``."""
    inner = text.strip()[1:-1].strip()
    if inner == "=":
        return port
    if inner.startswith("@"):
        return None
    return inner


def _literal_types(text: str) -> set[str]:
    """Types a literal text can have without changing a character of it."""
    types = {"String"}
    if text in ("true", "false"):
        types.add("Bool")
    if _INT.match(text) and str(int(text)) == text:
        types |= {"Int", "Float"}
    else:
        try:
            number = float(text)
        except ValueError:
            number = math.nan
        if math.isfinite(number) and repr(number) == text:
            types.add("Float")
    if _IDENT.match(text) and text not in RESERVED_VALUE_NAMES:
        types |= {"Object", "Location", "Symbol"}
    return types


def _provided_type(texts: list[str], key_types: list[str | None]) -> str:
    """The type a port needs to accept every value given to it (conservatively String)."""
    literals = [t for t in texts if not _is_reference(t)]
    keys = {k for k in key_types if k is not None}
    if keys:
        if len(keys) == 1:
            wanted = next(iter(keys))
        elif keys <= {"Object", "Location"}:
            wanted = "Location"
        elif keys <= {"Int", "Float"}:
            wanted = "Float"
        else:
            return "String"
        if all(
            wanted in _literal_types(t)
            or (wanted not in ir.BUILTIN_TYPES and "Symbol" in _literal_types(t))
            for t in literals
        ):
            return wanted
        return "String"
    if not literals:
        return "String"
    for candidate in ("Bool", "Int", "Float"):
        if all(candidate in _literal_types(t) for t in literals):
            return candidate
    return "String"


def _required_type(types: list[str]) -> str:
    """The most general type accepted by every port a parameter is passed to."""
    distinct = list(dict.fromkeys(types))
    if len(distinct) == 1:
        return distinct[0]
    as_set = set(distinct)
    if as_set <= {"Object", "Location"}:
        return "Object"
    if as_set <= {"Int", "Float"}:
        return "Int"
    return distinct[0]  # no type fits every use; the checker reports the conflict


def _same_xml(a: etree._Element, b: etree._Element) -> bool:
    """Structural equality of two elements, ignoring ``name=`` and attribute order."""
    stack = [(a, b)]
    while stack:
        x, y = stack.pop()
        if x.tag != y.tag:
            return False
        ax = {k: v for k, v in x.attrib.items() if k != "name"}
        ay = {k: v for k, v in y.attrib.items() if k != "name"}
        if ax != ay:
            return False
        cx, cy = _element_children(x), _element_children(y)
        if len(cx) != len(cy):
            return False
        stack.extend(zip(cx, cy, strict=True))
    return True


def _document_position(tree: _Tree) -> Callable[[etree._Element], int]:
    """A sort key putting a tree's elements in document order."""
    order = {el: index for index, el in enumerate(tree.element.iter())}

    def key(el: etree._Element) -> int:
        return order.get(el, 0)

    return key


def _leaf_signature(leaf: _Leaf) -> str:
    params = ", ".join(f"{p.name}: {p.type or 'String'}" for p in leaf.ports)
    return f"{leaf.kind} {leaf.name}({params})"


_HINTS = {
    "Script": "scripts have no skill-language form; replace it with a leaf",
    "ScriptCondition": "scripts have no skill-language form; replace it with a condition leaf",
    "Precondition": "use `if cond { … }` with a condition leaf",
    "Delay": "wrap the delay in a leaf, or use `timeout(ms)` if a limit is meant",
    "Sleep": "declare a `sleep(msec: Int)` action leaf instead",
    "TryCatch": "use `fallback { sequence { … } … }` to handle failure",
    "AsyncSequence": "use `sequence { … }` (it only differs in when it yields)",
    "AsyncFallback": "use `fallback { … }` (it only differs in when it yields)",
    "ParallelAll": "use `parallel(success=-1, failure=N) { … }` where it has the same meaning",
    "RunOnce": "the skill language has no run-once decorator",
    "UnsetBlackboard": "the skill language cannot unset a variable",
}


def _unsupported_hint(node: str) -> str:
    if node in _HINTS:
        return _HINTS[node]
    if node.startswith("Switch"):
        return "use `if … else if … else` with condition leaves"
    if node.startswith("Loop"):
        return "loops over queues have no skill-language form"
    return "the skill language expresses only the standard nodes listed in DESIGN.md"


def _condition_hint(node: str, leaves: dict[str, _Leaf]) -> str:
    leaf = leaves.get(node)
    if leaf is not None and leaf.kind == "action":
        return f"`{node}` is an action; a condition must be a condition leaf, Inverter, Sequence or Fallback of them"
    if node == "SubTree":
        return "a subtree cannot be tested; only condition leaves can"
    return (
        "a condition is a condition leaf, or an Inverter, Sequence or Fallback of condition leaves"
    )
