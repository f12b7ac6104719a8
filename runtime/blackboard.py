"""Blackboards with BehaviorTree.CPP v4 scoping, resolved once when the tree is built.

Every ``<SubTree>`` instance gets a new :class:`Blackboard` whose parent is the
caller's.  A key is resolved, in order, to

1. an entry already known locally;
2. an explicit remap ``port="{parent_key}"`` (or ``{=}``): the parent's entry;
3. with ``_autoremap``, and when the key does not start with ``_``: the parent's
   entry, created there if needed;
4. otherwise a new local entry.

``{@key}`` always addresses the root blackboard.  Since remaps are static, a
node's ``{key}`` port is resolved to its :class:`Entry` at load time and a tick
reads ``entry.value`` directly, with no lookup.
"""

from __future__ import annotations

from typing import Any

from .ports import kind_of


class _Empty:
    __slots__ = ()

    def __repr__(self) -> str:
        return "<empty>"

    def __bool__(self) -> bool:
        return False


EMPTY: Any = _Empty()
"""The value of an entry that was created but never written."""


class Entry:
    """One blackboard slot: a value and the type of the port that created it."""

    __slots__ = ("key", "type", "value")

    def __init__(self, key: str, type_name: str | None = None, value: Any = EMPTY) -> None:
        self.key = key
        self.type = type_name  # None: created by an untyped (AnyTypeAllowed) port
        self.value = value

    @property
    def kind(self) -> str:
        """The conversion kind of the entry's type."""
        return kind_of(self.type)

    def __repr__(self) -> str:
        return f"Entry({self.key!r}, {self.type!r}, {self.value!r})"


class Blackboard:
    """A scope of entries; see the module docstring for the lookup rules."""

    __slots__ = ("autoremap", "entries", "parent", "remaps", "root")

    def __init__(
        self,
        parent: Blackboard | None = None,
        *,
        remaps: dict[str, tuple[str, bool]] | None = None,
        autoremap: bool = False,
    ) -> None:
        self.parent = parent
        self.root: Blackboard = parent.root if parent is not None else self
        self.entries: dict[str, Entry] = {}
        self.remaps = remaps or {}  # internal key -> (parent key, parent key is {@root})
        self.autoremap = autoremap

    def find(self, key: str) -> Entry | None:
        """The entry for ``key`` if it exists (locally or through remapping), else None."""
        entry = self.entries.get(key)
        if entry is not None:
            return entry
        if self.parent is None:
            return None
        if key in self.remaps:
            parent_key, root = self.remaps[key]
            return (self.root if root else self.parent).find(parent_key)
        if self.autoremap and not key.startswith("_"):
            return self.parent.find(key)
        return None

    def entry(self, key: str, type_name: str | None = None) -> Entry:
        """The entry for ``key``, created (typed ``type_name``) where the rules say."""
        entry = self.entries.get(key)
        if entry is not None:
            return entry
        if self.parent is not None:
            if key in self.remaps:
                parent_key, root = self.remaps[key]
                entry = (self.root if root else self.parent).entry(parent_key, type_name)
            elif self.autoremap and not key.startswith("_"):
                entry = self.parent.entry(key, type_name)
        if entry is None:
            entry = Entry(key, type_name)
        self.entries[key] = entry
        return entry

    def get(self, key: str, default: Any = None) -> Any:
        """The value of ``key`` (default when missing or empty)."""
        entry = self.find(key)
        if entry is None or entry.value is EMPTY:
            return default
        return entry.value

    def set(self, key: str, value: Any) -> None:
        """Write ``key`` (creating the entry where the rules say)."""
        self.entry(key).value = value

    def unset(self, key: str) -> None:
        """Empty the entry of ``key`` (UnsetBlackboard)."""
        entry = self.find(key)
        if entry is not None:
            entry.value = EMPTY

    def snapshot(self) -> dict[str, Any]:
        """The non-empty local values (aliases included), for tests and debugging."""
        return {k: e.value for k, e in sorted(self.entries.items()) if e.value is not EMPTY}
