"""Fixtures of the dialogue tests: a fake NLU, libraries in temporary directories."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest
from skillc.compiler.apps.teach import Executor, SkillLibrary, TeachingSession
from skillc.compiler.frontends.dialogue.lang_en import ENGLISH

from .fakes import FakeParser, FakeSynonyms

TASK1 = """assemble the front camera
transfer the front camera to the camera slot
move to the front camera
open the pump
move to the camera slot
close the pump
that's it
that's it"""
TASK2 = """assemble the FFC
transfer the FFC to the platform
transfer the FFC to the FFC connector
that's it"""
TASK3 = """assemble the SIM card
transfer the SIM card to the platform
transfer the SIM card to the SIM slot
move forward
that's it"""

SessionFactory = Callable[..., TeachingSession]


@pytest.fixture(autouse=True)
def _fresh_skillc_home(tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch) -> None:
    """An empty $SKILLC_HOME: `skillc teach` uses the NLU model and synonym calibration
    shipped with skillc, never whatever `skillc nlu train` left in ~/.skillc."""
    monkeypatch.setenv("SKILLC_HOME", str(tmp_path_factory.mktemp("skillc-home")))


@pytest.fixture
def make_session(tmp_path: Path) -> SessionFactory:
    """A session on the fake parser in the scripted world (or another one)."""

    def make(
        world: str = "scripted", synonyms: bool = True, directory: Path | None = None, seed: int = 0
    ) -> TeachingSession:
        library = SkillLibrary.open(directory or tmp_path / "lib")
        return TeachingSession(
            FakeParser(),
            library,
            Executor(world, seed),
            ENGLISH,
            synonyms=FakeSynonyms() if synonyms else None,
        )

    return make


def run_lines(session: TeachingSession, text: str) -> list[str]:
    """Feed each non-blank line; all replies, in order."""
    replies: list[str] = []
    for line in text.splitlines():
        if line.strip():
            replies.extend(session.handle(line.strip()).replies)
    return replies
