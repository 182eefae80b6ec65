"""Loading PPO agents (stable-baselines3) as washenv policies.

An SB3 ``.zip`` holds pickled Python objects, so loading one can run code. This loader
only opens one when the caller says it trusts the file (``--trust-model``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from agents.base import PolicyContext


class SB3Policy:
    def __init__(self, model: Any, name: str) -> None:
        self.model = model
        self.name = name

    def reset(self, seed: int | None, context: PolicyContext) -> None:
        n = self.model.observation_space.shape[0]
        if n != len(context.observation_names):
            raise ValueError(f"policy {self.name!r} expects {n} observations, the env gives "
                             f"{len(context.observation_names)}: make the env with the same "
                             "history and raw_imu as in training")

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        action, _ = self.model.predict(obs, deterministic=True)
        return int(action) if np.ndim(action) == 0 else np.asarray(action)


def load_ppo_policy(path: Path, *, trust_model: bool, name: str) -> SB3Policy:
    if not trust_model:
        raise ValueError(f"policy {name!r}: {path} is an SB3 archive, which unpickles Python "
                         "objects and can run code; pass --trust-model (trust_model=True) "
                         "only for a file you trust")
    from stable_baselines3 import PPO

    return SB3Policy(PPO.load(str(path), device="cpu"), name)
