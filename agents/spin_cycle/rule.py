"""The paper's Table 1 gradient rule (Yalcin & Erol 2015).

From the observation alone: J (eq. 20) of the latest IMU sample and of the one before,
G = (J(t) - J(t - T_s)) / T_s over the sampling period T_s (eq. 21), then the level of
G's interval in Table 1: [0, 50) -> 0, [50, 100) -> 1, ..., [550, 600) -> 11.

Table 1 says nothing for G < 0 or G >= 600. We clamp: G < 0 -> level 0 (J is falling,
keep the stiffest damping, as the paper's uncontrolled machine) and G >= 600 -> level 11
(the table's last interval continued). The level then passes through the actuator
(latency, one level per pulse) like any action. ``bin_width`` (default 50, the paper's)
allows calibrated variants for a machine whose J lives on another scale.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from washenv import metrics
from washenv.params import N_LEVELS
from washenv.policy import PolicyContext

PAPER_BIN_WIDTH = 50.0


def table1_level(g: float, bin_width: float = PAPER_BIN_WIDTH) -> int:
    """The Table 1 level of a gradient G (clamped at both ends, see the module doc)."""
    if not bin_width > 0 or not math.isfinite(bin_width):
        raise ValueError(f"bin_width = {bin_width!r}: must be a positive number")
    if math.isnan(g):
        raise ValueError("G is NaN: the observation is not finite")
    if g < 0:
        return 0
    if g >= N_LEVELS * bin_width:
        return N_LEVELS - 1
    return min(int(g // bin_width), N_LEVELS - 1)


class GradientRule:
    def __init__(self, bin_width: float = PAPER_BIN_WIDTH) -> None:
        table1_level(0.0, bin_width)  # validates
        self.bin_width = float(bin_width)
        self.name = "rule" if bin_width == PAPER_BIN_WIDTH else f"rule:bin={bin_width:g}"

    def reset(self, seed: int | None, context: PolicyContext) -> None:
        c = context
        sig = metrics.SIGNALS
        self._now = [c.index(s) for s in sig]
        try:
            self._prev: list[int] | None = [c.index(f"{s}[t-1]") for s in sig]
            self._period = c.imu_period
        except ValueError:
            self._prev = None  # history 1: difference across control steps instead
            self._period = c.control_period
        self._scales = np.array([c.signal_scales[s] for s in sig])
        self._last_j: float | None = None
        self._per_side = c.per_side

    def _j(self, obs: np.ndarray, idx: list[int]) -> float:
        v = obs[idx] * self._scales
        return metrics.vibration_j(v[:3], v[3:])

    def gradient(self, obs: np.ndarray) -> float:
        j_now = self._j(obs, self._now)
        if self._prev is not None:
            j_prev = self._j(obs, self._prev)
        else:
            j_prev = j_now if self._last_j is None else self._last_j
        self._last_j = j_now
        return metrics.gradient_g(j_now, j_prev, self._period)

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        level = table1_level(self.gradient(obs), self.bin_width)
        return np.array([level, level]) if self._per_side else level
