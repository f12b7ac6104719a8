"""Where the NLU finds its models: what the user trained in ``$SKILLC_HOME`` (default
``~/.skillc``), else what ships with skillc inside the language's package.

Lookup order when no model directory is given (`skillc nlu parse`, `eval`, `teach`,
:func:`~.api.load_parser`):

1. ``$SKILLC_HOME/nlu-model`` when it holds a model (``nlu.json``) — what
   `skillc nlu train` saves by default;
2. the model shipped with skillc, ``lang/<code>/model/`` (LoRA adapters on the
   pretrained encoder; see ``docs/nlu.md``).

The synonym calibration is looked up the same way: ``$SKILLC_HOME/nlu-synonyms.json``,
then ``lang/<code>/model/nlu-synonyms.json``.
"""

from __future__ import annotations

import os
from pathlib import Path

MODEL_FILE = "nlu.json"
"""The file that makes a directory a model: its metadata (``model.NLU_CONFIG``)."""


def skillc_home() -> Path:
    """The user data directory: ``$SKILLC_HOME``, else ``~/.skillc``."""
    configured = os.environ.get("SKILLC_HOME")
    return Path(configured).expanduser() if configured else Path.home() / ".skillc"


def default_model_dir() -> Path:
    """Where `skillc nlu train` saves the model (and where `parse` looks first)."""
    return skillc_home() / "nlu-model"


def default_synonyms_path() -> Path:
    """Where `skillc nlu calibrate-synonyms` saves the chosen layer and threshold."""
    return skillc_home() / "nlu-synonyms.json"


def shipped_model_dir(language: str = "en") -> Path:
    """The model shipped with skillc for `language` (the directory may not exist)."""
    from .language import get_language

    return get_language(language).shipped_model


def shipped_synonyms_path(language: str = "en") -> Path:
    """The synonym calibration shipped with skillc for `language` (may not exist)."""
    from .language import get_language

    return get_language(language).shipped_synonyms


def find_model_dir(model_dir: Path | None = None, language: str = "en") -> Path:
    """The model directory to load: `model_dir` when given, else the user's trained
    model when there is one, else the shipped one when it exists, else the user's
    default location (which then has no model: loading it says how to train one)."""
    if model_dir is not None:
        return model_dir
    user = default_model_dir()
    if (user / MODEL_FILE).is_file():
        return user
    shipped = shipped_model_dir(language)
    if (shipped / MODEL_FILE).is_file():
        return shipped
    return user


def find_synonyms_path(language: str = "en") -> Path | None:
    """The synonym calibration to use: the user's, else the shipped one, else None."""
    for path in (default_synonyms_path(), shipped_synonyms_path(language)):
        if path.is_file():
            return path
    return None


def describe_model_dir(directory: Path, language: str = "en") -> str:
    """Which model `directory` is, in words (for `skillc nlu eval` and error messages)."""
    try:
        resolved = directory.resolve()
        if resolved == shipped_model_dir(language).resolve():
            return "the model shipped with skillc"
        if resolved == default_model_dir().resolve():
            return "the model trained with `skillc nlu train`, $SKILLC_HOME/nlu-model"
    except (OSError, ValueError):  # pragma: no cover - odd paths
        pass
    return "a model directory given explicitly"
