"""The live view: status probe, JSON endpoints, `skillc run --live`, a headless-Chromium screenshot."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import threading
import time
import urllib.request
from pathlib import Path
from typing import Any

import pytest
from skillc.compiler.api import compile_path
from skillc.compiler.apps.teach.liveview import HOST, LiveServer, LiveView, StatusProbe
from skillc.runtime import build_tree, make_world, parse_string, run

REPO = Path(__file__).resolve().parents[2]
SIM_CARD = REPO / "examples" / "sim_card.skill"
OUTCOMES = "at: FAILURE\nmove_to: RUNNING*12 SUCCESS\nopen_pump: RUNNING*3 SUCCESS\n"


def _document(tmp_path: Path) -> tuple[Any, str, Path]:
    result = compile_path(SIM_CARD)
    assert result.xml is not None
    outcomes = tmp_path / "outcomes.txt"
    outcomes.write_text(OUTCOMES)
    return parse_string(result.xml), result.xml, outcomes


def _world(doc: Any, outcomes: Path) -> Any:
    return make_world("scripted", outcomes=outcomes, leaves=doc.declared_leaves())


def _get(url: str) -> Any:
    with urllib.request.urlopen(url, timeout=5) as response:
        return json.load(response)


def test_the_probe_does_not_change_the_run(tmp_path: Path) -> None:
    doc, _, outcomes = _document(tmp_path)
    world = _world(doc, outcomes)
    plain = run(build_tree(doc, world, trace=True), world)
    world = _world(doc, outcomes)
    tree = build_tree(doc, world, trace=True)
    classes = [type(n) for n in tree.nodes()]
    probe = StatusProbe(tree)
    probed = run(tree, world)
    probe.detach()
    assert probed.trace == plain.trace and probed.status == plain.status
    assert [type(n) for n in tree.nodes()] == classes
    assert {"RUNNING", "SUCCESS", "FAILURE"} <= probe.seen
    assert probe.status_of(tree.root) == "SUCCESS"


def test_state_endpoint_shows_statuses_change_during_a_run(tmp_path: Path) -> None:
    doc, xml, outcomes = _document(tmp_path)
    view = LiveView()
    view.set_library(xml, "sim_card.skill")
    view.say("you", "assemble the SIM card")
    with LiveServer(view, port=0) as server:
        assert server.url.startswith(f"http://{HOST}:")
        library = _get(server.url + "api/library")
        assert {"transfer", "sim_card_assembly", "MoveTo"} <= {t["id"] for t in library["trees"]}
        transfer = next(t for t in library["trees"] if t["id"] == "transfer")
        assert transfer["ports"] == ["part", "des"]
        assert [c["type"] for c in transfer["root"]["children"]] == [
            "MoveTo",
            "OpenPump",
            "MoveTo",
            "ClosePump",
        ]
        snapshots: list[dict[str, Any]] = []
        stop = threading.Event()

        def poll() -> None:
            while not stop.is_set():
                state = _get(server.url + "api/state")
                if state["run"] is not None:
                    snapshots.append(state["run"])
                time.sleep(0.03)

        poller = threading.Thread(target=poll)
        poller.start()
        world = _world(doc, outcomes)
        result = view.run(
            build_tree(doc, world), world, label="sim_card_assembly", speed=1.0, document=doc
        )
        time.sleep(0.1)
        stop.set()
        poller.join()
        final = _get(server.url + "api/state")
    assert result.ok
    running = [s for s in snapshots if s["status"] == "RUNNING" and s["statuses"]]
    assert running, "no snapshot was taken while the tree ran"
    assert any("RUNNING" in s["statuses"].values() for s in running)
    ticks = [s["tick"] for s in snapshots]
    assert ticks == sorted(ticks) and ticks[-1] > ticks[0]
    assert final["run"]["status"] == "SUCCESS"
    assert final["run"]["changes"] > running[0]["changes"]
    statuses = final["run"]["statuses"]
    root = final["run"]["structure"]
    assert statuses[root["id"]] == "SUCCESS"
    assert final["history"][-1]["status"] == "SUCCESS"
    assert final["log"] == [{"who": "you", "text": "assemble the SIM card"}]
    # leaves show the values they read (after remapping)
    assert any(v.get("target") == "sim_card" for v in final["run"]["values"].values())


def test_the_page_embeds_the_state_and_needs_no_network() -> None:
    view = LiveView()
    with LiveServer(view, port=0) as server:
        with urllib.request.urlopen(server.url, timeout=5) as response:
            page = response.read().decode()
        with pytest.raises(urllib.error.HTTPError):
            urllib.request.urlopen(server.url + "nope", timeout=5)
    assert "const INITIAL = {" in page
    assert "http://" not in page.split("<script>")[1] and "https://" not in page


def test_skillc_run_live(tmp_path: Path) -> None:
    outcomes = tmp_path / "outcomes.txt"
    outcomes.write_text(OUTCOMES)
    proc = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "from skillc.compiler.apps.cli import main; main()",
            "run",
            str(SIM_CARD),
            "--world",
            "scripted",
            "--outcomes",
            str(outcomes),
            "--live",
            "0",
            "--speed",
            "0.5",
            "--live-linger",
            "0.5",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=REPO,
    )
    assert proc.stderr is not None
    line = proc.stderr.readline()
    assert line.startswith("live view: http://127.0.0.1:"), line
    url = line.split(": ", 1)[1].strip()
    seen: set[str] = set()
    while proc.poll() is None:
        try:
            state = _get(url + "api/state")
        except OSError:
            break
        if state["run"]:
            seen.update(state["run"]["statuses"].values())
        time.sleep(0.05)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    assert "result: SUCCESS" in out
    assert {"RUNNING", "SUCCESS"} <= seen


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


class _GatedWorld:
    """A world whose clock stops after a few ticks until the gate opens (a run caught mid-way)."""

    def __init__(self, world: Any, gate: threading.Event, after: int) -> None:
        self._world, self._gate, self._after, self._ticks = world, gate, after, 0

    def __getattr__(self, name: str) -> Any:
        return getattr(self._world, name)

    def advance(self) -> None:
        self._ticks += 1
        if self._ticks >= self._after:
            self._gate.wait(timeout=60)
        self._world.advance()


@pytest.mark.skipif(
    CHROMIUM is None, reason="chromium is not installed (apt-get install -y chromium)"
)
def test_screenshot_in_headless_chromium(tmp_path: Path) -> None:
    doc, xml, outcomes = _document(tmp_path)
    view = LiveView()
    view.set_library(xml, "sim_card.skill")
    view.say("you", "assemble the SIM card")
    view.say("robot", "Executing the assemble SIM card skill.")
    png = tmp_path / "live.png"
    gate = threading.Event()
    with LiveServer(view, port=0) as server:
        world = _world(doc, outcomes)
        tree = build_tree(doc, world)
        runner = threading.Thread(
            target=view.run,
            args=(tree, _GatedWorld(world, gate, 30)),
            kwargs={"label": "sim_card_assembly", "document": doc, "speed": 1.0},
        )
        runner.start()
        try:
            deadline = time.monotonic() + 10
            while (_get(server.url + "api/state")["run"] or {"tick": 0})["tick"] < 20:
                assert time.monotonic() < deadline
                time.sleep(0.05)
            assert CHROMIUM is not None
            subprocess.run(
                [
                    CHROMIUM,
                    "--headless",
                    "--no-sandbox",
                    "--disable-gpu",
                    "--virtual-time-budget=2000",
                    f"--screenshot={png}",
                    "--window-size=1200,800",
                    server.url,
                ],
                capture_output=True,
                timeout=90,
                check=False,
            )
            during = _get(server.url + "api/state")["run"]
        finally:
            gate.set()
            runner.join()
        after = _get(server.url + "api/state")["run"]
    assert during["status"] == "RUNNING" and "RUNNING" in during["statuses"].values()
    assert after["status"] == "SUCCESS" and after["statuses"] != during["statuses"]
    assert png.exists() and png.stat().st_size > 20_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image_module = pytest.importorskip("PIL.Image")
    with image_module.open(png) as image:
        assert image.size == (1200, 800)
        colours = image.convert("RGB").getcolors(maxcolors=1 << 20)
        assert colours is not None and len(colours) > 50  # a drawn page, not a blank one
        # some rows are tinted in the RUNNING colour (#fff4dc)
        assert any(rgb == (255, 244, 220) for _, rgb in colours)
