"""Residual PPO: the network picks a correction to a baseline's action, not the action
itself (residual reinforcement learning: Johannink et al., ICRA 2019; Silver et al.,
arXiv:1812.06298).

Two bases:

- **a speed schedule** (SpinCycle; :class:`washenv_agents.damper_schedules.ScheduleLevel`,
  latency compensation included), e.g. ``schedule:tuned``'s spec. Action ``a`` in
  ``0 .. 2*span`` is the offset ``a - span``, and the level sent to the dampers is
  ``clip(base + offset, 0, 11)``.
- **the firmware** (SpinControl;
  :class:`washenv_agents.spin_control.control_baselines.Firmware` with explicit
  parameters, ``firmware:KEY=VALUE,...``). The action is a pair: the damper offset as
  above (``span`` may be 0: the firmware's dampers), and the drum choice, 0 = the
  firmware's own command, ``1 + c`` = drum command ``c`` instead (SpinControl-v1's
  drum commands: hold, a set-point, redistribute). The firmware sees every observation,
  whatever was chosen, so its measurement and its cap follow what the drum really did.

An untrained network therefore behaves like its base give or take the corrections
(exactly like it with a ``zero_logit`` large enough), and what it learns is where and for
which load to leave it.

One :class:`ResidualMap` serves training (:class:`ResidualActions`, the gym wrapper the
vectorised env steps) and evaluation (the exported policy, :mod:`washenv_agents.ppo.network`):
both compute the same env action from the same observation, one call per step.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from washenv.params import N_LEVELS
from washenv.policy import PolicyContext
from washenv_agents.damper_schedules import SCHEDULE_GRAMMAR, ScheduleLevel, parse_schedule

RESIDUAL_KEYS = ("base", "span")
FIRMWARE_PREFIX = "firmware:"
#: SpinControl-v1's drum commands with its default drive (hold, 14 set-points, redistribute).
N_DRUM_COMMANDS = 16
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
        explicit = ("so that a model keeps its base when the tuned file changes")
        if isinstance(self.base, str) and self.base.startswith(FIRMWARE_PREFIX):
            from washenv_agents.spin_control.control_baselines import FirmwareParams

            try:
                FirmwareParams.from_pairs(self.base[len(FIRMWARE_PREFIX):])
            except ValueError as exc:
                raise ValueError(f"residual.base = {self.base!r}: must be firmware:KEY=VALUE,"
                                 f"... with every parameter explicit ({explicit}): {exc}") \
                    from None
        elif not isinstance(self.base, str) or not self.base.startswith("schedule:") \
                or self.base == "schedule:tuned":
            raise ValueError(f"residual.base = {self.base!r}: must be an explicit schedule "
                             f"spec (not 'schedule:tuned', {explicit}; {SCHEDULE_GRAMMAR}) "
                             "or an explicit firmware:KEY=VALUE,...")
        else:
            try:
                parse_schedule(self.base)
            except ValueError as exc:
                raise ValueError(f"residual.base = {self.base!r}: {exc}") from None
        low = 0 if self.kind == "firmware" else 1
        if isinstance(self.span, bool) or not isinstance(self.span, int) \
                or not low <= self.span <= N_LEVELS - 1:
            raise ValueError(f"residual.span = {self.span!r}: must be an integer in "
                             f"[{low}, {N_LEVELS - 1}]")
        if isinstance(self.zero_logit, bool) or not isinstance(self.zero_logit, int | float) \
                or not 0.0 <= self.zero_logit <= MAX_ZERO_LOGIT:
            raise ValueError(f"residual.zero_logit = {self.zero_logit!r}: must be a number "
                             f"in [0, {MAX_ZERO_LOGIT:g}]")

    @property
    def kind(self) -> str:
        """"schedule" (SpinCycle's dampers) or "firmware" (SpinControl's whole action)."""
        return "firmware" if self.base.startswith(FIRMWARE_PREFIX) else "schedule"

    @property
    def env_id(self) -> str:
        return "washenv/SpinControl-v1" if self.kind == "firmware" else "washenv/SpinCycle-v0"

    @property
    def n_actions(self) -> int:
        """The damper offsets: 2 span + 1."""
        return 2 * self.span + 1

    def action_space(self) -> Any:
        import gymnasium as gym

        if self.kind == "firmware":
            return gym.spaces.MultiDiscrete([self.n_actions, 1 + N_DRUM_COMMANDS])
        return gym.spaces.Discrete(self.n_actions)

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
            if self.kind == "firmware":  # the drum head's logits follow the dampers'
                policy.action_net.bias[self.n_actions] += float(self.zero_logit)


class ResidualMap:
    """Residual action -> the env's action, around the base."""

    def __init__(self, spec: ResidualSpec) -> None:
        self.spec = spec
        self.schedule: ScheduleLevel | None = None
        self.firmware: Any = None
        if spec.kind == "firmware":
            from washenv_agents.spin_control.control_baselines import Firmware, FirmwareParams

            self.firmware = Firmware(FirmwareParams.from_pairs(
                spec.base[len(FIRMWARE_PREFIX):]))
        else:
            self.schedule = ScheduleLevel.from_spec(spec.base)

    def reset(self, context: PolicyContext) -> None:
        if context.per_side:
            raise ValueError("residual: the base commands one level for both dampers; make "
                             "the env with per_side=False")
        if self.firmware is not None:
            if len(context.drum_commands) != N_DRUM_COMMANDS:
                raise ValueError(f"residual.base = {self.spec.base!r}: a firmware residual "
                                 f"picks among {N_DRUM_COMMANDS} drum commands, the env has "
                                 f"{len(context.drum_commands)}: make it with the default "
                                 "drive's set-points")
            if "torque_ripple_rms" not in context.observation_names:
                raise ValueError(f"residual.base = {self.spec.base!r}: a firmware base needs "
                                 "SpinControl-v1's observation (the drive's torque ripple)")
            self.firmware.reset(None, context)
        else:
            assert self.schedule is not None
            self.schedule.reset(None, context)

    def env_action(self, obs: np.ndarray, action: Any) -> Any:
        """The env's action for this step; call once per step (the schedule keeps the
        last drum speed for its latency lead, the firmware its measurement)."""
        a = np.asarray(action)
        if self.firmware is not None:
            if a.shape != (2,) or not np.issubdtype(a.dtype, np.integer) \
                    or not 0 <= int(a[0]) < self.spec.n_actions \
                    or not 0 <= int(a[1]) <= N_DRUM_COMMANDS:
                raise ValueError(f"residual action {action!r}: must be a pair (damper "
                                 f"offset in [0, {self.spec.n_actions - 1}], offset = action - "
                                 f"{self.spec.span}; drum choice in [0, {N_DRUM_COMMANDS}], 0 = "
                                 "the firmware's command)")
            level, command = (int(v) for v in self.firmware.act(obs, {}))
            level = int(np.clip(level + int(a[0]) - self.spec.span, 0, N_LEVELS - 1))
            return np.array([level, command if int(a[1]) == 0 else int(a[1]) - 1])
        if a.shape != () or not np.issubdtype(a.dtype, np.integer) \
                or not 0 <= int(a) < self.spec.n_actions:
            raise ValueError(f"residual action {action!r}: must be an integer in "
                             f"[0, {self.spec.n_actions - 1}] (offset = action - "
                             f"{self.spec.span})")
        assert self.schedule is not None
        base = int(self.schedule.act(obs, {}))
        return int(np.clip(base + int(a) - self.spec.span, 0, N_LEVELS - 1))


def residual_actions(env: Any, spec: ResidualSpec) -> Any:
    """``env`` with the offset actions of ``spec`` (a gymnasium wrapper)."""
    import gymnasium as gym

    class ResidualActions(gym.Wrapper):
        """The env stepped with corrections to its base's actions."""

        def __init__(self, inner: Any) -> None:
            super().__init__(inner)
            self.action_space = spec.action_space()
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
            obs, reward, terminated, truncated, info = self.env.step(
                self.map.env_action(self._obs, action))
            self._obs = obs
            return obs, reward, terminated, truncated, info

    return ResidualActions(env)
