"""What SpinControl is made with: ``SpinControlConfig``, the one source of its defaults,
and the checking that turns keyword arguments into one.

Light on purpose (no PyBullet): the command line reads the defaults from here.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from washenv.params import check_range
from washenv.score import SPIN_SCORE
from washenv.spin import ExtractionParams, RedistributionParams

#: The drum command of an action: hold the speed, speed up, slow down (not below the
#: plateau), or redistribute (drop to tumbling, re-plaster, back to the plateau).
DRUM_COMMANDS = ("hold", "faster", "slower", "redistribute")


@dataclass(frozen=True)
class DrumDrive:
    """The drum's speed command: rates within the motor's torque limit (40 N m at the
    drum: 30 rpm/s takes about 3 N m for 1 kg m^2 of drum and wet laundry), the
    distribution plateau where the episode starts, and the redistribution's tumble."""

    accel_rpm_s: float = 30.0
    decel_rpm_s: float = 60.0
    max_rpm: float = 1400.0
    plateau_rpm: float = 93.0  # the laundry plasters above about 61 rpm at r = 0.24 m
    tumble_rpm: float = 45.0  # below plastering: the laundry falls and tumbles
    tumble_s: float = 4.0

    def __post_init__(self) -> None:
        check_range("drive.accel_rpm_s", self.accel_rpm_s, 1.0, 200.0, unit="rpm/s")
        check_range("drive.decel_rpm_s", self.decel_rpm_s, 1.0, 400.0, unit="rpm/s")
        check_range("drive.max_rpm", self.max_rpm, 200.0, 1400.0, unit="rpm")
        check_range("drive.plateau_rpm", self.plateau_rpm, 62.0, 150.0, unit="rpm")
        check_range("drive.tumble_rpm", self.tumble_rpm, 10.0, 60.0, unit="rpm")
        check_range("drive.tumble_s", self.tumble_s, 0.5, 60.0, unit="s")
        if not self.tumble_rpm < self.plateau_rpm < self.max_rpm:
            raise ValueError(f"drive: tumble_rpm = {self.tumble_rpm} < plateau_rpm = "
                             f"{self.plateau_rpm} < max_rpm = {self.max_rpm} must hold")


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
    overrides: Mapping[str, Any] = field(default_factory=dict)
    score: str | None = SPIN_SCORE


CONFIG_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(SpinControlConfig))
RUN_ARGUMENTS = ("step_loop", "render_mode")
_NESTED = {"drive": DrumDrive, "water": ExtractionParams,
           "redistribution": RedistributionParams}


def _nested(name: str, value: Any) -> Any:
    cls = _NESTED[name]
    if isinstance(value, cls):
        return value
    if not isinstance(value, Mapping):
        raise ValueError(f"{name} = {value!r}: must be a mapping of "
                         f"{[f.name for f in fields(cls)]}")
    allowed = {f.name for f in fields(cls)}
    unknown = sorted(set(value) - allowed)
    if unknown:
        raise ValueError(f"{name}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
    for k, v in value.items():
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise ValueError(f"{name}.{k} = {v!r}: must be a number")
    return dataclasses.replace(cls(), **{k: float(v) for k, v in value.items()})


def resolve_config(kwargs: Mapping[str, Any]) -> tuple[SpinControlConfig, dict[str, Any]]:
    """The config of ``kwargs`` (defaults: SpinControlConfig's) and the run arguments;
    ValueError naming the first bad one."""
    from washenv.envs.spin_cycle.cycle_config import unknown_argument

    allowed = (*CONFIG_FIELDS, *RUN_ARGUMENTS)
    unknown = sorted(set(kwargs) - set(allowed))
    if unknown:
        raise unknown_argument(unknown, allowed)
    given = {k: v for k, v in kwargs.items() if k in CONFIG_FIELDS}
    for name in _NESTED:
        if name in given:
            given[name] = _nested(name, given[name])
    config = dataclasses.replace(SpinControlConfig(), **given)
    check_range("budget_s", config.budget_s, 5.0, 600.0, unit="s")
    check_range("control_period", config.control_period, 0.05, 2.0, unit="s")
    check_range("max_tilt_deg", config.max_tilt_deg, 0.0, 90.0, lo_open=True, unit="deg")
    h = config.history
    if isinstance(h, bool) or not isinstance(h, int) or not 1 <= h <= 64:
        raise ValueError(f"history = {h!r}: must be an integer in [1, 64]")
    steps = config.budget_s / config.control_period
    if abs(steps - round(steps)) > 1e-6:
        raise ValueError(f"budget_s = {config.budget_s}: must be a whole number of "
                         f"control periods (control_period = {config.control_period} s)")
    run = {k: kwargs.get(k) for k in RUN_ARGUMENTS}
    return config, run
