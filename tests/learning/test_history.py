"""The history leaves learned policies read: notes become visible at the next tick."""

from __future__ import annotations

from skillc.runtime.status import Status
from skillc.runtime.worlds import make_world
from skillc.runtime.worlds.base import LeafSpec
from skillc.runtime.worlds.history import HistoryWorld, with_history


def _leaf(world: HistoryWorld, leaf: str, ports: tuple[str, ...]) -> object:
    return world.make_leaf(LeafSpec(leaf, "Action", dict.fromkeys(ports, "std::string"), leaf))


def test_history_notes_show_from_the_next_tick() -> None:
    inner = make_world("scripted", leaves={"x": "Action"})
    world = HistoryWorld(inner)
    note = _leaf(world, "note_action", ("action",))
    last = _leaf(world, "last_action_is", ("k", "action"))
    assert note.on_start({"action": "A"}) is Status.SUCCESS  # type: ignore[attr-defined]
    assert last.on_start({"k": 1, "action": "A"}) is Status.FAILURE  # type: ignore[attr-defined]
    world.advance()
    assert last.on_start({"k": 1, "action": "A"}) is Status.SUCCESS  # type: ignore[attr-defined]
    note.on_start({"action": "B"})  # type: ignore[attr-defined]
    world.advance()
    assert last.on_start({"k": 2, "action": "A"}) is Status.SUCCESS  # type: ignore[attr-defined]
    assert last.on_start({"k": 1, "action": "B"}) is Status.SUCCESS  # type: ignore[attr-defined]
    assert last.on_start({"k": 3, "action": "A"}) is Status.FAILURE  # type: ignore[attr-defined]
    assert world.history == ["A", "B"]
    assert "x" in world.leaf_ids() and "note_action" in world.leaf_ids()


def test_with_history_wraps_only_when_needed() -> None:
    inner = make_world("scripted", leaves={"x": "Action"})
    assert with_history(inner, {"x": "Action"}) is inner
    assert isinstance(with_history(inner, {"note_action": "Action"}), HistoryWorld)


