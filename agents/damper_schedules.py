"""The damper schedule both tasks' baselines use: the level as a piecewise-constant
function of the observed drum speed (``schedule:L0@R1,L1@R2,...,Ln``), with each
breakpoint crossed early by the step motor's travel time.

SpinCycle ranks it as a baseline (``schedule:tuned``); SpinControl's plans and firmware
set their dampers with it, and a PPO residual can take it as its base.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from washenv.params import N_LEVELS
from washenv.policy import PolicyContext

SCHEDULE_GRAMMAR = ("'schedule:L0@R1,L1@R2,...,Ln': level L0 below R1 rpm, L1 from R1 to R2, "
                    f"..., Ln above Rn; levels integers 0..{N_LEVELS - 1}, breakpoints "
                    "positive rpm, strictly increasing (e.g. 'schedule:0@300,11')")


def parse_schedule(spec: str) -> tuple[tuple[int, ...], tuple[float, ...]]:
    """``"schedule:L0@R1,L1@R2,L2"`` (or the part after ``schedule:``) -> (levels,
    breakpoints): n + 1 levels and n strictly increasing breakpoints (rpm), n >= 0.
    ValueError names the spec and the grammar."""
    if not isinstance(spec, str):
        raise ValueError(f"schedule {spec!r}: must be a string; {SCHEDULE_GRAMMAR}")
    body = spec[len("schedule:"):] if spec.startswith("schedule:") else spec

    def bad(why: str) -> ValueError:
        return ValueError(f"schedule {spec!r}: {why}; {SCHEDULE_GRAMMAR}")

    if not body.strip():
        raise bad("no pieces")
    levels: list[int] = []
    breaks: list[float] = []
    pieces = body.split(",")
    for i, piece in enumerate(pieces):
        last = i == len(pieces) - 1
        level_s, at, rpm_s = piece.strip().partition("@")
        if last and at:
            raise bad(f"the last piece {piece.strip()!r} must be a bare level (no '@rpm')")
        if not last and not at:
            raise bad(f"piece {piece.strip()!r} needs '@rpm' (only the last piece has none)")
        try:
            level = int(level_s.strip())
        except ValueError:
            raise bad(f"level {level_s.strip()!r} is not an integer") from None
        if not 0 <= level < N_LEVELS:
            raise bad(f"level {level} is outside 0..{N_LEVELS - 1}")
        levels.append(level)
        if not last:
            try:
                rpm = float(rpm_s.strip())
            except ValueError:
                raise bad(f"breakpoint {rpm_s.strip()!r} is not a number") from None
            if not np.isfinite(rpm) or rpm <= 0:
                raise bad(f"breakpoint {rpm_s.strip()!r} must be a positive rpm")
            if breaks and rpm <= breaks[-1]:
                raise bad(f"breakpoints must increase strictly ({breaks[-1]:g} then {rpm:g})")
            breaks.append(rpm)
    return tuple(levels), tuple(breaks)


def schedule_spec(levels: tuple[int, ...] | list[int],
                  breakpoints_rpm: tuple[float, ...] | list[float]) -> str:
    """The canonical spec string of a schedule: ``schedule:0@300,11``."""
    def rpm_s(x: float) -> str:
        return str(int(x)) if float(x).is_integer() else repr(float(x))

    parts = [f"{lvl}@{rpm_s(rpm)}" for lvl, rpm in zip(levels, breakpoints_rpm, strict=False)]
    return "schedule:" + ",".join([*parts, str(levels[-1])])


class ScheduleLevel:
    """Level as a piecewise-constant function of the observed drum speed.

    ``levels[0]`` below ``breakpoints_rpm[0]``, ``levels[k]`` from ``breakpoints_rpm[k-1]``
    to ``breakpoints_rpm[k]``, ``levels[-1]`` above the last breakpoint (spec string:
    :data:`SCHEDULE_GRAMMAR`). E.g. ``schedule:0@300,11``: stiff below 300 rpm, soft above.

    Latency compensation: the step motor needs ``latency_s + |L_k - L_{k-1}| /
    step_rate_hz`` to go from one piece's level to the next's. Each breakpoint is
    therefore crossed early, on the speed predicted that far ahead from the observed
    rate of change of drum speed (a finite difference over one control period; 0 on
    the first step): piece k is entered when ``rpm + rate * lead_k >= R_k``, in either
    direction (the switch down is brought forward as well while the drum slows).
    """

    def __init__(self, levels: tuple[int, ...] | list[int],
                 breakpoints_rpm: tuple[float, ...] | list[float] = ()) -> None:
        levels, breaks = tuple(levels), tuple(float(b) for b in breakpoints_rpm)
        if len(levels) != len(breaks) + 1:
            raise ValueError(f"schedule levels {levels!r} / breakpoints {breaks!r}: need "
                             f"one level more than breakpoints; {SCHEDULE_GRAMMAR}")
        if any(isinstance(lv, bool) or not isinstance(lv, int | np.integer) for lv in levels):
            raise ValueError(f"schedule levels {levels!r}: must be integers; "
                             f"{SCHEDULE_GRAMMAR}")
        self.name = schedule_spec([int(lv) for lv in levels], breaks)
        self.levels, self.breakpoints_rpm = parse_schedule(self.name)  # validates

    @classmethod
    def from_spec(cls, spec: str) -> ScheduleLevel:
        return cls(*parse_schedule(spec))

    def level_at(self, rpm: float) -> int:
        """The schedule's level at a drum speed, without latency compensation."""
        return self.levels[int(np.searchsorted(self.breakpoints_rpm, rpm, side="right"))]

    def reset(self, seed: int | None, context: PolicyContext) -> None:
        a = context.params.actuator
        self._leads_s = [a.latency_s + abs(hi - lo) / a.step_rate_hz
                         for lo, hi in zip(self.levels[:-1], self.levels[1:], strict=True)]
        self._rpm_i = context.index("drum_rpm")
        self._dt = context.control_period
        self._last_rpm: float | None = None
        self._per_side = context.per_side

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        rpm = float(obs[self._rpm_i]) * 1000.0
        rate = 0.0 if self._last_rpm is None else (rpm - self._last_rpm) / self._dt
        self._last_rpm = rpm
        piece = 0  # the last breakpoint passed, each judged at its own lead time
        for k, (bp, lead) in enumerate(zip(self.breakpoints_rpm, self._leads_s, strict=True)):
            if rpm + rate * lead >= bp:
                piece = k + 1
        level = self.levels[piece]
        return np.array([level, level]) if self._per_side else level
