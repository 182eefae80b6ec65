"""SpinControl's classical baselines: a fixed plan (redistribute K times, then straight up
to a cap), and the firmware logic of shipped washers.

Both set the dampers with a speed schedule (``schedule:tuned``'s levels by default:
the SpinCycle choice, stiff through resonance and soft above) and command the drum.

- ``plan:K@CAP`` (:class:`SpinPlan`): redistribute K times at the start, then speed up
  to CAP rpm and hold it. ``full`` is ``plan:0@1400``; ``cap:CAP`` is ``plan:0@CAP``.
  ``plan:K<U@CAP`` is privileged: it redistributes while the *true* unbalance (the env's
  ``info["privileged"]``) is above U kg m, at most K times; ``plan:K<U@CAP|F`` then
  stays at F rpm instead if the true unbalance is still above U (the firmware's fallback,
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
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np

from washenv.params import check_range
from washenv.policy import PolicyContext
from washenv_agents.baselines import ScheduleLevel

HOLD, FASTER, SLOWER, REDISTRIBUTE = range(4)
DEFAULT_DAMPERS = "schedule:2@270,11"
GRAVITY = 9.81


class _Dampers:
    """The damper half of a SpinControl baseline: a speed schedule."""

    def __init__(self, dampers: str) -> None:
        self.schedule = ScheduleLevel.from_spec(dampers)

    def reset(self, context: PolicyContext) -> None:
        self.schedule.reset(None, context)
        self._idx = {n: context.index(n) for n in ("target_rpm", "redistributing",
                                                   "redistributions", "torque_ripple_rms",
                                                   "drum_rpm")}
        from washenv.envs.spin_control.observation import RIPPLE_SCALE, RPM_SCALE

        self._rpm_scale, self._ripple_scale = RPM_SCALE, RIPPLE_SCALE

    def level(self, obs: np.ndarray, info: dict[str, Any]) -> int:
        return int(self.schedule.act(obs, info))

    def read(self, obs: np.ndarray, name: str) -> float:
        v = float(obs[self._idx[name]])
        if name.endswith("rpm"):
            return v * self._rpm_scale
        if name == "torque_ripple_rms":
            return v * self._ripple_scale
        if name == "redistributions":
            return round(v * 3.0)
        return v


class SpinPlan:
    """Redistribute ``redistributions`` times, then speed up to ``cap_rpm`` and hold.

    With ``until_kgm`` the plan is privileged: it stops redistributing as soon as the
    true unbalance (``info["privileged"]["unbalance_kgm"]``, what no washer measures) is
    at most ``until_kgm``. It knows each redistribution's outcome once drawn, never
    before: the oracle's knowledge."""

    def __init__(self, redistributions: int, cap_rpm: float,
                 dampers: str = DEFAULT_DAMPERS, until_kgm: float | None = None,
                 fallback_rpm: float | None = None) -> None:
        if isinstance(redistributions, bool) or not isinstance(redistributions, int) or \
                not 0 <= redistributions <= 10:
            raise ValueError(f"plan redistributions = {redistributions!r}: must be an "
                             "integer in [0, 10]")
        if not 0 < cap_rpm <= 1400:
            raise ValueError(f"plan cap = {cap_rpm!r}: must be in (0, 1400] rpm")
        if until_kgm is not None and not 0 < until_kgm <= 1.0:
            raise ValueError(f"plan unbalance threshold = {until_kgm!r}: must be in "
                             "(0, 1] kg m")
        if fallback_rpm is not None and (until_kgm is None or not 0 < fallback_rpm <= 1400):
            raise ValueError(f"plan fallback = {fallback_rpm!r}: must be in (0, 1400] rpm, "
                             "after a true unbalance threshold (plan:K<U@R|F)")
        self.redistributions, self.cap_rpm = redistributions, float(cap_rpm)
        self.until_kgm = until_kgm
        self.fallback_rpm = None if fallback_rpm is None else float(fallback_rpm)
        self._dampers = _Dampers(dampers)
        until = "" if until_kgm is None else f"<{until_kgm:g}"
        fallback = "" if fallback_rpm is None else f"|{fallback_rpm:g}"
        self.name = f"plan:{redistributions}{until}@{cap_rpm:g}{fallback}"
        self._cap: float | None = None

    def reset(self, seed: int | None, context: PolicyContext) -> None:
        self._dampers.reset(context)
        self._cap = None

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        d = self._dampers
        level = d.level(obs, info)
        if d.read(obs, "redistributing") > 0.5:
            command = HOLD
        elif self._cap is None and d.read(obs, "redistributions") < self.redistributions and \
                (self.until_kgm is None or _true_unbalance(info) > self.until_kgm):
            command = REDISTRIBUTE
        else:
            cap = self.cap_rpm
            if self.fallback_rpm is not None:  # decided once, when redistributing is over
                if self._cap is None:
                    high = _true_unbalance(info) > float(self.until_kgm or 0.0)
                    self._cap = self.fallback_rpm if high else self.cap_rpm
                cap = self._cap
            command = FASTER if d.read(obs, "target_rpm") < cap - 1e-6 else HOLD
        return np.array([level, command])


def _true_unbalance(info: dict[str, Any]) -> float:
    try:
        return float(info["privileged"]["unbalance_kgm"])
    except (KeyError, TypeError):
        raise ValueError("a privileged plan (plan:K<U@R) needs the env's "
                         "info['privileged']['unbalance_kgm']: SpinControl-v0 only") from None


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
            check_range(f"firmware {name}", getattr(self, name), 0, 1400, lo_open=True,
                        unit="rpm")

    @classmethod
    def from_mapping(cls, data: dict[str, Any]) -> FirmwareParams:
        allowed = set(cls.__dataclass_fields__)
        unknown = sorted(set(data) - allowed)
        if unknown:
            raise ValueError(f"firmware: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
        return replace(cls(), **data)

    @classmethod
    def from_pairs(cls, text: str) -> FirmwareParams:
        """``KEY=VALUE,...`` (a tuning candidate's spec after ``firmware:``)."""
        try:
            pairs = dict(item.split("=", 1) for item in text.split(","))
        except ValueError:
            raise ValueError(f"firmware: {text!r} is not KEY=VALUE,...") from None
        counts = ("measure_steps", "settle_steps", "attempts")
        try:
            values = {k: (int(v) if k in counts else float(v)) for k, v in pairs.items()}
        except ValueError as exc:
            raise ValueError(f"firmware: {text!r}: {exc}") from None
        return cls.from_mapping(values)

    def spec(self) -> str:
        """The policy spec that builds this firmware (``firmware:KEY=VALUE,...``)."""
        return "firmware:" + ",".join(f"{k}={v:g}" for k, v in asdict(self).items())


class Firmware:
    """Measure, redistribute while too unbalanced, cap by the measured unbalance."""

    name = "firmware"

    def __init__(self, params: FirmwareParams | None = None,
                 dampers: str = DEFAULT_DAMPERS) -> None:
        self.params = params or FirmwareParams()
        self._dampers = _Dampers(dampers)

    def reset(self, seed: int | None, context: PolicyContext) -> None:
        self._dampers.reset(context)
        self._ripples: list[float] = []
        self._wait = self.params.settle_steps
        self._cap: float | None = None
        self.estimates: list[float] = []  # each measurement's unbalance, kg m

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        d, p = self._dampers, self.params
        level = d.level(obs, info)
        if d.read(obs, "redistributing") > 0.5:
            self._wait, self._ripples = p.settle_steps, []
            return np.array([level, HOLD])
        if self._cap is None:
            if self._wait > 0:
                self._wait -= 1
                return np.array([level, HOLD])
            self._ripples.append(d.read(obs, "torque_ripple_rms"))
            if len(self._ripples) < p.measure_steps:
                return np.array([level, HOLD])
            u = math.sqrt(2.0 * float(np.mean(np.square(self._ripples)))) / GRAVITY
            self.estimates.append(u)
            if u > p.redistribute_kgm and d.read(obs, "redistributions") < p.attempts:
                return np.array([level, REDISTRIBUTE])
            self._cap = (p.max_rpm if u < p.low_kgm else p.mid_rpm if u < p.high_kgm
                         else p.low_rpm)
        return np.array([level, FASTER if d.read(obs, "target_rpm") < self._cap - 1e-6
                         else HOLD])
