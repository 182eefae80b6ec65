"""Classical baselines: uncontrolled, fixed level, random, resonance-aware switching, and a
speed schedule (level as a piecewise-constant function of drum speed)."""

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
