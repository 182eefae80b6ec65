"""The semi-active dampers and the step motor that sets them: the plant's one actuator.

One motor drives both dampers (the paper's single drive module): a commanded level is
reached one level per pulse at ``step_rate_hz``, starting ``latency_s`` after the command
(the measurement-to-actuation delay). In per-side mode each side has its own target and
moves independently at the same rate.

The damper bank is the one place that knows which modes take the dampers' friction away:
released dampers (``damper.mode = "released"``) have none at any level, and a locked
suspension (``sim.suspension_locked``: the tub welded to the cabinet) exerts none. The
plant takes the force limits of its physics steps from :meth:`DamperDrive.schedule` (the
compiled loop: every step of one ``advance`` at once) or :meth:`DamperDrive.at` (the
interpreted loop: step by step, the same numbers); the paper's walking index (eq. 19)
reads :meth:`DamperDrive.commanded`, the forces the levels ask for, which a locked
suspension still commands.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from washenv.params import N_LEVELS, ActuatorParams, DamperParams, SimParams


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


#: No friction on either side (N; left, right): released dampers, as while settling.
RELEASED: tuple[float, float] = (0.0, 0.0)


class DamperBank:
    """Level -> per-side friction force limit (N), looked up in tables built once."""

    __slots__ = ("_applied_left", "_applied_right", "_commanded_left", "_commanded_right")

    def __init__(self, damper: DamperParams, sim: SimParams) -> None:
        left = tuple(float(f) for f in damper.left_forces)
        right = tuple(float(f) for f in damper.right_forces)
        if damper.mode == "released":
            left = (RELEASED[0],) * len(left)
            right = (RELEASED[1],) * len(right)
        self._commanded_left, self._commanded_right = left, right
        if sim.suspension_locked:
            left = (RELEASED[0],) * len(left)
            right = (RELEASED[1],) * len(right)
        self._applied_left, self._applied_right = left, right

    def applied(self, levels: tuple[int, int]) -> tuple[float, float]:
        """The force limits (left, right) the dampers act with at ``levels``."""
        return self._applied_left[levels[0]], self._applied_right[levels[1]]

    def commanded(self, levels: tuple[int, int]) -> tuple[float, float]:
        """The force limits (left, right) ``levels`` command: Table 1 (or the preset's
        tables) unless the dampers are released."""
        return self._commanded_left[levels[0]], self._commanded_right[levels[1]]


class DamperDrive:
    """The step motor and the damper bank it moves: commands in, each physics step's
    friction force limits out."""

    __slots__ = ("motor", "bank")

    def __init__(self, actuator: ActuatorParams, damper: DamperParams, sim: SimParams) -> None:
        self.motor = StepMotor(actuator)
        self.bank = DamperBank(damper, sim)

    def reset(self, level: int = 0) -> tuple[int, int]:
        """Both sides at ``level``, nothing pending; the levels at time 0."""
        self.motor.reset(level)
        return self.motor.update(0.0)

    def command(self, t: float, left: int, right: int | None = None) -> None:
        self.motor.command(t, left, right)

    def applied(self, levels: tuple[int, int]) -> tuple[float, float]:
        return self.bank.applied(levels)

    def commanded(self, levels: tuple[int, int]) -> tuple[float, float]:
        return self.bank.commanded(levels)

    def at(self, t: float) -> tuple[tuple[int, int], tuple[float, float]]:
        """One physics step's levels, the motor advanced to ``t``, and their force limits."""
        levels = self.motor.update(t)
        return levels, self.bank.applied(levels)

    def schedule(self, t: float, n: int,
                 dt: float) -> tuple[np.ndarray, np.ndarray, list[tuple[int, int]]]:
        """The force limits of the n physics steps from ``t``, and their levels: the motor
        is advanced to each step's start time by :meth:`at`, as the interpreted loop does."""
        if self.motor.idle_through(t + n * dt):
            levels, (f_left, f_right) = self.at(t)
            return np.full(n, f_left), np.full(n, f_right), [levels]
        fl, fr, all_levels = np.empty(n), np.empty(n), []
        for k in range(n):
            levels, (fl[k], fr[k]) = self.at(t)
            all_levels.append(levels)
            t += dt
        return fl, fr, all_levels
