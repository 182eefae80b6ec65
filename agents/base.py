"""The one interface every policy implements, and what a policy may know of the env."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from washenv.params import MachineParams


@dataclass(frozen=True)
class PolicyContext:
    """What a policy is told at reset: the observation layout and the machine's design
    parameters (what an engineer tuning a controller would know), never the state."""

    observation_names: tuple[str, ...]
    signal_scales: dict[str, float]
    params: MachineParams
    imu_period: float
    control_period: float
    per_side: bool = False

    def index(self, name: str) -> int:
        try:
            return self.observation_names.index(name)
        except ValueError:
            raise ValueError(f"observation {name!r} is not in this env's observation; "
                             f"available: {list(self.observation_names)}") from None

    @classmethod
    def from_env(cls, env: Any) -> PolicyContext:
        from washenv.envs.spin_cycle_v0 import SIGNAL_SCALES

        u = env.unwrapped
        return cls(tuple(u.observation_names), dict(SIGNAL_SCALES), u.params,
                   u.config.imu_period, u.config.control_period, u.config.per_side)


class Policy(Protocol):
    name: str

    def reset(self, seed: int | None, context: PolicyContext) -> None: ...

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any: ...
