"""The step motor that moves the dampers' bracelets.

One motor drives both dampers (the paper's single drive module): a commanded level is
reached one level per pulse at ``step_rate_hz``, starting ``latency_s`` after the command
(the measurement-to-actuation delay). In per-side mode each side has its own target and
moves independently at the same rate.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from washenv.params import N_LEVELS, ActuatorParams


def validate_level(value: object, name: str = "level") -> int:
    """Return ``value`` as an int level, or raise ValueError naming what is allowed."""
    if isinstance(value, np.integer):  # gymnasium spaces sample numpy integers
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{name} = {value!r}: must be an integer level in [0, {N_LEVELS - 1}]")
    if not 0 <= value < N_LEVELS:
        raise ValueError(f"{name} = {value}: must be in [0, {N_LEVELS - 1}]")
    return value


class StepMotor:
    """Levels (left, right) as a function of time, given time-stamped commands."""

    def __init__(self, params: ActuatorParams, initial_level: int = 0) -> None:
        self.params = params
        self.step_period = 1.0 / params.step_rate_hz
        self.reset(initial_level)

    def reset(self, level: int = 0) -> None:
        level = validate_level(level)
        self.level = [level, level]
        self.target = [level, level]
        self._pending: deque[tuple[float, int, int]] = deque()
        self._next_step_time = [0.0, 0.0]
        self.pulses = 0

    def command(self, t: float, left: int, right: int | None = None) -> None:
        """Command a target level at time ``t``; it starts to act at ``t + latency``."""
        left = validate_level(left, "action" if right is None else "action[0]")
        if right is None:
            right = left
        else:
            right = validate_level(right, "action[1]")
            if not self.params.per_side and right != left:
                raise ValueError(f"action = ({left}, {right}): per-side levels need "
                                 "actuator.per_side = true")
        self._pending.append((t + self.params.latency_s, left, right))

    def idle_through(self, t_end: float) -> bool:
        """True when the levels cannot change before ``t_end``: both sides at their
        targets, and every command acting by then asks for those same targets (a
        controller that repeats its level each step leaves the motor idle)."""
        if self.level != self.target:
            return False
        target = (self.target[0], self.target[1])
        for t_act, left, right in self._pending:
            if t_act > t_end + 1e-12:
                break
            if (left, right) != target:
                return False
        return True

    def update(self, t: float) -> tuple[int, int]:
        """Advance the motor to time ``t`` and return the current (left, right) levels."""
        pending = self._pending
        while pending and pending[0][0] <= t + 1e-12:
            t_act, left, right = pending.popleft()
            for side, tgt in ((0, left), (1, right)):
                if tgt != self.target[side]:
                    if self.target[side] == self.level[side]:
                        # The motor was idle: the first pulse goes out at once.
                        self._next_step_time[side] = t_act
                    self.target[side] = tgt
        for side in (0, 1):
            while self.level[side] != self.target[side] and self._next_step_time[side] <= t + 1e-12:
                self.level[side] += 1 if self.target[side] > self.level[side] else -1
                self._next_step_time[side] += self.step_period
                if self.params.per_side or side == 0:  # one motor pulse moves both sides
                    self.pulses += 1
        return self.level[0], self.level[1]
