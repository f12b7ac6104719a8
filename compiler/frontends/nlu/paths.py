"""Where the NLU keeps what it trains: ``$SKILLC_HOME`` (default ``~/.skillc``)."""

from __future__ import annotations

import os
from pathlib import Path


def skillc_home() -> Path:
    """The user data directory: ``$SKILLC_HOME``, else ``~/.skillc``."""
    configured = os.environ.get("SKILLC_HOME")
    return Path(configured).expanduser() if configured else Path.home() / ".skillc"


def default_model_dir() -> Path:
    """Where `skillc nlu train` saves the model and `parse` looks for it."""
    return skillc_home() / "nlu-model"


def default_synonyms_path() -> Path:
    """Where `skillc nlu calibrate-synonyms` saves the chosen layer and threshold."""
    return skillc_home() / "nlu-synonyms.json"
