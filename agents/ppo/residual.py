"""Residual PPO: the network picks a correction to a speed schedule's level, not the
level itself (residual reinforcement learning: Johannink et al., ICRA 2019; Silver et
al., arXiv:1812.06298).

The base is a speed schedule (:class:`washenv_agents.baselines.ScheduleLevel`, latency
compensation included), e.g. ``schedule:tuned``'s spec. Action ``a`` in ``0 .. 2*span``
is the offset ``a - span``, and the level sent to the dampers is ``clip(base + offset,
0, 11)``. An untrained network therefore behaves like the schedule give or take
``span`` levels (exactly like it with a ``zero_logit`` of 1 or more), and what it learns
is where and for which load to leave it.

One :class:`ResidualMap` serves training (:class:`ResidualActions`, the gym wrapper the
vectorised env steps) and evaluation (the exported policy, :mod:`washenv_agents.ppo.network`):
both compute the same level from the same observation, one call per step.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from washenv.params import N_LEVELS
from washenv.policy import PolicyContext
from washenv_agents.baselines import SCHEDULE_GRAMMAR, ScheduleLevel, parse_schedule

RESIDUAL_KEYS = ("base", "span")
RESIDUAL_OPTIONAL = ("zero_logit",)
MAX_ZERO_LOGIT = 20.0


@dataclass(frozen=True)
class ResidualSpec:
    """``residual:`` of a training config and of a ``model.json``: the base schedule's
    spec, the largest offset either way, and the logit added to the zero offset when a
    run starts.

    SB3 initialises the action head near zero, so without ``zero_logit`` the untrained
    policy's most likely offset is arbitrary and its sampled offsets uniform: the run
    starts from a perturbed base, not the base. ``zero_logit = b`` makes the base the
    untrained policy's choice and keeps exploring with probability ``2 span / (e^b + 2
    span)`` a step (the residual analogue of initialising a continuous residual at zero).
    """

    base: str
    span: int
    zero_logit: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.base, str) or not self.base.startswith("schedule:") \
                or self.base == "schedule:tuned":
            raise ValueError(f"residual.base = {self.base!r}: must be an explicit schedule "
                             f"spec (not 'schedule:tuned', so that a model keeps its base "
                             f"when the tuned file changes); {SCHEDULE_GRAMMAR}")
        try:
            parse_schedule(self.base)
        except ValueError as exc:
            raise ValueError(f"residual.base = {self.base!r}: {exc}") from None
        if isinstance(self.span, bool) or not isinstance(self.span, int) \
                or not 1 <= self.span <= N_LEVELS - 1:
            raise ValueError(f"residual.span = {self.span!r}: must be an integer in "
                             f"[1, {N_LEVELS - 1}]")
        if isinstance(self.zero_logit, bool) or not isinstance(self.zero_logit, int | float) \
                or not 0.0 <= self.zero_logit <= MAX_ZERO_LOGIT:
            raise ValueError(f"residual.zero_logit = {self.zero_logit!r}: must be a number "
                             f"in [0, {MAX_ZERO_LOGIT:g}]")

    @property
    def n_actions(self) -> int:
        return 2 * self.span + 1

    @classmethod
    def from_mapping(cls, data: Any) -> ResidualSpec:
        if not isinstance(data, Mapping):
            raise ValueError(f"residual = {data!r}: must be a mapping with keys "
                             f"{list(RESIDUAL_KEYS)}")
        if not set(RESIDUAL_KEYS) <= set(data) <= set(RESIDUAL_KEYS + RESIDUAL_OPTIONAL):
            raise ValueError(f"residual: keys {sorted(map(str, data))}; must be "
                             f"{list(RESIDUAL_KEYS)}, "
                             f"optionally {list(RESIDUAL_OPTIONAL)}")
        return cls(base=data["base"], span=data["span"],
                   zero_logit=data.get("zero_logit", 0.0))

    def favour_zero_offset(self, policy: Any) -> None:
        """Add ``zero_logit`` to the zero offset's logit of an SB3 policy's action head
        (once, when a run starts; a resumed run keeps its trained weights)."""
        import torch

        with torch.no_grad():
            policy.action_net.bias[self.span] += float(self.zero_logit)


class ResidualMap:
    """Offset action -> damper level, around the base schedule."""

    def __init__(self, spec: ResidualSpec) -> None:
        self.spec = spec
        self.schedule = ScheduleLevel.from_spec(spec.base)

    def reset(self, context: PolicyContext) -> None:
        if context.per_side:
            raise ValueError("residual: the base schedule commands one level for both "
                             "dampers; make the env with per_side=False")
        self.schedule.reset(None, context)

    def level(self, obs: np.ndarray, action: Any) -> int:
        """The level for this step; call once per step (the schedule keeps the last
        drum speed for its latency lead)."""
        a = np.asarray(action)
        if a.shape != () or not np.issubdtype(a.dtype, np.integer) \
                or not 0 <= int(a) < self.spec.n_actions:
            raise ValueError(f"residual action {action!r}: must be an integer in "
                             f"[0, {self.spec.n_actions - 1}] (offset = action - "
                             f"{self.spec.span})")
        base = int(self.schedule.act(obs, {}))
        return int(np.clip(base + int(a) - self.spec.span, 0, N_LEVELS - 1))


def residual_actions(env: Any, spec: ResidualSpec) -> Any:
    """``env`` with the offset actions of ``spec`` (a gymnasium wrapper)."""
    import gymnasium as gym

    class ResidualActions(gym.Wrapper):
        """SpinCycle stepped with offsets from the base schedule's level."""

        def __init__(self, inner: Any) -> None:
            super().__init__(inner)
            self.action_space = gym.spaces.Discrete(spec.n_actions)
            self.map = ResidualMap(spec)
            self._obs: np.ndarray | None = None

        def reset(self, **kwargs: Any) -> Any:
            obs, info = self.env.reset(**kwargs)
            self.map.reset(PolicyContext.from_env(self.env))
            self._obs = obs
            return obs, info

        def step(self, action: Any) -> Any:
            if self._obs is None:
                raise RuntimeError("residual: step() before reset()")
            level = self.map.level(self._obs, action)
            obs, reward, terminated, truncated, info = self.env.step(level)
            self._obs = obs
            return obs, reward, terminated, truncated, info

    return ResidualActions(env)
