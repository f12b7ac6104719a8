"""Load BehaviorTree.CPP v4 XML: parse safely, check every load rule, build the tree.

Two steps, so that a world can be chosen from what the file declares:

1. :func:`parse_file` / :func:`parse_string` read the XML with a parser that
   resolves no entities, loads no DTD and touches no network, and return a
   :class:`Document` (trees, ``<TreeNodesModel>``, main tree attribute).
2. :func:`build_tree` checks every tree of the document against the node
   library and the world's leaves, collecting *all* problems into one
   :class:`~skillc.runtime.errors.LoadError`, then instantiates the main tree.

:func:`load_tree` does both.  The load rules are BT.CPP 4.10's (see
``shared/BTCPP_V4.md``); where BT.CPP only fails at the first tick (Q5:
missing ``num_cycles``/``num_attempts``/``msec``, IfThenElse child counts,
Parallel thresholds above the child count) we fail at load.  We also reject
a literal of the wrong type for a typed leaf port and a leaf input port that
the model declares without a default and the tree leaves unset.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lxml import etree

from .blackboard import Blackboard, Entry
from .errors import LoadError, LoadMessage
from .nodes import BUILTINS, REQUIRED, UNSUPPORTED, BuildArgs, BuiltinSpec
from .nodes.base import Context, Node, Param
from .nodes.decorators import SubTree
from .nodes.leaves import (
    ActionLeaf,
    ConditionLeaf,
    InputPort,
    TracedActionLeaf,
    TracedConditionLeaf,
    WorldLeaf,
)
from .ports import (
    ANY_TYPE,
    COERCE,
    ConversionError,
    convert_literal,
    is_valid_port_name,
    kind_of,
    parse_port_value,
)
from .tree import Tree
from .worlds.base import LeafSpec, World, WorldError

LEAF_KINDS = ("Action", "Condition")
EXPLICIT_TAGS = ("Action", "Condition", "Decorator", "Control")
PRE_POST_CONDITIONS = ("_failureIf", "_successIf", "_skipIf", "_while",
                       "_onHalted", "_onFailure", "_onSuccess", "_post")
RESERVED = ("name", "ID", "_autoremap")
_TREE_ID_FORBIDDEN = re.compile(r"[\s<>&\"'/\\:*?|.\x00-\x1f]")
_INT_LITERAL = re.compile(r"-?[0-9]+\Z")
_DOUBLE_LITERAL = re.compile(r"-?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?\Z")
_DOCTYPE = re.compile(rb"<!\s*(DOCTYPE|ENTITY)", re.IGNORECASE)


# --------------------------------------------------------------------------- document


@dataclass(frozen=True, slots=True)
class PortModel:
    """A port declared in ``<TreeNodesModel>``."""

    name: str
    direction: str  # input, output, inout
    type: str | None
    default: str | None
    line: int


@dataclass(frozen=True, slots=True)
class NodeModel:
    """A node declared in ``<TreeNodesModel>``."""

    id: str
    kind: str  # Action, Condition, Decorator, Control, SubTree
    ports: dict[str, PortModel]
    line: int
    file: str


@dataclass(slots=True)
class TreeDef:
    """One ``<BehaviorTree>`` element."""

    id: str
    element: Any  # lxml element
    file: str


@dataclass(slots=True)
class Document:
    """A parsed tree file (with its includes)."""

    source: str
    trees: dict[str, TreeDef] = field(default_factory=dict)
    models: dict[str, NodeModel] = field(default_factory=dict)
    main_tree_to_execute: str | None = None
    errors: list[LoadMessage] = field(default_factory=list)

    def declared_leaves(self) -> dict[str, str]:
        """Leaf IDs declared in ``<TreeNodesModel>`` (builtins excluded) → ``Action``/``Condition``."""
        return {m.id: m.kind for m in self.models.values()
                if m.kind in LEAF_KINDS and m.id not in BUILTINS}

    def episode_tree(self) -> str | None:
        """``X_episode`` when the main tree X has one: a policy learned by `skillc learn`,
        whose whole episode that tree runs (X itself is one decision)."""
        main = self.main_tree_to_execute
        if main is not None and f"{main}_episode" in self.trees:
            return f"{main}_episode"
        return None

    def main_tree(self, main: str | None = None) -> str:
        """The ID of the tree to execute: ``main``, ``main_tree_to_execute`` or the only one."""
        errors: list[LoadMessage] = []
        choice = self._main_tree(main, errors)
        if errors or choice is None:
            raise LoadError(errors)
        return choice

    def _main_tree(self, main: str | None, errors: list[LoadMessage]) -> str | None:
        known = ", ".join(sorted(self.trees)) or "none"
        wanted = main or self.main_tree_to_execute
        if wanted:
            if wanted not in self.trees:
                where = "--main" if main else "main_tree_to_execute"
                errors.append(LoadMessage(1, f"{where}: no BehaviorTree with ID '{wanted}' "
                                             f"(trees: {known})", self.source))
                return None
            return wanted
        if len(self.trees) == 1:
            return next(iter(self.trees))
        if not self.trees:
            errors.append(LoadMessage(1, "the file holds no <BehaviorTree>", self.source))
        else:
            errors.append(LoadMessage(
                1, "[main_tree_to_execute] was not specified correctly: the file holds "
                   f"{len(self.trees)} trees ({known}); set main_tree_to_execute or choose one "
                   "with --main", self.source))
        return None


def _safe_parser() -> etree.XMLParser:
    return etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False,
        huge_tree=False, remove_comments=True, remove_pis=True,
    )


def _parse_root(data: bytes, source: str) -> Any:
    match = _DOCTYPE.search(data)
    if match:
        line = data[: match.start()].count(b"\n") + 1
        raise LoadError([LoadMessage(line, "DOCTYPE and entity declarations are not allowed "
                                           "in tree files", source)])
    try:
        root = etree.fromstring(data, _safe_parser())
    except etree.XMLSyntaxError as exc:
        line = exc.lineno or 1
        message = exc.msg or str(exc)
        message = re.sub(r", line \d+, column \d+$", "", message)
        raise LoadError([LoadMessage(line, f"malformed XML: {message}", source)]) from None
    for node in root.iter():
        if isinstance(node, etree._Entity):
            raise LoadError([LoadMessage(node.sourceline or 1,
                                         "entity references are not allowed", source)])
    return root


def parse_string(text: str | bytes, *, source: str = "<string>",
                 base_dir: Path | None = None) -> Document:
    """Parse XML text into a :class:`Document` (raises LoadError on malformed XML)."""
    data = text.encode("utf-8") if isinstance(text, str) else text
    doc = Document(source=source)
    _read_into(doc, data, source, base_dir, seen=set(), top=True)
    if doc.errors:
        raise LoadError(doc.errors)
    return doc


def parse_file(path: str | Path) -> Document:
    """Parse a tree file (and its ``<include>``s) into a :class:`Document`."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise LoadError([LoadMessage(0, f"cannot read file: {exc.strerror}", str(path))]) from None
    doc = Document(source=str(path))
    _read_into(doc, data, str(path), path.parent, seen={path.resolve()}, top=True)
    if doc.errors:
        raise LoadError(doc.errors)
    return doc


def _read_into(doc: Document, data: bytes, source: str, base_dir: Path | None,
               seen: set[Path], top: bool) -> None:
    root = _parse_root(data, source)
    errors = doc.errors
    if root.tag != "root":
        errors.append(LoadMessage(root.sourceline or 1,
                                  "The XML must have a root node called <root>", source))
        return
    if top:
        doc.main_tree_to_execute = root.get("main_tree_to_execute") or None
    children = [c for c in root if isinstance(c.tag, str)]
    models = [c for c in children if c.tag == "TreeNodesModel"]
    if len(models) > 1:
        errors.append(LoadMessage(models[1].sourceline, "only one <TreeNodesModel> is allowed "
                                                        "per file", source))
    for child in children:
        if child.tag == "include":
            _include(doc, child, source, base_dir, seen)
    trees = [c for c in children if c.tag == "BehaviorTree"]
    for el in trees:
        tree_id = el.get("ID")
        if tree_id is None:
            if len(trees) > 1:
                errors.append(LoadMessage(el.sourceline, "<BehaviorTree> needs an ID when the "
                                                         "file holds more than one tree", source))
                continue
            tree_id = "MainTree"
        problem = _tree_id_problem(tree_id)
        if problem:
            errors.append(LoadMessage(el.sourceline, f"invalid BehaviorTree ID '{tree_id}': "
                                                     f"{problem}", source))
            continue
        if tree_id in doc.trees:
            errors.append(LoadMessage(el.sourceline, f"duplicate BehaviorTree ID '{tree_id}'",
                                      source))
            continue
        doc.trees[tree_id] = TreeDef(tree_id, el, source)
    for model in models[:1]:
        _read_models(doc, model, source)


def _include(doc: Document, el: Any, source: str, base_dir: Path | None,
             seen: set[Path]) -> None:
    if el.get("ros_pkg"):
        doc.errors.append(LoadMessage(el.sourceline, "<include ros_pkg=...> needs ROS and is "
                                                     "not supported", source))
        return
    rel = el.get("path")
    if not rel:
        doc.errors.append(LoadMessage(el.sourceline, "<include> needs a path", source))
        return
    if base_dir is None:
        doc.errors.append(LoadMessage(el.sourceline, "<include> is only supported when loading "
                                                     "from a file", source))
        return
    path = (base_dir / rel).resolve()
    if path in seen:
        doc.errors.append(LoadMessage(el.sourceline, f"recursive <include> of {rel}", source))
        return
    try:
        data = path.read_bytes()
    except OSError as exc:
        doc.errors.append(LoadMessage(el.sourceline, f"cannot read included file {rel}: "
                                                     f"{exc.strerror}", source))
        return
    try:
        _read_into(doc, data, str(path), path.parent, seen | {path}, top=False)
    except LoadError as exc:
        doc.errors.extend(exc.messages)


def _tree_id_problem(tree_id: str) -> str | None:
    if not tree_id:
        return "it is empty"
    if tree_id in ("Root", "root"):
        return "'Root' is reserved"
    if _TREE_ID_FORBIDDEN.search(tree_id):
        return "it contains a forbidden character"
    if tree_id in BUILTINS:
        return "it is the name of a builtin node type"
    return None


def _read_models(doc: Document, model_el: Any, source: str) -> None:
    for el in model_el:
        if not isinstance(el.tag, str):
            continue
        if el.tag not in (*EXPLICIT_TAGS, "SubTree"):
            continue
        node_id = el.get("ID")
        if not node_id:
            if el.tag == "SubTree":
                doc.errors.append(LoadMessage(el.sourceline, "a <SubTree> model needs an ID",
                                              source))
            continue  # BT.CPP accepts an Action/Condition model without ID
        ports: dict[str, PortModel] = {}
        for port_el in el:
            if not isinstance(port_el.tag, str) or port_el.tag not in (
                "input_port", "output_port", "inout_port"
            ):
                continue
            name = port_el.get("name")
            line = port_el.sourceline
            if not name or not is_valid_port_name(name):
                doc.errors.append(LoadMessage(line, f"invalid port name {name!r} in the model "
                                                    f"of '{node_id}'", source))
                continue
            type_name = port_el.get("type") or None
            default = port_el.get("default")
            if default is not None:
                ref = parse_port_value(name, default)
                if ref.is_literal:
                    try:
                        convert_literal(kind_of(type_name), default)
                    except ConversionError as exc:
                        doc.errors.append(LoadMessage(
                            line, f'the default of port "{name}" of \'{node_id}\' (value '
                                  f'"{default}") {exc}', source))
            ports[name] = PortModel(name, port_el.tag[: -len("_port")], type_name, default, line)
        if node_id not in doc.models:
            doc.models[node_id] = NodeModel(node_id, el.tag, ports, el.sourceline, source)


# --------------------------------------------------------------------------- checking


@dataclass(slots=True)
class _Kind:
    """What an element of a tree is."""

    id: str
    what: str  # builtin, leaf, subtree
    spec: BuiltinSpec | None = None
    leaf_kind: str = "Action"


class _Checker:
    """Checks every tree of a document; collects all problems."""

    def __init__(self, doc: Document, leaf_ids: frozenset[str]) -> None:
        self.doc = doc
        self.leaf_ids = leaf_ids
        self.errors: list[LoadMessage] = []
        self.missing: dict[str, list[tuple[str, int]]] = {}
        self.calls: dict[str, list[tuple[str, int, str]]] = {t: [] for t in doc.trees}

    def err(self, file: str, line: int, message: str) -> None:
        self.errors.append(LoadMessage(line, message, file))

    def check(self, roots: Iterable[str]) -> list[LoadMessage]:
        for tree in self.doc.trees.values():
            kids = [c for c in tree.element if isinstance(c.tag, str)]
            if len(kids) != 1:
                self.err(tree.file, tree.element.sourceline,
                         f"BehaviorTree '{tree.id}' must have exactly 1 child, not {len(kids)}")
            for child in kids:
                self._element(child, tree, parent_id=None)
        if self.missing:
            first = min((f, ln) for uses in self.missing.values() for f, ln in uses)
            candidates = sorted({*self.leaf_ids, *BUILTINS})

            def describe(nid: str, uses: list[tuple[str, int]]) -> str:
                lines = ", ".join(str(ln) for _, ln in uses)
                close = difflib.get_close_matches(nid, candidates, n=1)
                hint = f"; did you mean '{close[0]}'?" if close else ""
                return f"{nid} (line{'s' if len(uses) > 1 else ''} {lines}{hint})"

            listing = "; ".join(describe(nid, uses) for nid, uses in sorted(self.missing.items()))
            known = ", ".join(sorted(self.leaf_ids)) or "none"
            self.err(first[0], first[1],
                     f"unknown node ID{'s' if len(self.missing) > 1 else ''}: {listing}; "
                     f"the world implements: {known}")
        self._cycles(roots)
        return self.errors

    def resolve(self, el: Any, file: str) -> _Kind | None:
        tag = el.tag
        if tag == "SubTree":
            tree_id = el.get("ID")
            if not tree_id:
                self.err(file, el.sourceline, "<SubTree> needs an ID")
                return None
            if tree_id not in self.doc.trees:
                known = ", ".join(sorted(self.doc.trees)) or "none"
                self.err(file, el.sourceline,
                         f"<SubTree ID=\"{tree_id}\">: no BehaviorTree with that ID "
                         f"(trees: {known})")
                return None
            return _Kind(tree_id, "subtree")
        if tag in EXPLICIT_TAGS:
            node_id = el.get("ID")
            if not node_id:
                self.err(file, el.sourceline, f"<{tag}> needs an ID attribute")
                return None
        else:
            node_id = tag
            if el.get("ID") is not None:
                self.err(file, el.sourceline, f"Attribute [ID] is not allowed in <{tag}>")
        if node_id in BUILTINS:
            spec = BUILTINS[node_id]
            return _Kind(node_id, "builtin", spec=spec, leaf_kind=spec.kind)
        if node_id in self.leaf_ids:
            model = self.doc.models.get(node_id)
            if model is not None and model.kind in LEAF_KINDS:
                leaf_kind = model.kind
            else:
                leaf_kind = "Condition" if tag == "Condition" else "Action"
            return _Kind(node_id, "leaf", leaf_kind=leaf_kind)
        if node_id in UNSUPPORTED:
            self.err(file, el.sourceline, f"BT.CPP node '{node_id}' is not supported by this "
                                          f"executor ({UNSUPPORTED[node_id]})")
            return None
        if node_id in self.doc.trees:
            self.err(file, el.sourceline, f"'{node_id}' is a BehaviorTree: call it with "
                                          f"<SubTree ID=\"{node_id}\"/>")
            return None
        self.missing.setdefault(node_id, []).append((file, el.sourceline))
        return None

    def _element(self, el: Any, tree: TreeDef, parent_id: str | None) -> None:
        file = tree.file
        line = el.sourceline
        kids = [c for c in el if isinstance(c.tag, str)]
        if parent_id == "ReactiveSequence" and el.tag in EXPLICIT_TAGS:
            self.err(file, line, f"Unknown node type: {el.tag} (since 4.7 BT.CPP rejects an "
                                 f"explicit <{el.tag} ID=...> directly under a ReactiveSequence; "
                                 f"write <{el.get('ID') or '...'}/>)")
        kind = self.resolve(el, file)
        if kind is not None and kind.id == "ReactiveSequence":
            asyncs = [c for c in kids if c.tag == "AsyncSequence"]
            if len(asyncs) > 1:
                self.err(file, line, "A ReactiveSequence cannot have more than one async child "
                                     "(BT.CPP 4.10 counts its direct <AsyncSequence> children)")
        for child in kids:
            self._element(child, tree, kind.id if kind and kind.what == "builtin" else None)
        if kind is None:
            return
        ports = self._attributes(el, kind, file)
        if kind.what == "subtree":
            self.calls[tree.id].append((kind.id, line, file))
            if kids:
                self.err(file, line, f"<SubTree ID=\"{kind.id}\"> must have no children")
            self._subtree_ports(el, kind, ports, file)
        elif kind.what == "builtin":
            spec = kind.spec
            assert spec is not None
            self._child_count(kind.id, spec.kind, len(kids), spec.min_children,
                              spec.max_children, file, line)
            self._builtin_ports(el, spec, ports, len(kids), file)
        else:
            if kids:
                self.err(file, line, f"leaf '{kind.id}' must have no children, not {len(kids)}")
            self._leaf_ports(el, kind, ports, file)

    def _child_count(self, node_id: str, kind: str, n: int, lo: int, hi: int | None,
                     file: str, line: int) -> None:
        if hi is not None and lo == hi and n != lo:
            what = "child" if lo == 1 else "children"
            self.err(file, line, f"{kind} '{node_id}' must have exactly {lo} {what}, not {n}")
        elif n < lo:
            self.err(file, line, f"{kind} '{node_id}' must have at least {lo} "
                                 f"child{'ren' if lo > 1 else ''}, not {n}")
        elif hi is not None and n > hi:
            self.err(file, line, f"{kind} '{node_id}' must have at most {hi} children, not {n}")

    def _attributes(self, el: Any, kind: _Kind, file: str) -> dict[str, str]:
        """The port attributes (reserved and 'other' attributes removed)."""
        ports: dict[str, str] = {}
        for attr, value in el.attrib.items():
            if attr in RESERVED:
                continue
            if attr in PRE_POST_CONDITIONS:
                self.err(file, el.sourceline, f"{attr}: pre- and post-condition scripts are "
                                              "not supported by this executor")
                continue
            if not is_valid_port_name(attr):
                continue  # "other attributes" (e.g. _description) are ignored, as in BT.CPP
            ports[attr] = value
        return ports

    def _literal(self, file: str, line: int, port: str, value: str, type_name: str | None) -> None:
        try:
            convert_literal(kind_of(type_name), value)
        except ConversionError as exc:
            self.err(file, line, f'The port with name "{port}" and value "{value}" {exc}')

    def _builtin_ports(self, el: Any, spec: BuiltinSpec, ports: dict[str, str], n_children: int,
                       file: str) -> None:
        line = el.sourceline
        for port, value in ports.items():
            if port not in spec.ports:
                self.err(file, line, f"a port with name [{port}] is found in the XML "
                                     f"(<{el.tag}>) but not in the providedPorts() of "
                                     f"'{spec.id}'")
                continue
            ref = parse_port_value(port, value)
            if ref.is_literal:
                self._literal(file, line, port, value, spec.ports[port].type)
        for port, pspec in spec.ports.items():
            if port not in ports and pspec.default is REQUIRED:
                self.err(file, line, f"'{spec.id}' is missing its required port [{port}]")
        if spec.id == "Parallel":
            for port in ("success_count", "failure_count"):
                raw = ports.get(port, spec.ports[port].default)
                if parse_port_value(port, raw).is_literal:
                    try:
                        t = int(raw)
                    except ValueError:
                        continue
                    need = max(n_children + t + 1, 0) if t < 0 else t
                    if need > n_children:
                        self.err(file, line, f"Parallel {port}={raw} is larger than the number "
                                             f"of children ({n_children})")
        if spec.id == "SetBlackboard" and "output_key" in ports:
            ref = parse_port_value("output_key", ports["output_key"])
            if ref.is_literal and not ports["output_key"]:
                self.err(file, line, "SetBlackboard: output_key is empty")

    def _leaf_ports(self, el: Any, kind: _Kind, ports: dict[str, str], file: str) -> None:
        model = self.doc.models.get(kind.id)
        line = el.sourceline
        if model is None or model.kind not in LEAF_KINDS:
            return  # undeclared: every attribute is an untyped port
        for port, value in ports.items():
            pm = model.ports.get(port)
            if pm is None:
                declared = ", ".join(model.ports) or "none"
                self.err(file, line, f"a port with name [{port}] is found in the XML but not in "
                                     f"the model of '{kind.id}' (ports: {declared})")
                continue
            if parse_port_value(port, value).is_literal and pm.direction != "output":
                self._literal(file, line, port, value, pm.type)
        for pm in model.ports.values():
            if pm.name not in ports and pm.default is None and pm.direction == "input":
                self.err(file, line, f"'{kind.id}' is missing its input port [{pm.name}] "
                                     "(no default in the model)")

    def _subtree_ports(self, el: Any, kind: _Kind, ports: dict[str, str], file: str) -> None:
        line = el.sourceline
        autoremap_raw = el.get("_autoremap")
        autoremap = False
        if autoremap_raw is not None:
            try:
                autoremap = bool(convert_literal("bool", autoremap_raw))
            except ConversionError:
                self.err(file, line, f'_autoremap="{autoremap_raw}" is not a bool')
        model = self.doc.models.get(kind.id)
        if model is None or model.kind != "SubTree":
            return
        for port, value in ports.items():
            pm = model.ports.get(port)
            if pm is not None and parse_port_value(port, value, bare_equal=False).is_literal:
                self._literal(file, line, port, value, pm.type)
        if not autoremap:
            for pm in model.ports.values():
                if pm.name not in ports and pm.default is None:
                    self.err(file, line, f"<SubTree ID=\"{kind.id}\"> is defining a mandatory "
                                         f"port called [{pm.name}], but you are not remapping it")

    def _cycles(self, roots: Iterable[str]) -> None:
        reported: set[tuple[str, int]] = set()

        def visit(tree_id: str, stack: list[str]) -> None:
            for callee, line, file in self.calls.get(tree_id, ()):
                if callee in stack:
                    cycle = " -> ".join([*stack[stack.index(callee):], callee])
                    if (file, line) not in reported:
                        reported.add((file, line))
                        self.err(file, line, f"Recursive behavior tree cycle detected: {cycle}")
                    continue
                visit(callee, [*stack, callee])

        for root in roots:
            visit(root, [root])


# --------------------------------------------------------------------------- building


def _subtree_literal(raw: str) -> tuple[Any, str]:
    """BT.CPP 4.10 stores a SubTree literal as an int, else a double, else a string."""
    if _INT_LITERAL.match(raw):
        value = int(raw)
        if -(2**63) <= value < 2**63:
            return value, "int"
    if _DOUBLE_LITERAL.match(raw):
        return float(raw), "double"
    return raw, "std::string"


def _strong(type_name: str | None) -> bool:
    return type_name is not None and type_name != ANY_TYPE


def _canon(type_name: str) -> str:
    kind = kind_of(type_name)
    return kind if kind != "any" else type_name


class _Builder:
    """Instantiates the main tree (after the checker found no problem)."""

    def __init__(self, doc: Document, world: World, ctx: Context, checker: _Checker) -> None:
        self.doc = doc
        self.world = world
        self.ctx = ctx
        self.checker = checker
        self.uid = 0
        self.errors: list[LoadMessage] = []
        self.subtree_paths: set[str] = set()
        self.leaves: list[WorldLeaf] = []
        self.tracing = ctx.records is not None

    def entry(self, bb: Blackboard, key: str, root: bool, type_name: str | None,
              file: str, line: int) -> Entry:
        target = bb.root if root else bb
        existing = target.find(key)
        if existing is not None:
            if (_strong(existing.type) and _strong(type_name)
                    and _canon(existing.type) != _canon(type_name)  # type: ignore[arg-type]
                    and kind_of(existing.type) != "str"):
                self.errors.append(LoadMessage(
                    line, f"The creation of the tree failed because the port [{key}] was "
                          f"initially created with type [{existing.type}] and, later type "
                          f"[{type_name}] was used somewhere else.", file))
            return existing
        return target.entry(key, type_name)

    def node(self, el: Any, bb: Blackboard, prefix: str, file: str) -> Node:
        self.uid += 1
        kind = self.checker.resolve(el, file)
        assert kind is not None
        name = el.get("name") or kind.id
        path = prefix + name
        if name == kind.id:
            path += f"::{self.uid}"
        ports = self.checker._attributes(el, kind, file)
        line = el.sourceline
        if kind.what == "subtree":
            return self.subtree(el, kind, name, path, ports, bb, file)
        kids = [c for c in el if isinstance(c.tag, str)]
        if kind.what == "builtin":
            spec = kind.spec
            assert spec is not None
            children = [self.node(c, bb, prefix, file) for c in kids]
            params: dict[str, Param] = {}
            entries: dict[str, Entry] = {}
            for port, pspec in spec.ports.items():
                raw = ports.get(port)
                if raw is None:
                    raw = None if pspec.default is REQUIRED else pspec.default
                if raw is None:
                    params[port] = Param(port)
                    continue
                ref = parse_port_value(port, raw)
                kind_name = kind_of(pspec.type)
                if ref.is_literal:
                    params[port] = Param(port, const=convert_literal(kind_name, raw))
                else:
                    assert ref.key is not None
                    e = self.entry(bb, ref.key, ref.root, pspec.type, file, line)
                    entries[port] = e
                    params[port] = Param(port, entry=e, coerce=COERCE[kind_name])
            args = BuildArgs(name, path, line, children, params, self.ctx, bb, dict(ports),
                             entries)
            return spec.build(args)
        return self.leaf(el, kind, name, path, ports, bb, file)

    def leaf(self, el: Any, kind: _Kind, name: str, path: str, ports: dict[str, str],
             bb: Blackboard, file: str) -> Node:
        line = el.sourceline
        model = self.doc.models.get(kind.id)
        inputs: list[InputPort] = []
        types: dict[str, str] = {}
        if model is not None and model.kind in LEAF_KINDS:
            declared = [(pm.name, pm.direction, pm.type, pm.default) for pm in model.ports.values()]
        else:
            declared = [(p, "input", None, None) for p in ports]
        for port, direction, type_name, default in declared:
            types[port] = type_name or ANY_TYPE
            raw = ports.get(port, default)
            if raw is None:
                continue
            ref = parse_port_value(port, raw)
            kind_name = kind_of(type_name)
            if ref.is_literal:
                if direction != "output":
                    inputs.append(InputPort(port, const=convert_literal(kind_name, raw)))
                continue
            assert ref.key is not None
            e = self.entry(bb, ref.key, ref.root, type_name, file, line)
            if direction != "output":
                inputs.append(InputPort(port, entry=e, coerce=COERCE[kind_name],
                                        optional=direction == "inout"))
        spec = LeafSpec(id=kind.id, kind=kind.leaf_kind, ports=types, path=path)
        try:
            impl = self.world.make_leaf(spec)
        except Exception as exc:
            detail = str(exc) if isinstance(exc, WorldError) else f"{type(exc).__name__}: {exc}"
            self.errors.append(LoadMessage(line, f"world '{self.world.name}' cannot make leaf "
                                                 f"'{kind.id}': {detail}", file))
            impl = _NullLeaf()
        if kind.leaf_kind == "Condition":
            cls: type[WorldLeaf] = TracedConditionLeaf if self.tracing else ConditionLeaf
        else:
            cls = TracedActionLeaf if self.tracing else ActionLeaf
        node = cls(name, path, kind.id, impl, tuple(inputs), self.ctx, line)
        self.leaves.append(node)
        return node

    def subtree(self, el: Any, kind: _Kind, name: str, path: str, ports: dict[str, str],
                bb: Blackboard, file: str) -> Node:
        line = el.sourceline
        if path in self.subtree_paths:
            self.errors.append(LoadMessage(line, f"Duplicate SubTree path detected: '{path}'",
                                           file))
        self.subtree_paths.add(path)
        autoremap = bool(convert_literal("bool", el.get("_autoremap", "false")))
        remaps: dict[str, tuple[str, bool]] = {}
        literals: dict[str, str] = {}
        for port, raw in ports.items():
            ref = parse_port_value(port, raw, bare_equal=False)
            if ref.is_literal:
                literals[port] = raw
            else:
                assert ref.key is not None
                remaps[port] = (ref.key, ref.root)
        model = self.doc.models.get(kind.id)
        if model is not None and model.kind == "SubTree" and not autoremap:
            for pm in model.ports.values():
                if pm.name not in ports and pm.default is not None:
                    ref = parse_port_value(pm.name, pm.default, bare_equal=False)
                    if ref.is_literal:
                        literals[pm.name] = pm.default
                    else:
                        assert ref.key is not None
                        remaps[pm.name] = (ref.key, ref.root)
        child_bb = Blackboard(bb, remaps=remaps, autoremap=autoremap)
        for port, raw in literals.items():
            value, type_name = _subtree_literal(raw)
            child_bb.entries[port] = Entry(port, type_name, value)
        tree = self.doc.trees[kind.id]
        root_el = next(c for c in tree.element if isinstance(c.tag, str))
        child = self.node(root_el, child_bb, path + "/", tree.file)
        return SubTree(name, path, child, kind.id, child_bb, line)


class _NullLeaf:
    """Stand-in while collecting errors (never ticked)."""

    def on_start(self, inputs: Mapping[str, Any]) -> Any:
        raise AssertionError("unreachable")

    on_running = on_start

    def on_halted(self) -> None:
        pass


def check_document(doc: Document, leaf_ids: Iterable[str], *,
                   main: str | None = None) -> list[LoadMessage]:
    """Every load problem of ``doc`` for a world implementing ``leaf_ids`` (empty: loadable)."""
    checker = _Checker(doc, frozenset(leaf_ids))
    errors: list[LoadMessage] = []
    main_id = doc._main_tree(main, errors)
    errors.extend(checker.check([main_id] if main_id else doc.trees))
    return errors


def build_tree(doc: Document, world: World, *, main: str | None = None,
               trace: bool = False) -> Tree:
    """Check ``doc`` against ``world`` and instantiate its main tree (raises LoadError)."""
    leaf_ids = frozenset(world.leaf_ids()) - frozenset(BUILTINS)
    checker = _Checker(doc, leaf_ids)
    errors: list[LoadMessage] = []
    main_id = doc._main_tree(main, errors)
    try:
        errors.extend(checker.check([main_id] if main_id else list(doc.trees)))
    except RecursionError:
        errors.append(LoadMessage(1, "the trees are nested too deeply", doc.source))
    if errors or main_id is None:
        raise LoadError(errors)
    ctx = Context(now=world.sim_time, tracing=trace)
    builder = _Builder(doc, world, ctx, checker)
    blackboard = Blackboard()
    tree_def = doc.trees[main_id]
    root_el = next(c for c in tree_def.element if isinstance(c.tag, str))
    try:
        root = builder.node(root_el, blackboard, "", tree_def.file)
    except RecursionError:
        raise LoadError([LoadMessage(1, "the tree is nested too deeply (SubTree calls)",
                                     doc.source)]) from None
    if builder.errors:
        raise LoadError(builder.errors)
    return Tree(root, blackboard, ctx, main_id, doc.source, builder.leaves)


def load_tree(source: str | Path, world: World, *, main: str | None = None,
              trace: bool = False) -> Tree:
    """Parse and build: ``source`` is a :class:`~pathlib.Path` to a file, or XML text."""
    doc = parse_file(source) if isinstance(source, Path) else parse_string(source)
    return build_tree(doc, world, main=main, trace=trace)
