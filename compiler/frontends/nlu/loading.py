"""Loading the stage-I parser and the synonym module (numpy, tokenizers and safetensors load here;
inference never imports torch or transformers).

Kept apart from :mod:`.api` so that the types do not import their
implementations: ``loading`` → ``inference``/``synonyms`` → ``api``, never back.
"""

from __future__ import annotations

from pathlib import Path

from .api import NluError, Parser, SynonymModel, require_extra


def load_parser(
    model_dir: Path | None = None, *, device: str = "cpu", language: str = "en"
) -> Parser:
    """Load the parser saved in `model_dir`.

    Without `model_dir`: ``$SKILLC_HOME/nlu-model`` (:func:`default_model_dir`, what
    `skillc nlu train` saves) when it holds a model, else the model shipped with
    skillc for `language` (:func:`find_model_dir`).  Inference runs on the CPU, in
    numpy: `device` must be ``"cpu"``.  Raises :class:`NluUnavailable` without the
    ``nlu`` extra and :class:`NluError` when there is no model ("run `skillc nlu
    train` first") or it cannot be loaded.
    """
    require_extra()
    if device != "cpu":
        raise NluError(f"the NLU runs on the CPU (numpy); device {device!r} is not supported")
    from .inference import JointBertParser

    return JointBertParser.load(model_dir, language=language)


def load_synonym_model(
    *,
    layer: int | None = None,
    threshold: float | None = None,
    calibration: Path | None = None,
    language: str = "en",
) -> SynonymModel:
    """Load the synonym module on the language's PRETRAINED encoder (not the fine-tuned one).

    `layer`/`threshold` default to the calibration file (`calibration`, else
    :func:`default_synonyms_path` when it exists, else the calibration shipped with
    skillc for `language`), else to NL2BT's layer 1 and 0.465.  A logistic calibration
    (``"kind": "logistic"``) gives the calibrated model, whose scores are probabilities
    (:mod:`.calibrated`); forcing `layer` gives the plain cosine model.
    """
    require_extra()
    from .calibrated import load_calibrated

    return load_calibrated(
        layer=layer, threshold=threshold, calibration=calibration, language=language
    )
