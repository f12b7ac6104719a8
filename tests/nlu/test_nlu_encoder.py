"""The real pretrained encoder loads from site-packages with the network off; synonyms work."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.cli import cli
from skillc.compiler.frontends.nlu.language import get_language

from .conftest import needs_torch

pytestmark = needs_torch

OFFLINE = {
    "HF_HUB_OFFLINE": "1",
    "TRANSFORMERS_OFFLINE": "1",
    # any connection attempt would fail fast
    "HTTP_PROXY": "http://127.0.0.1:9", "HTTPS_PROXY": "http://127.0.0.1:9", "NO_PROXY": "",
}


def test_real_encoder_loads_offline(tmp_path: Path) -> None:
    code = """
import json
from skillc.compiler.frontends.nlu import load_synonym_model
from skillc.compiler.frontends.nlu.language import get_language
from skillc.compiler.frontends.nlu.model import JointBert
model = JointBert.from_encoder(get_language('en').encoder_dir(), 5, 9)
syn = load_synonym_model()
scores = syn.scores('grab the sim card', 'grab', ['pick', 'push'])
print(json.dumps({'layers': model.config.num_hidden_layers, 'hidden': model.config.hidden_size,
                  'scores': scores, 'layer': syn.layer, 'threshold': syn.threshold}))
"""
    env = {**os.environ, **OFFLINE, "SKILLC_HOME": str(tmp_path)}
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout.strip().splitlines()[-1])
    assert (out["layers"], out["hidden"]) == (6, 384)
    # a fresh $SKILLC_HOME: the calibration shipped with skillc (not NL2BT's layer 1, 0.465)
    shipped = json.loads(get_language("en").shipped_synonyms.read_text())
    assert (out["layer"], out["threshold"]) == (shipped["layer"], shipped["threshold"])
    assert out["scores"]["pick"] > out["scores"]["push"]


def test_synonym_cli_and_calibration(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SKILLC_HOME", str(tmp_path))
    runner = CliRunner()
    result = runner.invoke(cli, ["nlu", "synonym", "please grab the sim card", "--skill", "grab",
                                 "--candidate", "pick", "--candidate", "OpenPump"])
    assert result.exit_code == 0, result.output
    answer = json.loads(result.stdout)
    assert set(answer["scores"]) == {"pick", "OpenPump"}
    assert answer["match"] in (None, "pick")

    pairs = tmp_path / "pairs.tsv"
    pairs.write_text(
        "instruction\tspan\tcandidate\tlabel\n"
        "grab the sim card\tgrab\tpick\t1\n"
        "grab the sim card\tgrab\tpush\t0\n"
        "carry the ffc to the phone\tcarry\ttransfer\t1\n"
        "carry the ffc to the phone\tcarry\tclean\t0\n"
    )
    result = runner.invoke(cli, ["nlu", "calibrate-synonyms", str(pairs)])
    assert result.exit_code == 0, result.output
    assert "sentence" in result.output and "chosen: layer" in result.output
    saved = json.loads((tmp_path / "nlu-synonyms.json").read_text())
    assert 0 <= saved["layer"] <= 6 and len(saved["per_layer"]) == 8

    bad = runner.invoke(cli, ["nlu", "synonym", "grab it", "--skill", "take", "--candidate", "pick"])
    assert bad.exit_code == 1 and "does not occur" in bad.output
