"""Goldens of failure explanations (``skillc run`` on FAILURE) and their replay by ``skillc explain``.

Each case is ``tests/golden/explain/NAME.skill`` or ``NAME.xml``, with ``NAME.outcomes``
(the scripted world) or ``NAME.options`` (one ``KEY=VALUE`` per line: the assembly
cell).  ``NAME.txt`` is the expected explanation; ``pytest --update-goldens``
rewrites it.  ``skillc explain`` must print the same text from the run's trace (with
the source map for a .skill file, the XML file for an .xml one); from a ``.btlog``,
the same frames.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.cli import cli
from skillc.compiler.apps.explain import explain_command
from skillc.compiler.apps.run import run_command

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden" / "explain"
CASES = sorted(p for p in GOLDEN.iterdir() if p.suffix in (".skill", ".xml"))
HAS_SIM = importlib.util.find_spec("mujoco") is not None


def _world_args(case: Path) -> list[str]:
    outcomes = case.with_suffix(".outcomes")
    if outcomes.exists():
        return ["--world", "scripted", "--outcomes", str(outcomes.relative_to(ROOT))]
    options = case.with_suffix(".options").read_text().split() if case.with_suffix(
        ".options").exists() else []
    return ["--world", "assembly", *(a for o in options for a in ("--option", o))]


def _stdlib_shown() -> list[str]:
    """How the installed stdlib folder can appear in a frame (editable or not, in the repo or not)."""
    import skillc.stdlib_skills

    folder = Path(next(iter(skillc.stdlib_skills.__path__))).resolve()
    shown = [str(folder)]
    if folder.is_relative_to(ROOT):
        shown.insert(0, str(folder.relative_to(ROOT)))
    return shown


def _explanation(stderr: str) -> str:
    # the goldens name the stdlib as the repository's folder, wherever skillc is installed
    for shown in _stdlib_shown():
        stderr = stderr.replace(f"  at {shown}/", "  at stdlib_skills/")
    lines = stderr.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("why "))
    end = start + 1
    while end < len(lines) and lines[end].startswith("  at "):
        end += 1
    return "\n".join(lines[start:end]) + "\n"


def _needs_sim(case: Path) -> None:
    if "--world" in (args := _world_args(case)) and "assembly" in args and not HAS_SIM:
        pytest.skip("the assembly world needs the sim extra")


@pytest.mark.parametrize("case", CASES, ids=lambda p: p.stem)
def test_explanation(case: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                     update_goldens: bool) -> None:
    _needs_sim(case)
    monkeypatch.chdir(ROOT)  # the goldens hold paths relative to the repository
    rel = str(case.relative_to(ROOT))
    trace = tmp_path / "run.jsonl"
    result = CliRunner().invoke(run_command, [rel, *_world_args(case), "--trace", str(trace)])
    assert result.exit_code == 1, result.output
    text = _explanation(result.stderr)
    expected = case.with_suffix(".txt")
    if update_goldens:
        expected.write_text(text)
    assert expected.exists(), f"missing golden {expected.name}: run pytest --update-goldens"
    assert text == expected.read_text()
    untraced = CliRunner().invoke(run_command, [rel, *_world_args(case)])  # run again, traced
    assert _explanation(untraced.stderr) == text
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    assert all("uid" in r for r in records if "node" in r)
    # the same chain from the recorded trace
    if case.suffix == ".skill":
        smap = tmp_path / "out.map.json"
        compiled = CliRunner().invoke(cli, ["compile", rel, "--source-map", str(smap),
                                            "-o", str(tmp_path / "out.xml")])
        assert compiled.exit_code == 0, compiled.output
        where = ["--map", str(smap)]
    else:
        where = ["--tree", rel]
    replay = CliRunner().invoke(explain_command, [str(trace), *where])
    assert replay.exit_code == 0, replay.output
    assert _explanation(replay.stdout) == text


def _frames(text: str) -> list[str]:
    return [line.split("  -- ")[0] for line in text.splitlines()[1:]]


@pytest.mark.parametrize("name", ["sequence", "subtree"])
def test_explain_btlog(name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A FileLogger2 log (what BT.CPP writes) gives the same frames through the source map."""
    monkeypatch.chdir(ROOT)
    case = GOLDEN / f"{name}.skill"
    rel = str(case.relative_to(ROOT))
    log = tmp_path / "run.btlog"
    result = CliRunner().invoke(run_command, [rel, *_world_args(case), "--btlog", str(log)])
    assert result.exit_code == 1, result.output
    smap = tmp_path / "out.map.json"
    compiled = CliRunner().invoke(cli, ["compile", rel, "--source-map", str(smap),
                                        "-o", str(tmp_path / "out.xml")])
    assert compiled.exit_code == 0, compiled.output
    replay = CliRunner().invoke(explain_command, [str(log), "--map", str(smap)])
    assert replay.exit_code == 0, replay.output
    assert _frames(_explanation(replay.stdout)) == _frames(_explanation(result.stderr))


def test_explain_success_and_usage(tmp_path: Path) -> None:
    trace = tmp_path / "ok.jsonl"
    trace.write_text('{"tick": 1, "node": "a", "status": "SUCCESS", "inputs": {}, "uid": 1}\n'
                     '{"result": "SUCCESS"}\n')
    ok = CliRunner().invoke(explain_command, [str(trace)])
    assert ok.exit_code == 0 and "nothing to explain" in ok.stdout
    trace.write_text('{"tick": 1, "node": "a", "status": "FAILURE", "inputs": {}, "uid": 1}\n'
                     '{"result": "FAILURE"}\n')
    usage = CliRunner().invoke(explain_command, [str(trace)])
    assert usage.exit_code == 2 and "--map" in usage.output
    bad = tmp_path / "bad.btlog"
    bad.write_bytes(b"not a log")
    refused = CliRunner().invoke(explain_command, [str(bad)])
    assert refused.exit_code == 1 and "FileLogger2" in refused.output
