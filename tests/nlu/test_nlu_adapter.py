"""The LoRA adapter form: peft for training, a plain merge for loading, fp16 safetensors on disk."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.cli import cli

from .conftest import needs_peft, needs_torch, tiny_config

pytestmark = needs_torch


def _small(seed: int = 4):  # type: ignore[no-untyped-def]
    from skillc.compiler.frontends.nlu.data import Dataset, generate

    full = generate(seed=seed, size=200)
    return Dataset(full.train[:64], full.dev[:16], full.test[:16])


@needs_peft
def test_merge_equals_peft_forward() -> None:
    """W + B·A·alpha/r, as loading does it (in numpy), gives what peft's wrapped layers compute."""
    import torch
    from skillc.compiler.frontends.nlu import model as jb
    from skillc.compiler.frontends.nlu.lora import LoraSpec

    torch.manual_seed(0)
    spec = LoraSpec(r=4, alpha=8, dropout=0.0)
    model = jb.add_lora(jb.JointBert(tiny_config(), 5, 9), spec).eval()
    with torch.no_grad():  # non-zero adapters and trained LayerNorms, exactly representable in fp16
        for param in model.parameters():
            if param.requires_grad:
                param.copy_((param + 0.05 * torch.randn_like(param)).half().float())
    state = jb.adapter_state(model)
    assert all(v.dtype == torch.float16 for v in state.values())
    assert {k.rsplit(".", 1)[-1] for k in state} >= {"lora_A", "lora_B", "weight", "bias"}
    assert not any(".base_layer." in k for k in state)
    merged = jb.as_arrays(model, state, spec)  # numpy, merged as loading merges it
    ids = torch.randint(1000, 3000, (3, 11))
    mask = torch.ones_like(ids)
    mask[1, 7:] = 0  # and padding
    with torch.no_grad():
        expected = model(ids, mask)
    for a, b in zip(expected, merged(ids.numpy(), mask.numpy()), strict=True):
        assert abs(a.numpy() - b).max() < 1e-5


@needs_peft
def test_only_adapters_layernorms_and_heads_train() -> None:
    from skillc.compiler.frontends.nlu import model as jb
    from skillc.compiler.frontends.nlu.lora import LoraSpec

    model = jb.add_lora(jb.JointBert(tiny_config(), 5, 9), LoraSpec())
    names = jb.trainable_names(model)
    assert names and all("lora_" in n or "LayerNorm" in n or "_head." in n for n in names)
    assert any("pooler.dense.lora_A" in n for n in names)


@needs_peft
def test_adapter_training_is_deterministic(tmp_path: Path) -> None:
    from skillc.compiler.frontends.nlu.lora import LoraSpec
    from skillc.compiler.frontends.nlu.training import TrainConfig, train

    config = TrainConfig(epochs=1, batch_size=16, seed=7, threads=1, max_steps=3, lr=2e-3,
                         adapter=LoraSpec(r=4, alpha=8))
    for name in ("a", "b"):
        train(_small(), tmp_path / name, config, encoder=tiny_config(), progress=False,
              evaluate_test=False)
    files = [sorted(p.name for p in (tmp_path / n).iterdir()) for n in ("a", "b")]
    assert files[0] == files[1] == ["adapter.safetensors", "nlu.json"]
    weights = [(tmp_path / n / "adapter.safetensors").read_bytes() for n in ("a", "b")]
    assert weights[0] == weights[1]


@needs_peft
def test_adapter_on_the_real_encoder_round_trips(tmp_path: Path) -> None:
    """Saved, then loaded onto the pretrained encoder from site-packages: the same figures."""
    from skillc.compiler.frontends.nlu import load_parser
    from skillc.compiler.frontends.nlu.lora import LoraSpec
    from skillc.compiler.frontends.nlu.metrics import evaluate
    from skillc.compiler.frontends.nlu.training import TrainConfig, train

    data = _small(5)
    out = tmp_path / "m"
    (out).mkdir()
    (out / "model.safetensors").write_bytes(b"stale")  # a full model's files are replaced
    config = TrainConfig(epochs=1, batch_size=16, seed=0, threads=1, max_steps=2,
                         adapter=LoraSpec(r=2, alpha=4))
    result = train(data, out, config, progress=False, evaluate_test=False)
    assert sorted(p.name for p in out.iterdir()) == ["adapter.safetensors", "nlu.json"]
    meta = json.loads((out / "nlu.json").read_text())
    assert meta["kind"] == "lora" and meta["encoder"]["name"].startswith("all-MiniLM-L6-v2")
    assert len(meta["encoder"]["fingerprint"]["sha256"]) == 64
    parser = load_parser(out)
    again = evaluate(data.dev, parser.parse_many([e.text for e in data.dev]))
    assert again.as_json() == result.dev.as_json()


def test_a_different_encoder_is_refused(tmp_path: Path) -> None:
    from skillc.compiler.frontends.nlu import NluError, load_parser
    from skillc.compiler.frontends.nlu.language import get_language

    shutil.copytree(get_language("en").shipped_model, tmp_path / "m")
    meta = json.loads((tmp_path / "m" / "nlu.json").read_text())
    meta["encoder"]["fingerprint"]["sha256"] = "0" * 64
    (tmp_path / "m" / "nlu.json").write_text(json.dumps(meta))
    with pytest.raises(NluError, match="differs from the one the adapter was trained on"):
        load_parser(tmp_path / "m")


@needs_peft
def test_cli_train_adapter_is_the_default(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from skillc.compiler.frontends.nlu import model as jb
    from skillc.compiler.frontends.nlu.data import generate, write_dataset

    data = tmp_path / "data"
    write_dataset(generate(seed=2, size=100), data)
    monkeypatch.setattr(jb.JointBert, "from_encoder",
                        classmethod(lambda cls, _d, n_i, n_s: cls(tiny_config(), n_i, n_s)))
    out = tmp_path / "m"
    result = CliRunner().invoke(cli, ["nlu", "train", "--data", str(data), "--out", str(out),
                                      "--epochs", "1", "--max-steps", "2", "--rank", "2",
                                      "--threads", "1", "--quiet"])
    assert result.exit_code == 0, result.output
    assert "LoRA adapter" in result.output and "intent accuracy" in result.output
    assert sorted(p.name for p in out.iterdir()) == ["adapter.safetensors", "nlu.json"]
    meta = json.loads((out / "nlu.json").read_text())
    assert meta["adapter"]["r"] == 2 and meta["train"]["threads"] == 1
    assert meta["data"]["source"] == "files"
    help_text = CliRunner().invoke(cli, ["nlu", "train", "--help"]).output
    assert "--adapter / --full" in help_text
