"""Laundry loads: typed, bounded load specs (laundry mass and lumped unbalance masses).

A lump's ``axial`` position runs from -1 (back of the drum) to +1 (front, the door);
its ``angle_deg`` is its angular position in the drum's y-z plane at t = 0, measured
from +y towards +z.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

from washenv.params import CabinetParams, check_range

MAX_LUMPS = 4


@dataclass(frozen=True)
class UnbalanceLump:
    mass: float = 0.5
    radius: float = 0.22
    axial: float = 0.0
    angle_deg: float = 0.0

    def __post_init__(self) -> None:
        check_range("lump.mass", self.mass, 0.0, 3.0, lo_open=True, unit="kg")
        check_range("lump.radius", self.radius, 0.0, 0.4, lo_open=True, unit="m")
        check_range("lump.axial", self.axial, -1.0, 1.0)
        check_range("lump.angle_deg", self.angle_deg, -360.0, 360.0, unit="deg")

    @property
    def angle_rad(self) -> float:
        return math.radians(self.angle_deg)


@dataclass(frozen=True)
class LoadSpec:
    """One load: evenly spread laundry plus one or more lumped unbalance masses.

    ``foot_mu`` optionally overrides the machine's foot friction for this load (the floor
    the machine stands on is part of the test condition).
    """

    laundry_mass: float = 4.0
    lumps: tuple[UnbalanceLump, ...] = (UnbalanceLump(),)
    foot_mu: float | None = None
    name: str = "default"

    def __post_init__(self) -> None:
        check_range("load.laundry_mass", self.laundry_mass, 0.0, 10.0, unit="kg")
        if not isinstance(self.lumps, tuple | list) or not 1 <= len(self.lumps) <= MAX_LUMPS:
            raise ValueError(f"load.lumps: must be a list of 1 to {MAX_LUMPS} lumps")
        if not all(isinstance(lp, UnbalanceLump) for lp in self.lumps):
            raise ValueError("load.lumps: every entry must be an UnbalanceLump")
        object.__setattr__(self, "lumps", tuple(self.lumps))
        if self.foot_mu is not None:
            check_range("load.foot_mu", self.foot_mu, 0.0, 3.0, lo_open=True)
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"load.name = {self.name!r}: must be a non-empty string")

    @property
    def unbalance_mass(self) -> float:
        return sum(lp.mass for lp in self.lumps)

    def unbalance_moment(self) -> float:
        """|sum m r e^{i angle}|: the static unbalance (kg m) of the lumps."""
        re = sum(lp.mass * lp.radius * math.cos(lp.angle_rad) for lp in self.lumps)
        im = sum(lp.mass * lp.radius * math.sin(lp.angle_rad) for lp in self.lumps)
        return math.hypot(re, im)

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["lumps"] = [asdict(lp) for lp in self.lumps]
        return d

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> LoadSpec:
        if not isinstance(data, Mapping):
            raise ValueError(f"load spec = {data!r}: must be a mapping")
        allowed = {"laundry_mass", "lumps", "foot_mu", "name"}
        unknown = set(data) - allowed
        if unknown:
            raise ValueError(f"load spec: unknown key(s) {sorted(unknown)}; allowed: "
                             f"{sorted(allowed)}")
        kwargs = dict(data)
        if "lumps" in kwargs:
            raw = kwargs["lumps"]
            if not isinstance(raw, list | tuple):
                raise ValueError("load.lumps: must be a list of mappings")
            lumps = []
            lump_keys = {"mass", "radius", "axial", "angle_deg"}
            for i, lp in enumerate(raw):
                if not isinstance(lp, Mapping) or set(lp) - lump_keys:
                    raise ValueError(f"load.lumps[{i}] = {lp!r}: must be a mapping with keys "
                                     f"from {sorted(lump_keys)}")
                try:
                    lumps.append(UnbalanceLump(**lp))
                except ValueError as exc:
                    raise ValueError(f"load.lumps[{i}]: {exc}") from None
            kwargs["lumps"] = tuple(lumps)
        return cls(**kwargs)


DEFAULT_LOAD = LoadSpec()

#: The machine's default foot friction; a load with ``foot_mu = None`` stands on it.
DEFAULT_FOOT_MU: float = CabinetParams().foot_mu
