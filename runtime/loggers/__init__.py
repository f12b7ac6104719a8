"""Observers of a running tree: status changes, BT.CPP's ``.btlog``, the blackboard's changes.

- :mod:`.observer`: every status change of every node, and :class:`HookedTree`'s tick hooks;
- :mod:`.xmltree`: BT.CPP's UIDs and paths of the nodes, and its logger's XML;
- :mod:`.btlog`: the ``FileLogger2`` writer (Groot2 replays it);
- :mod:`.blackboard`: the blackboard's changes per tick, for ``--trace``;
- :mod:`.statuses`: each node's last status, for pictures and the console tree.
"""
