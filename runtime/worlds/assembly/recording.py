"""PNG frames of a run, rendered offscreen by MuJoCo (the world's ``record_path`` option)."""

from __future__ import annotations

import os
import struct
import sys
import zlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .scene import mujoco


class Recorder:
    """An offscreen renderer that writes ``frame_<tick>.png`` into a folder every few ticks."""

    def __init__(self, renderer: Any, folder: Path, options: Mapping[str, Any]) -> None:
        self.renderer = renderer
        self.folder = folder
        self._options = options

    @classmethod
    def open(
        cls,
        model: Any,
        path: Path,
        options: Mapping[str, Any],
        events: list[tuple[float, str]],
    ) -> Recorder | None:
        """Open an offscreen renderer for PNG frames, or say why not (in ``events`` and on
        stderr) and return None: the world goes on without recording."""
        backend = os.environ.get("MUJOCO_GL", "")
        why = ""
        renderer: Any = None
        if backend not in ("egl", "osmesa") and not os.environ.get("DISPLAY"):
            why = "no display and MUJOCO_GL is not egl or osmesa"
        else:
            try:
                width, height = options.get("record_size", (640, 480))
                renderer = mujoco.Renderer(model, height=int(height), width=int(width))
            except Exception as exc:
                renderer = None
                why = str(exc)
        if renderer is None:
            msg = (
                f"assembly world: recording skipped, no offscreen GL context "
                f"(MUJOCO_GL={backend or 'unset'}; set MUJOCO_GL=egl or osmesa before "
                f"importing mujoco): {why}"
            )
            events.append((0.0, msg))
            print(msg, file=sys.stderr)
            return None
        path.mkdir(parents=True, exist_ok=True)
        return cls(renderer, path, options)

    def due(self, tick: int) -> bool:
        """Whether tick number ``tick`` gets a frame (option ``record_every``, default 5)."""
        return tick % int(self._options.get("record_every", 5)) == 0

    def save_frame(self, data: Any, tick: int) -> None:
        """Render the scene from the ``record_camera`` (default ``overview``) and save it."""
        self.renderer.update_scene(data, camera=str(self._options.get("record_camera", "overview")))
        pixels = self.renderer.render()
        write_png(self.folder / f"frame_{tick:05d}.png", pixels)

    def close(self) -> None:
        """Release the renderer."""
        self.renderer.close()


def write_png(path: Path, pixels: np.ndarray) -> None:
    """Write an RGB uint8 image as PNG (zlib only, no imaging dependency)."""
    height, width, _ = pixels.shape
    raw = b"".join(b"\x00" + pixels[row].tobytes() for row in range(height))

    def chunk(tag: bytes, body: bytes) -> bytes:
        return (
            struct.pack(">I", len(body))
            + tag
            + body
            + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)
        )

    data = (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
        + chunk(b"IDAT", zlib.compress(raw, 6))
        + chunk(b"IEND", b"")
    )
    path.write_bytes(data)
