"""SpinControl's classical baselines: a fixed plan (redistribute K times, then a set-point),
the firmware logic of shipped washers, and that firmware with a vibration check.

Each sets the dampers with a speed schedule (``schedule:tuned``'s levels by default:
the SpinCycle choice, stiff through resonance and soft above) and commands the drum by
set-points (the env's ``drum_commands``: ``hold``, ``to:RPM``, ``redistribute``); a
policy sends its set-point every step (``hold`` would stop the ramp where it is).

- ``plan:K@R`` (:class:`SpinPlan`): redistribute K times at the start, then go to set-point
  R. ``full`` is ``plan:0@1400``; ``cap:R`` is ``plan:0@R``. ``plan:K<U@R`` and
  ``plan:K<U,C@R`` are privileged: they redistribute while the *true* static unbalance
  (the env's ``info["privileged"]``) is above U kg m, or its couple above C kg m, at most
  K times; ``...|F`` then goes to F rpm instead if it still is (the firmware's fallback,
  with the truth for its measurement). The per-load best of a grid of plans is the
  privileged oracle (washenv.evaluation.run.oracle).
- ``firmware`` (:class:`Firmware`): the industry's logic. Hold at the plateau and
  measure the unbalance from the drive's torque ripple (RMS over whole revolutions: a
  lump's gravity torque gives ``m g r / sqrt 2``, so ``U = sqrt 2 ripple / g`` kg m);
  above ``redistribute_kgm`` redistribute (at most ``attempts`` times) and measure
  again; then cap the top speed by the table ``U < low_kgm: max_rpm``, ``< high_kgm:
  mid_rpm``, else ``low_rpm``. A shipped machine's manual: below 480 g full speed,
  480-1,030 g 800 rpm, above 1,030 g 400 rpm, up to 54 attempts (at r = 0.24 m,
  0.115 and 0.247 kg m). Its numbers are tuned on validation (configs/baselines/).
- ``firmware:vibration`` (:class:`Firmware` with a :class:`VibrationCheck`): the same,
  plus the industry's second sensor (Whirlpool EP1167609A1, LG US7963128B2): on the way
  up, every step from the drum reaching ``check_rpm`` until it passes ``until_rpm`` (one
  check when they are equal), the cabinet's vibration (the norm of the IMU's
  accelerometer window RMS, the mean of the last ``samples``) is compared with
  ``threshold_g``; above it the firmware redistributes (``response: redistribute``, while
  attempts are left; then as ``cap``) or goes to ``low_rpm`` (``cap``). The couple the
  ripple cannot see rocks the cabinet, which the IMU on its top-front panel does see.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace
from typing import Any

import numpy as np

from washenv.params import check_keys, check_range, check_section
from washenv.policy import PolicyContext
from washenv_agents.damper_schedules import ScheduleLevel

DEFAULT_DAMPERS = "schedule:2@270,11"
GRAVITY = 9.81
HOLD = "hold"
REDISTRIBUTE = "redistribute"
MAX_RPM = 1400.0
RESPONSES = ("redistribute", "cap")


class _Drum:
    """What a SpinControl baseline reads and sends: the dampers (a speed schedule), the
    observation's physical values, the drum commands by name."""

    def __init__(self, dampers: str) -> None:
        self.schedule = ScheduleLevel.from_spec(dampers)

    def reset(self, context: PolicyContext) -> None:
        from washenv.envs.core.signals import ACCEL_RMS_SCALE
        from washenv.envs.spin_control.interface import (
            MAX_REDISTRIBUTIONS_SCALE,
            RIPPLE_SCALE,
            RPM_SCALE,
        )

        self.schedule.reset(None, context)
        names = ("commanded_rpm", "redistributing", "redistributions", "torque_ripple_rms",
                 "drum_rpm", "accel_rms_x", "accel_rms_y", "accel_rms_z")
        self._idx = {n: context.index(n) for n in names}
        self._scales = {"commanded_rpm": RPM_SCALE, "drum_rpm": RPM_SCALE,
                        "torque_ripple_rms": RIPPLE_SCALE,
                        "redistributions": MAX_REDISTRIBUTIONS_SCALE,
                        **{f"accel_rms_{a}": ACCEL_RMS_SCALE for a in "xyz"}}
        commands = context.drum_commands
        if not commands:
            raise ValueError("a SpinControl baseline needs the env's drum commands "
                             "(PolicyContext.drum_commands): run it in SpinControl-v1")
        self._command = {name: i for i, name in enumerate(commands)}
        self.set_points = tuple(float(c[3:]) for c in commands if c.startswith("to:"))

    def level(self, obs: np.ndarray, info: dict[str, Any]) -> int:
        return int(self.schedule.act(obs, info))

    def read(self, obs: np.ndarray, name: str) -> float:
        v = float(obs[self._idx[name]]) * self._scales.get(name, 1.0)
        return float(round(v)) if name == "redistributions" else v

    def vibration_g(self, obs: np.ndarray) -> float:
        """The norm of the latest IMU sample's accelerometer window RMS (g)."""
        return math.sqrt(sum(self.read(obs, f"accel_rms_{a}") ** 2 for a in "xyz"))

    def command(self, name: str) -> int:
        return self._command[name]

    def to(self, rpm: float) -> int:
        """The drum command of set-point ``rpm``; ValueError naming the allowed ones."""
        name = f"to:{rpm:g}"
        if name not in self._command:
            raise ValueError(f"set-point {rpm:g} rpm: not one of the drive's "
                             f"({', '.join(f'{v:g}' for v in self.set_points)} rpm)")
        return self._command[name]


def _check_set_point(field: str, rpm: float) -> None:
    """A set-point of the default drive (the env checks the drive it runs in again)."""
    from washenv.envs.spin_control.control_config import DrumDrive

    DrumDrive().set_point_index(rpm, field)


class SpinPlan:
    """Redistribute ``redistributions`` times, then go to set-point ``cap_rpm``.

    With ``until_kgm`` (and ``until_couple_kgm``) the plan is privileged: it stops
    redistributing as soon as the true static unbalance
    (``info["privileged"]["unbalance_kgm"]``, what no washer measures) is at most
    ``until_kgm`` and its couple (``couple_kgm``) at most ``until_couple_kgm``. It knows
    each redistribution's outcome once drawn, never before: the oracle's knowledge."""

    def __init__(self, redistributions: int, cap_rpm: float,
                 dampers: str = DEFAULT_DAMPERS, until_kgm: float | None = None,
                 fallback_rpm: float | None = None,
                 until_couple_kgm: float | None = None) -> None:
        if isinstance(redistributions, bool) or not isinstance(redistributions, int) or \
                not 0 <= redistributions <= 10:
            raise ValueError(f"plan redistributions = {redistributions!r}: must be an "
                             "integer in [0, 10]")
        _check_set_point("plan cap", cap_rpm)
        if until_kgm is not None and not 0 < until_kgm <= 1.0:
            raise ValueError(f"plan unbalance threshold = {until_kgm!r}: must be in "
                             "(0, 1] kg m")
        if until_couple_kgm is not None and (until_kgm is None or
                                             not 0 < until_couple_kgm <= 1.0):
            raise ValueError(f"plan couple threshold = {until_couple_kgm!r}: must be in "
                             "(0, 1] kg m, after a static threshold (plan:K<U,C@R)")
        if fallback_rpm is not None:
            if until_kgm is None:
                raise ValueError(f"plan fallback = {fallback_rpm!r}: only after a true "
                                 "unbalance threshold (plan:K<U@R|F)")
            _check_set_point("plan fallback", fallback_rpm)
        self.redistributions, self.cap_rpm = redistributions, float(cap_rpm)
        self.until_kgm, self.until_couple_kgm = until_kgm, until_couple_kgm
        self.fallback_rpm = None if fallback_rpm is None else float(fallback_rpm)
        self._drum = _Drum(dampers)
        until = "" if until_kgm is None else f"<{until_kgm:g}"
        if until_couple_kgm is not None:
            until += f",{until_couple_kgm:g}"
        fallback = "" if fallback_rpm is None else f"|{fallback_rpm:g}"
        self.name = f"plan:{redistributions}{until}@{cap_rpm:g}{fallback}"
        self._cap: float | None = None

    def reset(self, seed: int | None, context: PolicyContext) -> None:
        self._drum.reset(context)
        self._cap = None

    def _too_unbalanced(self, info: dict[str, Any]) -> bool:
        """Whether the truth is above the plan's thresholds (always, without any)."""
        if self.until_kgm is None:
            return True
        static, couple = _true_unbalance(info)
        return static > self.until_kgm or (self.until_couple_kgm is not None
                                           and couple > self.until_couple_kgm)

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        d = self._drum
        level = d.level(obs, info)
        if d.read(obs, "redistributing") > 0.5:
            return np.array([level, d.command(HOLD)])
        if self._cap is None:
            if d.read(obs, "redistributions") < self.redistributions and \
                    self._too_unbalanced(info):
                return np.array([level, d.command(REDISTRIBUTE)])
            # Decided once, when redistributing is over.
            high = self.fallback_rpm is not None and self._too_unbalanced(info)
            self._cap = self.fallback_rpm if high and self.fallback_rpm else self.cap_rpm
        return np.array([level, d.to(self._cap)])


def _true_unbalance(info: dict[str, Any]) -> tuple[float, float]:
    try:
        p = info["privileged"]
        return float(p["unbalance_kgm"]), float(p["couple_kgm"])
    except (KeyError, TypeError):
        raise ValueError("a privileged plan (plan:K<U@R) needs the env's "
                         "info['privileged'] (unbalance_kgm, couple_kgm): SpinControl-v1 "
                         "only") from None


@dataclass(frozen=True)
class VibrationCheck:
    """The firmware's second sensor: on the way up, from ``check_rpm`` to ``until_rpm``,
    the cabinet's vibration against ``threshold_g`` (the module docstring)."""

    check_rpm: float = 300.0
    until_rpm: float = 300.0
    threshold_g: float = 0.05
    response: str = "redistribute"
    samples: int = 2  # IMU samples averaged (0.3 s each), the last ones at the check

    def __post_init__(self) -> None:
        _check_set_point("vibration check_rpm", self.check_rpm)
        _check_set_point("vibration until_rpm", self.until_rpm)
        if self.until_rpm < self.check_rpm:
            raise ValueError(f"vibration until_rpm = {self.until_rpm:g}: must be at least "
                             f"check_rpm = {self.check_rpm:g}")
        check_range("vibration threshold_g", self.threshold_g, 0.0, 16.0, lo_open=True,
                    unit="g")
        if self.response not in RESPONSES:
            raise ValueError(f"vibration response = {self.response!r}: must be one of "
                             f"{list(RESPONSES)}")
        if isinstance(self.samples, bool) or not isinstance(self.samples, int) or \
                not 1 <= self.samples <= 3:
            raise ValueError(f"vibration samples = {self.samples!r}: must be an integer in "
                             "[1, 3] (the observation's IMU history)")


@dataclass(frozen=True)
class FirmwareParams:
    measure_steps: int = 8  # control steps held at the plateau to measure (2.4 s)
    settle_steps: int = 2  # steps after reaching the plateau before measuring
    redistribute_kgm: float = 0.115
    attempts: int = 3
    low_kgm: float = 0.115
    high_kgm: float = 0.247
    max_rpm: float = 1400.0
    mid_rpm: float = 800.0
    low_rpm: float = 400.0
    vibration: VibrationCheck | None = None

    def __post_init__(self) -> None:
        for name in ("measure_steps", "settle_steps", "attempts"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v <= 100:
                raise ValueError(f"firmware {name} = {v!r}: must be an integer in [0, 100]")
        if self.measure_steps < 1:
            raise ValueError("firmware measure_steps: must be at least 1")
        if not 0 <= self.low_kgm <= self.high_kgm:
            raise ValueError(f"firmware thresholds low_kgm = {self.low_kgm}, high_kgm = "
                             f"{self.high_kgm}: must satisfy 0 <= low <= high")
        for name in ("max_rpm", "mid_rpm", "low_rpm"):
            _check_set_point(f"firmware {name}", getattr(self, name))

    @classmethod
    def from_mapping(cls, data: dict[str, Any]) -> FirmwareParams:
        check_keys("firmware", data, [f.name for f in fields(cls)])
        values = dict(data)
        vib = values.get("vibration")
        if vib is not None and not isinstance(vib, VibrationCheck):
            check_section("firmware vibration", vib, VibrationCheck, nullable=True)
            values["vibration"] = VibrationCheck(**vib)
        return replace(cls(), **values)

    @classmethod
    def from_pairs(cls, text: str) -> FirmwareParams:
        """``KEY=VALUE,...`` (a tuning candidate's spec after ``firmware:``); the
        vibration check's keys as ``check_rpm``, ``threshold_g``, ``response``,
        ``samples``."""
        try:
            pairs = dict(item.split("=", 1) for item in text.split(","))
        except ValueError:
            raise ValueError(f"firmware: {text!r} is not KEY=VALUE,...") from None
        counts = ("measure_steps", "settle_steps", "attempts", "samples")
        vib_keys = {f.name for f in fields(VibrationCheck)}
        try:
            values: dict[str, Any] = {k: (v if k == "response" else int(v) if k in counts
                                          else float(v)) for k, v in pairs.items()}
        except ValueError as exc:
            raise ValueError(f"firmware: {text!r}: {exc}") from None
        vib = {k: values.pop(k) for k in list(values) if k in vib_keys}
        if vib:
            values["vibration"] = vib
        return cls.from_mapping(values)

    def spec(self) -> str:
        """The policy spec that builds this firmware (``firmware:KEY=VALUE,...``)."""
        d = asdict(self)
        vib = d.pop("vibration")
        items = [f"{k}={v:g}" for k, v in d.items()]
        if vib is not None:
            items += [f"{k}={v:g}" if not isinstance(v, str) else f"{k}={v}"
                      for k, v in vib.items()]
        return "firmware:" + ",".join(items)

    def as_dict(self) -> dict[str, Any]:
        """A mapping for a config file (from_mapping reads it back)."""
        return asdict(self)


class Firmware:
    """Measure, redistribute while too unbalanced, cap by the measured unbalance; with a
    vibration check, watch the cabinet on the way up."""

    name = "firmware"

    def __init__(self, params: FirmwareParams | None = None,
                 dampers: str = DEFAULT_DAMPERS) -> None:
        self.params = params or FirmwareParams()
        self._drum = _Drum(dampers)

    def reset(self, seed: int | None, context: PolicyContext) -> None:
        self._drum.reset(context)
        self._ripples: list[float] = []
        self._vibration: list[float] = []
        self._wait = self.params.settle_steps
        self._cap: float | None = None
        self._checked = False
        self.estimates: list[float] = []  # each measurement's unbalance, kg m

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        d, p = self._drum, self.params
        level = d.level(obs, info)
        if d.read(obs, "redistributing") > 0.5:
            self._wait, self._ripples, self._checked = p.settle_steps, [], False
            return np.array([level, d.command(HOLD)])
        if self._cap is None:
            if self._wait > 0:
                self._wait -= 1
                return np.array([level, d.command(HOLD)])
            self._ripples.append(d.read(obs, "torque_ripple_rms"))
            if len(self._ripples) < p.measure_steps:
                return np.array([level, d.command(HOLD)])
            u = math.sqrt(2.0 * float(np.mean(np.square(self._ripples)))) / GRAVITY
            self.estimates.append(u)
            if u > p.redistribute_kgm and d.read(obs, "redistributions") < p.attempts:
                return np.array([level, d.command(REDISTRIBUTE)])
            self._cap = (p.max_rpm if u < p.low_kgm else p.mid_rpm if u < p.high_kgm
                         else p.low_rpm)
        vib = p.vibration
        if vib is not None and not self._checked:
            self._vibration = (self._vibration + [d.vibration_g(obs)])[-vib.samples:]
            rpm = d.read(obs, "drum_rpm")
            if self._cap > vib.check_rpm and rpm >= vib.check_rpm:
                # The last check is the first step at or past until_rpm.
                self._checked = rpm >= vib.until_rpm
                if float(np.mean(self._vibration)) > vib.threshold_g:
                    self._checked = True
                    if vib.response == "redistribute" and \
                            d.read(obs, "redistributions") < p.attempts:
                        self._cap, self._ripples = None, []
                        self._wait = p.settle_steps
                        return np.array([level, d.command(REDISTRIBUTE)])
                    self._cap = p.low_rpm
        return np.array([level, d.to(self._cap)])
