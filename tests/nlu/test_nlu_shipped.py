"""The trained model shipped inside the package: small, pickle-free, portable, and good.

A fresh $SKILLC_HOME (the autouse fixture in conftest.py) makes every default
lookup use it, as for a new user.
"""

from __future__ import annotations

import json
import os
import struct
import subprocess
import sys
from pathlib import Path

import pytest
from skillc.compiler.frontends.nlu.language import get_language

from .conftest import needs_torch

SHIPPED = get_language("en").shipped_model
OFFLINE = {"HF_HUB_OFFLINE": "1", "TRANSFORMERS_OFFLINE": "1",
           "HTTP_PROXY": "http://127.0.0.1:9", "HTTPS_PROXY": "http://127.0.0.1:9", "NO_PROXY": ""}


def _strings(value: object) -> list[str]:
    if isinstance(value, str):
        return [value]
    if isinstance(value, dict):
        return [s for k, v in value.items() for s in (k, *_strings(v))]
    if isinstance(value, list):
        return [s for v in value for s in _strings(v)]
    return []


def test_shipped_files_are_small_and_pickle_free() -> None:
    """Only JSON and safetensors (fp16), at most 2 MB, no absolute path anywhere."""
    names = sorted(p.name for p in SHIPPED.iterdir())
    assert names == ["adapter.safetensors", "nlu-synonyms.json", "nlu.json"]
    assert sum(p.stat().st_size for p in SHIPPED.iterdir()) <= 2 * 1024 * 1024
    meta = json.loads((SHIPPED / "nlu.json").read_text())
    assert meta["kind"] == "lora" and meta["language"] == "en"
    assert meta["adapter"]["method"] == "lora"
    for text in _strings(meta) + _strings(json.loads((SHIPPED / "nlu-synonyms.json").read_text())):
        assert not text.startswith(("/", "~")) and "site-packages" not in text and ":\\" not in text
    raw = (SHIPPED / "adapter.safetensors").read_bytes()
    (length,) = struct.unpack("<Q", raw[:8])
    header = json.loads(raw[8 : 8 + length])
    dtypes = {v["dtype"] for k, v in header.items() if k != "__metadata__"}
    assert dtypes == {"F16"}
    assert any(k.endswith(".lora_A") for k in header) and "intent_head.weight" in header
    # the figures of docs/nlu.md (measured when the model was trained)
    test = meta["metrics"]["test"]
    assert test["intent_accuracy"] >= 0.97 and test["slot_f1"] >= 0.95


def test_wheel_package_data_names_the_shipped_model() -> None:
    import tomllib

    root = Path(__file__).resolve().parents[2]
    config = tomllib.loads((root / "pyproject.toml").read_text())
    patterns = config["tool"]["setuptools"]["package-data"]["skillc.compiler.frontends.nlu.lang.en"]
    for path in SHIPPED.iterdir():
        assert any(path.match(f"*/{p}") or path.match(p) for p in patterns), path.name


@needs_torch
def test_a_fresh_home_parses_with_the_shipped_model(tmp_path: Path) -> None:
    """`skillc nlu parse` as a new user runs it: nothing trained, network off."""
    code = "import sys\nfrom skillc.compiler.apps.cli import main\nsys.argv = ['skillc'] + sys.argv[1:]\nmain()\n"
    env = {**os.environ, **OFFLINE, "SKILLC_HOME": str(tmp_path / "fresh")}
    texts = ["pick up the sim card", "transfer the FFC to the platform", "that's it", "move up"]
    run = subprocess.run([sys.executable, "-c", code, "nlu", "parse", *texts],
                         capture_output=True, text=True, env=env, timeout=180)
    assert run.returncode == 0, run.stderr
    got = [json.loads(line) for line in run.stdout.splitlines()]
    assert [(g["intent"], g["slots"]) for g in got] == [
        ("instruction", {"skill": "pick up", "object": "sim card"}),
        ("instruction", {"skill": "transfer", "object": "FFC", "destination": "platform"}),
        ("completion", {}),
        ("instruction", {"skill": "move", "direction": "up"}),
    ]
    assert not (tmp_path / "fresh").exists(), "loading must not write to $SKILLC_HOME"


@pytest.fixture(scope="module")
def shipped_parser():  # type: ignore[no-untyped-def]
    from skillc.compiler.frontends.nlu import load_parser

    return load_parser(SHIPPED)


@needs_torch
def test_shipped_model_quality(shipped_parser) -> None:  # type: ignore[no-untyped-def]
    """The bar of docs/nlu.md on the generated test split and the hand-written set."""
    from skillc.compiler.frontends.nlu.data import generate
    from skillc.compiler.frontends.nlu.metrics import evaluate

    assert shipped_parser.directory == SHIPPED
    test = generate(int(shipped_parser.meta["data"]["seed"])).test
    report = evaluate(test, shipped_parser.parse_many([e.text for e in test]))
    assert report.intent_accuracy >= 0.97 and report.slot_f1 >= 0.95
    recorded = shipped_parser.meta["metrics"]["test"]
    assert abs(report.intent_accuracy - recorded["intent_accuracy"]) < 0.005
    rows = [json.loads(line) for line in get_language("en").robustness_set.read_text().splitlines()
            if line.strip() and not line.startswith("#")]
    parses = shipped_parser.parse_many([r["text"] for r in rows])
    right = sum(p.intent == r["intent"] and p.slots == r["slots"] for r, p in zip(rows, parses, strict=True))
    assert right >= 73, f"{right}/{len(rows)} on the robustness set (the full fine-tune gets 73)"


@needs_torch
def test_shipped_synonym_calibration_is_the_default() -> None:
    from skillc.compiler.frontends.nlu import load_synonym_model

    saved = json.loads((SHIPPED / "nlu-synonyms.json").read_text())
    syn = load_synonym_model()
    assert (syn.layer, syn.threshold) == (saved["layer"], saved["threshold"])
    assert syn.match("grab the sim card", "grab", ["pick", "push"]) == "pick"
