"""The calibrated synonym module: logistic fit, the asking band, the lexicon, the shipped file."""

from __future__ import annotations

import json

import numpy as np
import pytest

from .conftest import needs_inference


def test_fit_logistic_is_deterministic_and_separates() -> None:
    from skillc.compiler.frontends.nlu.calibrated import _probabilities, fit_logistic

    rng = np.random.default_rng(0)
    x = rng.normal(size=(200, 2))
    y = (x[:, 0] + 0.1 * rng.normal(size=200) > 0).astype(float)
    w1, w2 = fit_logistic(x, y), fit_logistic(x, y)
    assert np.array_equal(w1, w2)
    p = _probabilities(x, w1)
    assert ((p >= 0.5) == (y == 1)).mean() > 0.95 and w1[0] > abs(w1[1])


def test_band_never_takes_a_non_synonym_without_asking() -> None:
    from skillc.compiler.frontends.nlu.calibrated import choose_band

    p = np.array([0.05, 0.1, 0.3, 0.6, 0.85, 0.9, 0.95, 0.97])
    y = np.array([0, 0, 1, 0, 1, 0, 1, 1])
    low, high = choose_band(p, y)
    assert low <= 0.3 and high >= 0.9  # 0.9 is a non-synonym: only above it is sure
    assert choose_band(np.array([0.99, 0.2]), np.array([0, 1]))[1] == 1.0  # never sure


def test_lexicon_kinds() -> None:
    from skillc.compiler.frontends.nlu.calibrated import lexicon_features, verb_classes
    from skillc.compiler.frontends.nlu.language import get_language

    classes = verb_classes(get_language("en"))
    assert lexicon_features("carry", "transfer", classes) == (1.0, 0.0)
    assert lexicon_features("switch off", "open pump", classes) == (0.0, 1.0)
    assert lexicon_features("grab", "pick", classes) == (0.0, 0.0)  # the lexicon does not say


@needs_inference
def test_shipped_model_gives_probabilities() -> None:
    from skillc.compiler.frontends.nlu import load_synonym_model
    from skillc.compiler.frontends.nlu.calibrated import CalibratedSynonymModel
    from skillc.compiler.frontends.nlu.language import get_language

    saved = json.loads(get_language("en").shipped_synonyms.read_text())
    assert saved["kind"] == "logistic" and len(saved["weights"]) == len(saved["features"]) + 1
    syn = load_synonym_model()
    assert isinstance(syn, CalibratedSynonymModel)
    scores = syn.scores("carry the sim card to the phone", "carry", ["transfer", "open pump"])
    assert all(0.0 <= v <= 1.0 for v in scores.values())
    assert scores["transfer"] > 0.5 > scores["open pump"]
    # forcing a layer gives the plain cosine model with the cosine calibration's threshold
    cos = load_synonym_model(layer=saved["cosine"]["layer"])
    assert cos.threshold == pytest.approx(saved["cosine"]["threshold"])


@needs_inference
def test_calibration_reproduces_the_shipped_file() -> None:
    from skillc.compiler.frontends.nlu.calibrated import calibrate_logistic
    from skillc.compiler.frontends.nlu.language import get_language
    from skillc.compiler.frontends.nlu.synonyms import BertSynonymModel, read_pairs

    lang = get_language("en")
    saved = json.loads(lang.shipped_synonyms.read_text())
    cal = calibrate_logistic(BertSynonymModel.load(), read_pairs(lang.synonym_pairs))
    assert cal.layer == saved["layer"] and list(cal.band) == [saved["threshold"], saved["accept"]]
    assert np.allclose(cal.weights, saved["weights"], atol=1e-4)


def test_heldout_pairs_are_not_the_tuning_pairs() -> None:
    from skillc.compiler.frontends.nlu.language import get_language
    from skillc.compiler.frontends.nlu.synonyms import read_pairs

    lang = get_language("en")
    tuning = {p.text for p in read_pairs(lang.synonym_pairs)}
    heldout = read_pairs(lang.data_dir / "pairs_heldout.tsv")
    assert len(heldout) >= 100 and not tuning & {p.text for p in heldout}
