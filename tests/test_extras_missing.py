"""Every command whose extra is missing says so in one line and exits 1 (issue 10, item 3).

Each command runs in a subprocess in which the optional packages cannot be
imported: a meta-path finder raises ``ModuleNotFoundError`` for them, as a
plain ``pip install skillc`` would.  The commands of the base install must still
work there.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"

HIDDEN = (
    "numpy", "scipy", "torch", "transformers", "tokenizers", "safetensors", "peft", "mujoco",
    "metaworld", "gymnasium", "sklearn", "pyeda", "ray", "matplotlib", "tqdm", "pygls",
    "graphviz",
)
"""Every package of an extra (and what they pull in)."""

WRAPPER = f"""
import sys

class HideExtras:
    def find_spec(self, name, path=None, target=None):
        if name.partition(".")[0] in {HIDDEN!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
        return None

sys.meta_path.insert(0, HideExtras())
sys.argv = ["skillc", *sys.argv[1:]]
from skillc.compiler.apps.cli import main
main()
"""


def skillc_without_extras(*args: str | Path, cwd: Path) -> subprocess.CompletedProcess[str]:
    """Run `skillc ARGS` with every optional package hidden."""
    return subprocess.run(
        [sys.executable, "-c", WRAPPER, *map(str, args)],
        capture_output=True, text=True, timeout=300, cwd=cwd, stdin=subprocess.DEVNULL,
    )


SIM_CARD = EXAMPLES / "sim_card.skill"
DRAWER = EXAMPLES / "metaworld" / "drawer_open.skill"
FLIP = EXAMPLES / "demos" / "flip.jsonl"
FLIP_LEARNED = EXAMPLES / "demos" / "flip_learned.skill"
DIALOGUE = EXAMPLES / "dialogues" / "task1.txt"

NEEDS_AN_EXTRA = [
    (("learn", FLIP), "learn", ("scikit-learn", "pyeda")),
    (("learn", FLIP, "--minimizer", "none"), "learn", ("scikit-learn",)),
    (("demo", "record", "--world", "assembly", "--teacher", "flip", "-o", "demos.jsonl"), "sim",
     ("mujoco",)),
    (("demo", "record", "--world", "metaworld:drawer-open", "--teacher", "policy",
      "-o", "demos.jsonl"), "sim", ("metaworld",)),
    (("demo", "eval", FLIP_LEARNED, "--world", "assembly", "--seeds", "0"), "sim", ("mujoco",)),
    (("run", SIM_CARD, "--world", "assembly"), "sim", ("mujoco",)),
    (("run", DRAWER, "--world", "metaworld:drawer-open"), "sim", ("metaworld",)),
    (("compile", "-O2", SIM_CARD), "learn", ("pyeda",)),
    (("run", SIM_CARD, "--world", "scripted", "-O2"), "learn", ("pyeda",)),
    (("nlu", "parse", "pick up the sim card"), "nlu", ()),
    (("nlu", "synonym", "grab the sim card", "--skill", "grab", "--candidate", "pick"), "nlu",
     ()),
    (("nlu", "eval"), "nlu", ()),
    (("nlu", "train"), "nlu", ()),
    (("teach", "--script", DIALOGUE, "--library", "lib"), "nlu", ()),
    (("teach", "--script", DIALOGUE, "--world", "scripted", "--library", "lib"), "nlu", ()),
    (("eval", EXAMPLES / "sweeps" / "learned.toml", "-o", "results.jsonl"), "eval", ("ray",)),
]


@pytest.mark.parametrize(("args", "extra", "packages"), NEEDS_AN_EXTRA,
                         ids=lambda v: " ".join(map(str, v)) if isinstance(v, tuple) else None)
def test_a_missing_extra_is_one_line_naming_it(
    args: tuple[str | Path, ...], extra: str, packages: tuple[str, ...], tmp_path: Path
) -> None:
    proc = skillc_without_extras(*args, cwd=tmp_path)
    assert "Traceback" not in proc.stderr + proc.stdout, proc.stderr
    assert proc.returncode == 1, proc.stderr
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, proc.stderr
    assert f"'skillc[{extra}" in lines[0] or f"skillc[{extra}]" in lines[0], lines[0]
    assert "pip install" in lines[0]
    for package in packages:
        assert package in lines[0], lines[0]
    assert list(tmp_path.iterdir()) == [], "a command that cannot run must write nothing"


def test_the_message_names_every_extra_the_command_needs(tmp_path: Path) -> None:
    proc = skillc_without_extras("teach", "--script", DIALOGUE, "--library", "lib", cwd=tmp_path)
    assert proc.stderr.strip().endswith("pip install 'skillc[nlu,sim]'"), proc.stderr
    proc = skillc_without_extras("learn", FLIP, cwd=tmp_path)
    assert proc.stderr.strip() == (
        "skillc learn: needs numpy, scikit-learn and pyeda: pip install 'skillc[learn]'"
    )


@pytest.mark.parametrize("args", [
    ("--help",),
    ("check", SIM_CARD),
    ("compile", SIM_CARD),
    ("compile", "-O1", SIM_CARD),
    ("fmt", SIM_CARD),
    ("lib", SIM_CARD),
    ("run", SIM_CARD, "--world", "scripted"),
    ("demo", "check", FLIP),
    ("learn", "--help"),
    ("demo", "record", "--help"),
    ("nlu", "--help"),
    ("teach", "--help"),
    ("eval", "--help"),
], ids=lambda v: " ".join(map(str, v)))
def test_the_base_install_runs_without_any_extra(args: tuple[str | Path, ...],
                                                 tmp_path: Path) -> None:
    proc = skillc_without_extras(*args, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr


def test_extras_helper_message() -> None:
    from skillc.compiler.apps.extras import MissingExtra, require

    require("x", "learn", ("sys", "os"))  # present: nothing happens
    with pytest.raises(MissingExtra) as info:
        require("demo record", {"sim": ("os", "no_such_module_a"), "learn": ("sys",)})
    assert info.value.format_message() == (
        "skillc demo record: needs no_such_module_a: pip install 'skillc[sim]'"
    )
    assert info.value.exit_code == 1
