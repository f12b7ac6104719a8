"""End to end with the real NLU: `skillc teach --script` on the example dialogues in the cell.

They use the NLU model and synonym calibration shipped with skillc (the
fixture in conftest.py empties $SKILLC_HOME); skipped, with the reason, when
the nlu extra (torch, transformers) is missing.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.cli import cli
from skillc.compiler.apps.teach import SkillLibrary

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "dialogues"


def _require_model() -> None:
    pytest.importorskip("torch", reason="the nlu extra (torch) is not installed")
    pytest.importorskip("transformers", reason="the nlu extra (transformers) is not installed")
    from skillc.compiler.frontends.nlu import NluError, load_parser

    try:
        load_parser()
    except NluError as exc:
        pytest.fail(f"the shipped NLU model does not load: {exc}")


def _teach(script: Path, library: Path, seed: int, *extra: str) -> tuple[int, str]:
    result = CliRunner().invoke(
        cli,
        [
            "teach",
            "--script",
            str(script),
            "--world",
            "assembly",
            "--library",
            str(library),
            "--seed",
            str(seed),
            *extra,
        ],
    )
    return result.exit_code, result.output


@pytest.mark.sim
@pytest.mark.parametrize("seed", [0, 7])
def test_tasks_1_to_3_in_order(tmp_path: Path, seed: int) -> None:
    pytest.importorskip("mujoco")
    _require_model()
    library = tmp_path / "lib"
    for name, goal in [("task1", "front_camera"), ("task2", "ffc"), ("task3", "sim_card")]:
        code, out = _teach(EXAMPLES / f"{name}.txt", library, seed)
        assert code == 0, out
        assert f"goal {goal}: PASS" in out, out
    taught = {s.name for s in SkillLibrary.open(library).taught()}
    assert taught == {"transfer", "assemble_front_camera", "assemble_ffc", "assemble_sim_card"}


@pytest.mark.sim
def test_all_tasks_in_one_session(tmp_path: Path) -> None:
    pytest.importorskip("mujoco")
    _require_model()
    code, out = _teach(EXAMPLES / "all_tasks.txt", tmp_path / "lib", 1)
    assert code == 0, out
    assert "goal sim_card: PASS" in out


def _subtrees(out: str) -> int:
    match = re.search(r"^stored subtrees: (\d+) \(", out, re.M)
    assert match, out
    return int(match.group(1))


@pytest.mark.sim
def test_synonym_module_stores_fewer_subtrees(tmp_path: Path) -> None:
    pytest.importorskip("mujoco")
    _require_model()
    code_on, out_on = _teach(EXAMPLES / "synonyms_on.txt", tmp_path / "on", 0)
    code_off, out_off = _teach(EXAMPLES / "synonyms_off.txt", tmp_path / "off", 0, "--no-synonyms")
    assert code_on == 0, out_on
    assert code_off == 0, out_off
    assert "Synonymous skills detected" in out_on
    assert _subtrees(out_on) < _subtrees(out_off)
    per_task_on = [int(n) for n in re.findall(r"stored subtrees: (\d+)\]", out_on)]
    per_task_off = [int(n) for n in re.findall(r"stored subtrees: (\d+)\]", out_off)]
    assert per_task_on == [5, 6, 8] and per_task_off == [5, 7, 10]
