"""World options given on the command line as ``KEY=VALUE`` (``--option``).

Values are read the way a person writes them: ``none``/``null`` → None,
``true``/``false`` → bool, ``a,b`` → a list, then int, float, else the text.
The world's constructor checks the keys it knows (:class:`~.base.WorldError`
for an unknown one).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any


def parse_option_value(raw: str) -> Any:
    """One option value: None, a bool, a list, an int, a float or the text itself."""
    lowered = raw.lower()
    if lowered in ("none", "null"):
        return None
    if lowered in ("true", "false"):
        return lowered == "true"
    if "," in raw:
        return [parse_option_value(part.strip()) for part in raw.split(",") if part.strip()]
    for conv in (int, float):
        try:
            return conv(raw)
        except ValueError:
            pass
    return raw


def parse_options(pairs: Iterable[str]) -> dict[str, Any]:
    """``["k=v", ...]`` → ``{"k": value}``; raises ValueError for a pair without ``=``."""
    out: dict[str, Any] = {}
    for pair in pairs:
        key, sep, raw = pair.partition("=")
        if not sep or not key.strip():
            raise ValueError(f"`{pair}` is not KEY=VALUE")
        out[key.strip()] = parse_option_value(raw.strip())
    return out
