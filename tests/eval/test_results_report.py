"""The results file (atomic lines, torn-line repair, resume keys) and the report (no Ray here)."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner
from skillc.compiler.apps.eval.cli import eval_group
from skillc.compiler.apps.eval.report import (
    command,
    common_failures,
    html_report,
    markdown_report,
    normalise,
    wilson,
)
from skillc.compiler.apps.eval.results import ResultStore, outcome, read_records


def _record(key: str, seed: int, success: bool = True, **extra: Any) -> dict[str, Any]:
    record: dict[str, Any] = {
        "key": key, "sweep": "s", "program": "p", "file": "examples/p.skill", "world": "assembly",
        "variant": "O0", "level": 0, "goals": ["g"], "seed": seed, "options": {}, "nodes": 20,
        "max_ticks": 10000, "status": "ok", "result": "SUCCESS" if success else "FAILURE",
        "success": success, "ticks": 100 + seed, "sim_time": 2.0 + seed / 50,
        "wall_time": 0.1, "worker": "h:1", "attempts": 1, "goal_report": [],
        "failure": None if success else f"goal g: off by {seed}.5 mm",
    }
    record.update(extra)
    return record


def test_store_appends_whole_lines_and_repairs_a_torn_one(tmp_path: Path) -> None:
    path = tmp_path / "r.jsonl"
    with ResultStore(path) as store:
        assert not store.torn and store.records == {}
        store.append(_record("a", 0))
        store.append(_record("b", 1))
    with path.open("ab") as fh:  # what a kill in the middle of a write leaves
        fh.write(b'{"key": "c", "seed": 2, "sta')
    with ResultStore(path) as store:
        assert store.torn
        assert sorted(store.records) == ["a", "b"]
        assert path.read_bytes().endswith(b"}\n")  # cut back to the last whole line
        store.append(_record("c", 2))
    records, bad = read_records(path)
    assert [r["key"] for r in records] == ["a", "b", "c"] and bad == []
    assert all(line.endswith("}") for line in path.read_text().splitlines())


def test_read_records_skips_garbage_and_keeps_the_latest(tmp_path: Path) -> None:
    path = tmp_path / "r.jsonl"
    lines = [json.dumps(_record("a", 0, success=False)), "not json", json.dumps([1]),
             json.dumps(_record("b", 1)), json.dumps(_record("a", 0))]
    path.write_text("\n".join(lines) + "\n")
    records, bad = read_records(path)
    assert bad == [2, 3]
    assert [(r["key"], r["success"]) for r in records] == [("b", True), ("a", True)]


def test_outcome_drops_volatile_fields() -> None:
    a, b = _record("a", 0), _record("a", 0, wall_time=9.0, worker="other:2", attempts=2)
    assert a != b and outcome(a) == outcome(b)


def test_wilson() -> None:
    assert wilson(0, 0) == (0.0, 1.0)
    lo, hi = wilson(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)
    lo, hi = wilson(100, 100)
    assert hi == 1.0 and lo == pytest.approx(0.9630, abs=1e-4)
    assert wilson(0, 100)[0] == 0.0


def test_failures_group_by_their_pattern() -> None:
    records = [_record(str(i), i, success=i % 3 != 0) for i in range(9)]
    records.append(_record("e", 99, success=False, status="error", result=None,
                           failure="timed out after 5 s (tried 2 times)"))
    assert normalise("off by 3.5 mm at tick 12") == "off by N mm at tick N"
    (first, count, example), (second, _, _) = common_failures(records)
    assert (first, count, example["seed"]) == ("goal g: off by N mm", 3, 0)
    assert second == "timed out after N s (tried N times)"


def _records() -> list[dict[str, Any]]:
    records = [_record(f"a{i}", i, success=i != 3) for i in range(6)]
    records += [_record(f"b{i}", i, variant="O2", level=2, nodes=15) for i in range(6)]
    records.append(_record("x", 7, success=False, status="error", result=None, ticks=None,
                           failure="the worker died while running the episode (tried 2 times)"))
    return records


def test_html_report_is_self_contained() -> None:
    page = html_report(_records(), "quick <report>")
    assert page.startswith("<!DOCTYPE html>") and "quick &lt;report&gt;" in page
    links = re.findall(r"""(?:src|href)\s*=\s*["']([^"']*)""", page, re.I)
    assert links and all(link.startswith("data:image/png;base64,") for link in links)
    assert "<script" not in page and "<link" not in page and "url(" not in page
    assert page.count("<img") == 3  # success rates, ticks, wall time
    assert "5/7" in page and "6/6" in page  # an error counts as a failure
    assert "goal g: off by N mm" in page and "skillc run examples/p.skill" in page


def test_markdown_report_and_command() -> None:
    text = markdown_report(_records(), "t")
    rows = [line for line in text.splitlines() if line.startswith("| p |")]
    assert len(rows) == 2
    assert "| p | assembly | O0 | 20 | 5/7 | 71 % |" in rows[0] and "3, 7" in rows[0]
    assert "| 6/6 | 100 % | 61.0–100.0 % | 0 |" in rows[1]
    record = _record("a", 4, level=2, options={"sim_card_face_down": None, "flip_slips": 1,
                                                "missing": ["ffc", "sim_card"]}, max_ticks=20000)
    assert command(record) == (
        "skillc run examples/p.skill --world assembly --seed 4 --goal g --option flip_slips=1 "
        "--option missing=ffc,sim_card --option sim_card_face_down=none -O2 --max-ticks 20000")


def test_report_command(tmp_path: Path) -> None:
    path = tmp_path / "r.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in _records()) + '{"torn')
    runner = CliRunner()
    result = runner.invoke(eval_group, ["report", str(path), "-o", str(tmp_path / "r.html")])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "r.html").read_text().count("<img") == 3
    result = runner.invoke(eval_group, ["report", str(path), "--markdown"])
    assert result.exit_code == 0 and result.output.startswith("# skillc eval: s")
