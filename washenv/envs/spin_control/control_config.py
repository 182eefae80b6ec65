"""What SpinControl is made with: ``SpinControlConfig``, the one source of its defaults,
and the checking that turns keyword arguments into one.

``max_slip_mm`` may tighten the score's walking limit, never loosen it: the score's
catastrophe charge exceeds every whole spin only within its own limits (score.SpinLimits).

Light on purpose (no PyBullet): the command line reads the defaults from here.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

from washenv.envs.core.env_arguments import RunArguments, check_history, split_arguments
from washenv.laundry import ExtractionParams, RedistributionParams
from washenv.params import bounded, check_bounds, check_range, check_section
from washenv.score import SPIN_SCORE

#: The drum speeds a drum command can set (rpm): the distribution plateau, then every
#: 100 rpm from 200 to 1,400 (DrumDrive.set_points_rpm).
SET_POINTS_RPM: tuple[float, ...] = (93.0, *(float(r) for r in range(200, 1401, 100)))


@dataclass(frozen=True)
class DrumDrive:
    """The drum's speed drive: the set-points a command picks from, the rates it ramps to
    them at (within the motor's torque limit, 40 N m at the drum: 30 rpm/s takes about
    3 N m for 1 kg m^2 of drum and wet laundry), the distribution plateau where the
    episode starts, and the redistribution's tumble."""

    accel_rpm_s: float = bounded(30.0, 1.0, 200.0, unit="rpm/s")
    decel_rpm_s: float = bounded(60.0, 1.0, 400.0, unit="rpm/s")
    # The laundry plasters above about 61 rpm at r = 0.24 m.
    plateau_rpm: float = bounded(93.0, 62.0, 150.0, unit="rpm")
    # Below plastering: the laundry falls and tumbles.
    tumble_rpm: float = bounded(45.0, 10.0, 60.0, unit="rpm")
    tumble_s: float = bounded(4.0, 0.5, 60.0, unit="s")
    set_points_rpm: tuple[float, ...] = SET_POINTS_RPM

    def __post_init__(self) -> None:
        check_bounds(self, "drive")
        if not self.tumble_rpm < self.plateau_rpm:
            raise ValueError(f"drive: tumble_rpm = {self.tumble_rpm} must be below "
                             f"plateau_rpm = {self.plateau_rpm}")
        sp = self.set_points_rpm
        if not isinstance(sp, tuple | list) or not 1 <= len(sp) <= 32 or \
                any(isinstance(v, bool) or not isinstance(v, int | float) for v in sp):
            raise ValueError(f"drive.set_points_rpm = {sp!r}: must be a list of 1 to 32 "
                             "speeds (rpm)")
        object.__setattr__(self, "set_points_rpm", tuple(float(v) for v in sp))
        sp = self.set_points_rpm
        if sp[0] != self.plateau_rpm or any(b <= a for a, b in zip(sp, sp[1:], strict=False)):
            raise ValueError(f"drive.set_points_rpm = {list(sp)}: must start at the plateau "
                             f"(plateau_rpm = {self.plateau_rpm}) and increase")
        check_range("drive.set_points_rpm (the highest)", sp[-1], self.plateau_rpm, 1400.0,
                    unit="rpm")

    @property
    def max_rpm(self) -> float:
        return self.set_points_rpm[-1]

    def set_point_index(self, rpm: float, field: str = "set-point") -> int:
        """The index of set-point ``rpm``; ValueError naming ``field`` and the allowed
        speeds when it is none of them."""
        for i, v in enumerate(self.set_points_rpm):
            if abs(v - rpm) < 1e-9:
                return i
        raise ValueError(f"{field} = {rpm:g} rpm: not a set-point of the drive; allowed "
                         f"{', '.join(f'{v:g}' for v in self.set_points_rpm)} rpm")


def drum_commands(drive: DrumDrive) -> tuple[str, ...]:
    """The drum command of an action, by index: hold the speed now commanded, go to a
    set-point (``to:RPM``, ramping at the drive's rates), or redistribute (drop to
    tumbling, re-plaster, back to the plateau)."""
    return ("hold", *(f"to:{v:g}" for v in drive.set_points_rpm), "redistribute")


@dataclass(frozen=True)
class SpinControlConfig:
    """Everything the env was made with, resolved (``env.unwrapped.config``)."""

    preset: str = "realistic"
    load: Any = "spin-train"  # a WetLoad, a mapping, a wet load set's name
    budget_s: float = 60.0
    control_period: float = 0.3
    history: int = 3
    drive: DrumDrive = field(default_factory=DrumDrive)
    water: ExtractionParams = field(default_factory=ExtractionParams)
    redistribution: RedistributionParams = field(default_factory=RedistributionParams)
    max_tilt_deg: float = 30.0
    #: None: the score's limit (spin-v2: 50 mm); a tighter one may be set, never a looser
    max_slip_mm: float | None = None
    overrides: Mapping[str, Any] = field(default_factory=dict)
    score: str | None = SPIN_SCORE


CONFIG_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(SpinControlConfig))
#: What SpinControl draws: rgb_array frames (no GUI).
RENDER_MODES = ("rgb_array",)
_NESTED = {"drive": DrumDrive, "water": ExtractionParams,
           "redistribution": RedistributionParams}


def _nested(name: str, value: Any) -> Any:
    cls = _NESTED[name]
    if isinstance(value, cls):
        return value
    check_section(name, value, cls)
    out: dict[str, Any] = {}
    for k, v in value.items():
        if k == "set_points_rpm":
            out[k] = v  # DrumDrive checks it
            continue
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise ValueError(f"{name}.{k} = {v!r}: must be a number")
        out[k] = float(v)
    return dataclasses.replace(cls(), **out)


def resolve_config(kwargs: Mapping[str, Any], render_modes: Sequence[str] = RENDER_MODES,
                   ) -> tuple[SpinControlConfig, RunArguments]:
    """The config of ``kwargs`` (defaults: SpinControlConfig's) and the run arguments;
    ValueError naming the first bad one."""
    given, run = split_arguments(kwargs, CONFIG_FIELDS, render_modes)
    for name in _NESTED:
        if name in given:
            given[name] = _nested(name, given[name])
    config = dataclasses.replace(SpinControlConfig(), **given)
    check_range("budget_s", config.budget_s, 5.0, 600.0, unit="s")
    check_range("control_period", config.control_period, 0.05, 2.0, unit="s")
    check_range("max_tilt_deg", config.max_tilt_deg, 0.0, 90.0, lo_open=True, unit="deg")
    if config.max_slip_mm is not None:
        from washenv.score import SpinScore

        limit = SpinScore.load(config.score or SPIN_SCORE).limits.slip_mm
        check_range("max_slip_mm", config.max_slip_mm, 0.0, limit, lo_open=True, unit="mm")
    check_history(config.history)
    steps = config.budget_s / config.control_period
    if abs(steps - round(steps)) > 1e-6:
        raise ValueError(f"budget_s = {config.budget_s}: must be a whole number of "
                         f"control periods (control_period = {config.control_period} s)")
    return config, run
