"""SpinCycle's classical baselines: uncontrolled, fixed level, random and resonance-aware
switching. The speed schedule (``schedule:...``) is in :mod:`washenv_agents.damper_schedules`,
which SpinControl's baselines share."""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from washenv.params import N_LEVELS, MachineParams
from washenv.policy import PolicyContext


class FixedLevel:
    """Hold one level. Level 0 held is the paper's "uncontrolled" machine (120/112 N)."""

    def __init__(self, level: int = 0) -> None:
        if isinstance(level, bool) or not isinstance(level, int) or not 0 <= level < N_LEVELS:
            raise ValueError(f"fixed level = {level!r}: must be an integer in [0, {N_LEVELS - 1}]")
        self.level = level
        self.name = "uncontrolled" if level == 0 else f"fixed:{level}"

    def reset(self, seed: int | None, context: PolicyContext) -> None:
        self._per_side = context.per_side

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        return np.array([self.level, self.level]) if self._per_side else self.level


class RandomLevel:
    """A uniformly random level each step, from the seed given at reset."""

    name = "random"

    def reset(self, seed: int | None, context: PolicyContext) -> None:
        self._rng = np.random.default_rng(seed)
        self._per_side = context.per_side

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        if self._per_side:
            return self._rng.integers(0, N_LEVELS, size=2)
        return int(self._rng.integers(0, N_LEVELS))


@functools.lru_cache(maxsize=8)
def resonance_band_rpm(params: MachineParams, margin: float = 0.15) -> tuple[float, float]:
    """Drum speeds (rpm) that excite a rigid-body mode of the suspended unit: from the
    linear model of the plant's own springs, dampers' elements, gasket and masses, widened
    by ``margin`` on both sides."""
    from washenv.loads import LoadSpec
    from washenv.plant import Plant
    from washenv.plant.linear import plant_modes
    from washenv.spin_profiles import SpinProfile

    plant = Plant(params, LoadSpec(), SpinProfile.constant(0.0, 1.0))
    try:
        f = plant_modes(plant).frequencies_hz
    finally:
        plant.close()
    return float(f.min() * 60 * (1 - margin)), float(f.max() * 60 * (1 + margin))


class ResonanceSwitch:
    """Highest force while the drum speed is in the suspension's resonance band, lowest
    outside it (Spelta et al. 2009: skyhook-like switching on the operating speed).

    Below the band the stiff level also holds the tub still during the distribution
    phase; above it the softest level isolates the cabinet from the unbalance force,
    which is then mass-controlled. The switch to soft is brought forward by the time the
    actuator needs to travel from level 0 to 11 (its latency plus 11 pulses), read from
    the drum speed's own rate of change.
    """

    name = "resonance"

    def __init__(self, margin: float = 0.15) -> None:
        if not 0 <= margin < 1:
            raise ValueError(f"resonance margin = {margin!r}: must be in [0, 1)")
        self.margin = margin

    def reset(self, seed: int | None, context: PolicyContext) -> None:
        self._lo, self._hi = resonance_band_rpm(context.params, self.margin)
        a = context.params.actuator
        self._lead_s = a.latency_s + (N_LEVELS - 1) / a.step_rate_hz
        self._rpm_i = context.index("drum_rpm")
        self._last_rpm: float | None = None
        self._dt = context.control_period
        self._per_side = context.per_side

    @property
    def band_rpm(self) -> tuple[float, float]:
        return self._lo, self._hi

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        rpm = float(obs[self._rpm_i]) * 1000.0
        rate = 0.0 if self._last_rpm is None else (rpm - self._last_rpm) / self._dt
        self._last_rpm = rpm
        ahead = rpm + max(rate, 0.0) * self._lead_s
        level = 0 if self._lo <= rpm and ahead <= self._hi else N_LEVELS - 1
        if rpm < self._lo and ahead >= self._lo:
            level = 0  # entering the band soon: stiffen in time
        return np.array([level, level]) if self._per_side else level
