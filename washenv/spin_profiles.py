"""Drum speed profiles for the spin cycle: ramps, plateaus and custom breakpoints."""

from __future__ import annotations

import bisect
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

MAX_RPM = 1400.0


@dataclass(frozen=True)
class SpinProfile:
    """Piecewise-linear drum speed, given as (time s, rpm) breakpoints starting at t = 0.

    The speed is held at the last breakpoint's rpm; the episode lasts ``duration`` (the last
    breakpoint's time).
    """

    breakpoints: tuple[tuple[float, float], ...]
    name: str = "custom"

    def __post_init__(self) -> None:
        bps = self.breakpoints
        if not isinstance(bps, tuple | list) or len(bps) < 2:
            raise ValueError(
                "profile.breakpoints: must be a list of at least 2 [time_s, rpm] pairs")
        times: list[float] = []
        for i, bp in enumerate(bps):
            if not (isinstance(bp, tuple | list) and len(bp) == 2):
                raise ValueError(f"profile.breakpoints[{i}] = {bp!r}: must be a [time_s, rpm] pair")
            t, rpm = bp
            for name, v in (("time", t), ("rpm", rpm)):
                if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                    raise ValueError(f"profile.breakpoints[{i}] {name} = {v!r}: must be a number")
            if not 0.0 <= rpm <= MAX_RPM:
                raise ValueError(f"profile.breakpoints[{i}] rpm = {rpm}: must be in [0, {MAX_RPM}]")
            times.append(float(t))
        if times[0] != 0.0:
            raise ValueError(f"profile.breakpoints[0] time = {times[0]}: must be 0")
        for i in range(1, len(times)):
            if times[i] <= times[i - 1]:
                raise ValueError(f"profile.breakpoints[{i}] time = {times[i]}: times must be "
                                 f"strictly increasing (previous {times[i - 1]})")
        if times[-1] > 3600.0:
            raise ValueError(f"profile duration = {times[-1]} s: must be at most 3600 s")
        object.__setattr__(self, "breakpoints",
                           tuple((float(t), float(r)) for t, r in bps))
        object.__setattr__(self, "_times", tuple(times))

    @classmethod
    def segment(cls, t0: float, rpm0: float, t1: float, rpm1: float) -> SpinProfile:
        """``rpm0`` until ``t0``, a linear ramp to ``rpm1`` at ``t1``, held after: the
        drive's command of one control step (Plant.profile after a ramp_drum), from
        numbers the drive already checked, so without the constructor's checks."""
        points = segment_points(t0, rpm0, t1, rpm1)
        profile = object.__new__(cls)
        object.__setattr__(profile, "breakpoints", points)
        object.__setattr__(profile, "name", "custom")
        object.__setattr__(profile, "_times", tuple(t for t, _ in points))
        return profile

    @property
    def duration(self) -> float:
        return self.breakpoints[-1][0]

    def rpm_at(self, t: float) -> float:
        times: tuple[float, ...] = self._times  # type: ignore[attr-defined]
        if t <= 0.0:
            return self.breakpoints[0][1]
        i = bisect.bisect_right(times, t)
        if i >= len(times):
            return self.breakpoints[-1][1]
        (t0, r0), (t1, r1) = self.breakpoints[i - 1], self.breakpoints[i]
        return r0 + (r1 - r0) * (t - t0) / (t1 - t0)

    def rad_s_at(self, t: float) -> float:
        return self.rpm_at(t) * math.pi / 30.0

    def phase(self, t: float) -> float:
        """Fraction of the profile elapsed, in [0, 1]."""
        return min(max(t / self.duration, 0.0), 1.0)

    @classmethod
    def ramp(cls, start_rpm: float = 200.0, end_rpm: float = 900.0, duration: float = 60.0,
             hold: float = 0.0) -> SpinProfile:
        """Linear ramp, optionally followed by a plateau of ``hold`` seconds at the top."""
        bps: list[tuple[float, float]] = [(0.0, start_rpm), (duration, end_rpm)]
        if hold > 0:
            bps.append((duration + hold, end_rpm))
        return cls(tuple(bps), name=f"ramp_{start_rpm:g}_{end_rpm:g}_{duration:g}s")

    @classmethod
    def constant(cls, rpm: float, duration: float) -> SpinProfile:
        return cls(((0.0, rpm), (duration, rpm)), name=f"constant_{rpm:g}_{duration:g}s")

    @classmethod
    def stepped(cls, plateaus: Sequence[tuple[float, float]], ramp_time: float = 5.0,
                start_rpm: float = 200.0) -> SpinProfile:
        """Plateaus as (rpm, hold seconds), joined by ramps of ``ramp_time`` seconds."""
        bps: list[tuple[float, float]] = [(0.0, start_rpm)]
        t = 0.0
        for rpm, hold in plateaus:
            if bps[-1][1] != rpm:
                t += ramp_time
                bps.append((t, rpm))
            t += hold
            bps.append((t, rpm))
        return cls(tuple(bps), name="stepped")

    @classmethod
    def from_spec(cls, spec: SpinProfile | Mapping[str, Any] | str | None) -> SpinProfile:
        """Accept a profile, None (default ramp), a name, or a mapping from YAML."""
        if spec is None or spec == "default":
            return cls.ramp()
        if isinstance(spec, SpinProfile):
            return spec
        if isinstance(spec, str):
            raise ValueError(f"profile = {spec!r}: unknown name; allowed: 'default', or a "
                             "mapping with 'ramp', 'constant', 'stepped' or 'breakpoints'")
        if not isinstance(spec, Mapping):
            raise ValueError(f"profile = {spec!r}: must be a SpinProfile, a mapping or None")
        kinds = {"ramp", "constant", "stepped", "breakpoints"}
        keys = set(spec)
        if len(keys & kinds) != 1 or keys - kinds:
            raise ValueError(f"profile = {dict(spec)!r}: must have exactly one key of "
                             f"{sorted(kinds)}")
        (kind, args), = spec.items()
        if kind == "breakpoints":
            return cls(tuple(tuple(bp) for bp in args))
        if not isinstance(args, Mapping):
            raise ValueError(f"profile.{kind}: must be a mapping of arguments")
        try:
            if kind == "ramp":
                return cls.ramp(**args)
            if kind == "constant":
                return cls.constant(**args)
            return cls.stepped(**args)
        except TypeError as exc:
            raise ValueError(f"profile.{kind}: {exc}") from None


def segment_points(t0: float, rpm0: float, t1: float, rpm1: float
                   ) -> tuple[tuple[float, float], ...]:
    """The breakpoints of :meth:`SpinProfile.segment` (the compiled loop takes them as they
    are, Plant.ramp_drum): ``rpm0`` from 0 to ``t0``, then a ramp to ``rpm1`` at ``t1``."""
    points = ((0.0, float(rpm0)), (float(t0), float(rpm0)), (float(t1), float(rpm1)))
    return points if t0 > 0.0 else (points[0], points[2])


DEFAULT_PROFILE = SpinProfile.ramp()
