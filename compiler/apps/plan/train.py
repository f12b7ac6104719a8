"""``skillc plan train``: LoRA-tune the local model on synthetic instruction → plan pairs.

The pairs are generated from the library, as BTGenBot-2 generated its
task → tree pairs: every skill and primitive phrased several ways (verb
templates, the skill's own description with its parameters filled in), the
world's symbols under their surface names, multi-step instructions joined with
"then", and the tasks of ``--tasks`` files (their descriptions paraphrased,
alone and composed).  The assembly cell's scene (SIM card face up or down)
is in some prompts; a face-down SIM card turns "assemble the SIM card" into
the flip task.  The prompt is :func:`~.prompt.compact_prompt`, the same one
the local backend uses; the loss is on the answer tokens only.
"""

from __future__ import annotations

import random
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ... import ir
from ...backends.skill_source import format_call
from ...frontends.plan.grammar import plan_callables
from ...typecheck import Scope
from .critic import assembly_scene
from .prompt import compact_prompt

SURFACE: dict[str, tuple[str, ...]] = {
    "ffc": ("FFC", "ffc", "flat cable", "flex cable"),
    "front_camera": ("front camera", "camera"),
    "sim_card": ("SIM card", "sim card", "SIM"),
    "camera_slot": ("camera slot",),
    "ffc_connector": ("FFC connector", "connector"),
    "sim_slot": ("SIM slot", "card slot"),
    "platform": ("platform", "staging platform"),
    "material_box": ("material box", "box"),
    "phone": ("phone",),
}
"""How people name the assembly cell's symbols (others: their name with spaces)."""

VERBS: dict[str, tuple[str, ...]] = {
    "transfer": ("move {0} to {1}", "put {0} on {1}", "place {0} in {1}", "take {0} to {1}",
                 "transfer {0} to {1}", "pick up {0} and drop it at {1}",
                 "bring {0} over to {1}"),
    "MoveTo": ("go to {0}", "move the cup to {0}", "move over {0}"),
    "OpenPump": ("turn the pump on", "open the pump", "start the suction"),
    "ClosePump": ("switch the pump off", "close the pump", "stop the suction"),
    "Flip": ("flip {0}", "turn {0} over"),
    "Move": ("move {0}", "push {0}", "nudge it {0}", "step {0}"),
}
JOIN = (", then ", " and then ", "; then ", ", after that ", " and ")
POLITE = ("", "please ", "can you ", "now ", "I want you to ")


@dataclass(frozen=True)
class Pair:
    """One training example: the prompt and the answer after ``task plan {``."""

    prompt: str
    answer: str


def surface(name: str, rng: random.Random) -> str:
    """A way to say a symbol (with "the" most of the time)."""
    word = rng.choice(SURFACE.get(name, (name.replace("_", " "),)))
    return word if rng.random() < 0.2 else f"the {word}"


def _body_text(body: Sequence[ir.Stmt]) -> str:
    lines = []
    for stmt in body:
        if isinstance(stmt, ir.Call):
            lines.append(f"    {format_call(stmt)}\n")
        elif isinstance(stmt, ir.Retry) and all(isinstance(s, ir.Call) for s in stmt.body):
            calls = " ".join(format_call(s) for s in stmt.body if isinstance(s, ir.Call))
            lines.append(f"    retry({stmt.attempts}) {{ {calls} }}\n")
    return "".join(lines)


def _step(scope: Scope, rng: random.Random) -> tuple[str, str]:
    """A random single call and a phrase for it."""
    from ...frontends.plan.grammar import values_of_type

    c = rng.choice(plan_callables(scope))
    args = []
    for _, t in c.params[: c.required]:
        values = values_of_type(scope, t) or ["0.5"]
        if t == "Object" or t == "Location":
            values = [v for v in values if scope.symbols[v].kind == t.lower()] or values
        args.append(rng.choice(values))
    templates = VERBS.get(c.name) or (c.name.replace("_", " ") + " " + " ".join(
        f"{{{i}}}" for i in range(len(args))),)
    words = [surface(a, rng) if a in scope.symbols else a for a in args]
    phrase = rng.choice(templates).format(*words)
    return phrase, f"    {c.name}({', '.join(args)})\n"


def _task_phrases(task: ir.Skill) -> list[str]:
    text = re.sub(r"\s*\([^)]*\)", "", task.description or task.name.replace("_", " "))
    return [text.rstrip(".")]


def synthetic_pairs(scope: Scope, tasks: Sequence[ir.Skill], count: int,
                    seed: int = 0) -> list[Pair]:
    """``count`` instruction → plan pairs over ``scope`` (see the module docstring)."""
    rng = random.Random(seed)
    flip = next((t for t in tasks if "flip" in t.name.lower()), None)
    pairs: list[Pair] = []
    while len(pairs) < count:
        kind = rng.random()
        scene = None
        if kind < 0.45 and tasks:
            chosen = [rng.choice(tasks) for _ in range(1 if rng.random() < 0.75 else 2)]
            phrases = [_paraphrase(rng.choice(_task_phrases(t)), rng) for t in chosen]
            instruction = rng.choice(JOIN).join(phrases) if len(phrases) > 1 else phrases[0]
            if rng.random() < 0.6:
                face_down = rng.random() < 0.5 or chosen[0] is flip
                scene = assembly_scene(face_down)
                if face_down and flip is not None:
                    chosen = [flip if "sim_card" in t.name else t for t in chosen]
            answer = "".join(_body_text(t.body) for t in chosen)
        else:
            steps = [_step(scope, rng) for _ in range(rng.randint(1, 3))]
            instruction = rng.choice(JOIN).join(p for p, _ in steps)
            instruction = rng.choice(POLITE) + instruction
            answer = "".join(a for _, a in steps)
        pairs.append(Pair(compact_prompt(instruction, scope, scene), answer + "}"))
    return pairs


def _paraphrase(text: str, rng: random.Random) -> str:
    text = rng.choice(POLITE) + (text[0].lower() + text[1:] if rng.random() < 0.5 else text)
    for name, forms in SURFACE.items():
        for form in forms:
            if form in text and rng.random() < 0.5:
                text = text.replace(form, rng.choice(forms), 1)
                break
        del name
    return text


def train(pairs: Sequence[Pair], output: Path, *, threads: int = 1, epochs: int = 2,
          batch: int = 8, lr: float = 1e-3, rank: int = 8, progress: Any = None) -> dict[str, Any]:
    """LoRA on the local model (q/v projections); saves the adapter in ``output``."""
    import torch
    from peft import LoraConfig, get_peft_model

    from .local import PREFIX, chat_ids, load_base

    torch.manual_seed(0)
    model, tok = load_base(threads)
    model = get_peft_model(model, LoraConfig(r=rank, lora_alpha=2 * rank, lora_dropout=0.05,
                                             target_modules=["q_proj", "v_proj"],
                                             task_type="CAUSAL_LM"))
    end = tok.convert_tokens_to_ids("<|im_end|>")
    examples = []
    for pair in pairs:
        prompt = chat_ids(tok, pair.prompt, PREFIX)
        answer = [*tok(pair.answer, add_special_tokens=False)["input_ids"], end]
        examples.append((prompt + answer, [-100] * len(prompt) + answer))
    optimiser = torch.optim.AdamW([p for p in model.parameters() if p.requires_grad], lr=lr)
    pad = tok.pad_token_id if tok.pad_token_id is not None else end
    steps = epochs * ((len(examples) + batch - 1) // batch)
    rng = random.Random(0)
    losses: list[float] = []
    model.train()
    for _ in range(epochs):
        rng.shuffle(examples)
        for i in range(0, len(examples), batch):
            chunk = examples[i : i + batch]
            width = max(len(ids) for ids, _ in chunk)
            ids = torch.tensor([x + [pad] * (width - len(x)) for x, _ in chunk])
            labels = torch.tensor([y + [-100] * (width - len(y)) for _, y in chunk])
            mask = torch.tensor([[1] * len(x) + [0] * (width - len(x)) for x, _ in chunk])
            loss = model(input_ids=ids, attention_mask=mask, labels=labels).loss
            loss.backward()
            optimiser.step()
            optimiser.zero_grad()
            losses.append(float(loss.detach()))
            if progress is not None:
                progress(1, float(loss))
    output.mkdir(parents=True, exist_ok=True)
    model.save_pretrained(str(output))
    size = sum(p.stat().st_size for p in output.rglob("*") if p.is_file())
    return {"pairs": len(pairs), "steps": steps, "first_loss": losses[0] if losses else None,
            "last_loss": losses[-1] if losses else None, "adapter_bytes": size}
