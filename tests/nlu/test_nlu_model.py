"""JointBERT end to end on a tiny random encoder: train, save, load, parse, evaluate, CLI."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.cli import cli
from skillc.compiler.frontends.nlu import INTENTS, SLOTS, NluError, Parse, load_parser

from .conftest import needs_torch

pytestmark = needs_torch


def test_model_directory(tiny_model: Path) -> None:
    names = {p.name for p in tiny_model.iterdir()}
    assert {"model.safetensors", "bert_config.json", "nlu.json", "tokenizer.json"} <= names
    meta = json.loads((tiny_model / "nlu.json").read_text())
    assert meta["intents"] == list(INTENTS)
    assert meta["slot_labels"][0] == "O" and len(meta["slot_labels"]) == 1 + 2 * len(SLOTS)
    assert set(meta["metrics"]) == {"dev", "test"}


def test_parse_api(tiny_model: Path) -> None:
    parser = load_parser(tiny_model)
    texts = ["Transfer the FFC to the platform", "that's it", "", "??"]
    parses = parser.parse_many(texts)
    assert [p.text for p in parses] == texts
    for parse in parses:
        assert isinstance(parse, Parse)
        assert parse.intent in INTENTS
        assert set(parse.slots) <= set(SLOTS)
        for span in parse.spans:
            assert parse.text[span.start : span.end] == span.value
    assert parses[2].intent == "unknown" and parses[2].slots == {}
    assert parser.parse(texts[0]) == parses[0]


def test_load_is_deterministic(tiny_model: Path) -> None:
    a = load_parser(tiny_model).parse_many(["move up a bit", "open the pump"])
    b = load_parser(tiny_model).parse_many(["move up a bit", "open the pump"])
    assert a == b and [x.confidence for x in a] == [x.confidence for x in b]


def test_training_is_deterministic(tmp_path: Path) -> None:
    from skillc.compiler.frontends.nlu.data import Dataset, generate
    from skillc.compiler.frontends.nlu.training import TrainConfig, train

    from .conftest import tiny_config

    full = generate(seed=4, size=200)
    small = Dataset(full.train[:64], full.dev[:16], full.test[:16])
    config = TrainConfig(epochs=1, batch_size=16, seed=7, threads=1, max_steps=3)
    for name in ("a", "b"):
        train(small, tmp_path / name, config, encoder=tiny_config(), progress=False,
              evaluate_test=False)
    weights = [(tmp_path / n / "model.safetensors").read_bytes() for n in ("a", "b")]
    assert weights[0] == weights[1]


def test_missing_model(tmp_path: Path) -> None:
    with pytest.raises(NluError, match="run `skillc nlu train` first"):
        load_parser(tmp_path / "none")
    result = CliRunner().invoke(cli, ["nlu", "parse", "--model", str(tmp_path / "none"), "hi"])
    assert result.exit_code == 1
    assert "run `skillc nlu train` first" in result.output


def test_default_location(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Without a trained model and without a shipped one, `parse` says how to train one."""
    from skillc.compiler.frontends.nlu import default_model_dir
    from skillc.compiler.frontends.nlu.language import Language

    monkeypatch.setenv("SKILLC_HOME", str(tmp_path))
    monkeypatch.setattr(Language, "shipped_model", property(lambda _self: tmp_path / "none"))
    assert default_model_dir() == tmp_path / "nlu-model"
    result = CliRunner().invoke(cli, ["nlu", "parse", "hello"])
    assert result.exit_code == 1 and "skillc nlu train" in result.output


def test_lookup_order(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, tiny_model: Path) -> None:
    """--model, else $SKILLC_HOME/nlu-model when it holds a model, else the shipped model."""
    import shutil

    from skillc.compiler.frontends.nlu.paths import find_model_dir, shipped_model_dir

    monkeypatch.setenv("SKILLC_HOME", str(tmp_path))
    shipped = shipped_model_dir("en")
    assert find_model_dir() == shipped
    (tmp_path / "nlu-model").mkdir()  # an empty directory is no model
    assert find_model_dir() == shipped
    shutil.copytree(tiny_model, tmp_path / "nlu-model", dirs_exist_ok=True)
    assert find_model_dir() == tmp_path / "nlu-model"
    assert find_model_dir(tmp_path / "x") == tmp_path / "x"
    result = CliRunner().invoke(cli, ["nlu", "eval", "--split", "dev", "--no-robustness"])
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith(f"model: {tmp_path / 'nlu-model'} (the model trained with")


def test_cli_parse(tiny_model: Path) -> None:
    result = CliRunner().invoke(cli, ["nlu", "parse", "--model", str(tiny_model), "go up", "no"])
    assert result.exit_code == 0, result.output
    lines = [json.loads(line) for line in result.stdout.splitlines()]
    assert [set(obj) for obj in lines] == [{"text", "intent", "slots"}] * 2
    assert lines[0]["text"] == "go up"


def test_cli_eval(tiny_model: Path) -> None:
    result = CliRunner().invoke(cli, ["nlu", "eval", "--model", str(tiny_model), "--json"])
    assert result.exit_code == 0, result.output
    figures = json.loads(result.stdout)
    assert set(figures["test"]) >= {"intent_accuracy", "slot_f1", "sentence_accuracy"}
    assert figures["robustness"]["n"] >= 30


def test_cli_train_tiny(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """`skillc nlu train` end to end (a tiny encoder stands in for MiniLM)."""
    from skillc.compiler.frontends.nlu import model as jb
    from skillc.compiler.frontends.nlu.data import generate, write_dataset

    from .conftest import tiny_config

    data = tmp_path / "data"
    write_dataset(generate(seed=2, size=100), data)
    monkeypatch.setattr(jb.JointBert, "from_encoder",
                        classmethod(lambda cls, _d, n_i, n_s: cls(tiny_config(), n_i, n_s)))
    out = tmp_path / "m"
    result = CliRunner().invoke(cli, ["nlu", "train", "--full", "--data", str(data), "--out", str(out),
                                      "--epochs", "1", "--max-steps", "2", "--quiet"])
    assert result.exit_code == 0, result.output
    assert "intent accuracy" in result.output and (out / "model.safetensors").is_file()
    assert json.loads((out / "nlu.json").read_text())["kind"] == "full"


def _hidden(*modules: str) -> str:
    """A `skillc` entry point with `modules` made unimportable."""
    hide = "".join(f"sys.modules[{m!r}] = None; " for m in modules)
    return f"import sys; {hide}\nfrom skillc.compiler.apps.cli import main\nsys.argv = ['skillc'] + sys.argv[1:]\nmain()\n"


def test_without_the_extra_the_cli_explains() -> None:
    """With the extra missing, `skillc nlu parse` and `train` name it; the rest of the CLI works."""
    env = {**os.environ, "SKILLC_HOME": "/nonexistent"}
    for hidden, command in [(("numpy", "tokenizers"), ["nlu", "parse", "hi"]),
                            (("torch", "transformers"), ["nlu", "train", "--max-steps", "1"])]:
        run = subprocess.run([sys.executable, "-c", _hidden(*hidden), *command],
                             capture_output=True, text=True, env=env, timeout=60)
        assert run.returncode == 1, run.stderr
        assert "install the nlu extra: pip install 'skillc[nlu]'" in run.stderr
        assert f"({hidden[0]} is missing)" in run.stderr
    ok = subprocess.run([sys.executable, "-c", _hidden("numpy", "torch"), "--help"],
                        capture_output=True, text=True, env=env, timeout=60)
    assert ok.returncode == 0 and "nlu" in ok.stdout
