"""The live view ("student model" of NL2BT): a local web page of the library and the running tree.

It reads only XML and the executor's node statuses::

    from skillc.compiler.apps.teach.liveview import LiveServer, LiveView

    view = LiveView()
    view.set_library(xml_text)                    # the trees of a tree file
    with LiveServer(view, port=8765) as server:   # http://127.0.0.1:8765/
        result = view.run(tree, world, label="task", speed=1.0, document=doc)

``skillc run FILE --live [PORT]`` and ``skillc teach --live [PORT]`` use it.
"""

from __future__ import annotations

from .probe import StatusProbe
from .server import DEFAULT_PORT, HOST, LiveServer
from .view import LiveView

__all__ = ["DEFAULT_PORT", "HOST", "LiveServer", "LiveView", "StatusProbe"]
