"""The LoRA adapter form of the model: where the adapters go, and the training defaults.

Imports without torch (the CLI reads the defaults for its ``--help``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

LORA = "lora"

#: The defaults of each form (`skillc nlu train --full` / `--adapter`).
FULL_DEFAULTS: dict[str, float] = {"epochs": 2, "lr": 1.5e-4, "head_lr": 1e-3}
ADAPTER_DEFAULTS: dict[str, float] = {"epochs": 3, "lr": 2e-3, "head_lr": 2e-3}


@dataclass(frozen=True)
class LoraSpec:
    """Where the LoRA adapters go and what else is trained outright.

    `targets` are module-name suffixes of the encoder's ``nn.Linear`` layers
    (peft's ``target_modules``: ``dense`` is the attention output, both feed-forward
    layers and the pooler); `trained` are substrings of the other parameter names
    trained in full (the heads always are).
    """

    r: int = 8
    alpha: int = 16
    dropout: float = 0.1
    targets: tuple[str, ...] = ("query", "key", "value", "dense")
    trained: tuple[str, ...] = ("LayerNorm",)

    @property
    def scaling(self) -> float:
        return self.alpha / self.r

    def as_json(self) -> dict[str, Any]:
        return {"method": LORA, **asdict(self), "targets": list(self.targets),
                "trained": list(self.trained)}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> LoraSpec:
        return cls(r=int(data["r"]), alpha=int(data["alpha"]), dropout=float(data.get("dropout", 0.0)),
                   targets=tuple(data["targets"]), trained=tuple(data.get("trained", ())))
