"""Wet loads for SpinControl: the laundry as it reaches the spin, dry mass plus water.

SpinCycle's :class:`~washenv.loads.spec.LoadSpec` is a mass distribution and nothing
more. SpinControl extracts the water, so its load says what the laundry is made of:

- ``dry_mass``: all the dry laundry in the drum (kg, the lumps' included), up to the
  machine's 7 kg capacity;
- ``rmc0``: its remaining moisture content (kg of water per kg dry) at the distribution
  plateau, where the episode starts;
- ``lumps``: the items bunched in one place (a towel, a pair of jeans), each with its dry
  mass, where it lies in the drum, and ``release``: how fast its fabric gives its water
  relative to the rest (below 1: slower, so the lump stays heavy while the rest dries);
- ``foot_mu``: the floor the machine stands on (None: the machine's default).

A lump's wet mass is ``dry_mass (1 + rmc0)``; what is not in a lump is spread evenly.
:class:`WetLoadDistribution` draws them from typed, bounded features, as
:class:`~washenv.loads.distribution.LoadDistribution` does for SpinCycle.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from washenv.loads.distribution import ChoiceFeature, UniformFeature, draw_name, parse_features
from washenv.loads.spec import DEFAULT_FOOT_MU, parse_lumps
from washenv.params import check_range
from washenv.rng import as_rng

MAX_WET_LUMPS = 3
CAPACITY_KG = 7.0  # the machine's rated dry load


@dataclass(frozen=True)
class WetLump:
    dry_mass: float = 0.3  # kg
    radius: float = 0.22  # m from the drum axis
    axial: float = 0.0  # -1 back .. +1 front
    angle_deg: float = 0.0  # in the drum's y-z plane at t = 0, from +y towards +z
    release: float = 1.0  # water release rate relative to the spread laundry

    def __post_init__(self) -> None:
        check_range("lump.dry_mass", self.dry_mass, 0.0, 3.0, lo_open=True, unit="kg")
        check_range("lump.radius", self.radius, 0.0, 0.4, lo_open=True, unit="m")
        check_range("lump.axial", self.axial, -1.0, 1.0)
        check_range("lump.angle_deg", self.angle_deg, -360.0, 360.0, unit="deg")
        check_range("lump.release", self.release, 0.1, 10.0)


@dataclass(frozen=True)
class WetLoad:
    dry_mass: float = 4.0
    rmc0: float = 1.0
    lumps: tuple[WetLump, ...] = (WetLump(),)
    foot_mu: float | None = None
    name: str = "default"

    def __post_init__(self) -> None:
        check_range("load.dry_mass", self.dry_mass, 0.0, CAPACITY_KG, lo_open=True, unit="kg")
        check_range("load.rmc0", self.rmc0, 0.3, 3.0, unit="kg/kg")
        if not isinstance(self.lumps, tuple | list) or not 1 <= len(self.lumps) <= MAX_WET_LUMPS:
            raise ValueError(f"load.lumps: must be a list of 1 to {MAX_WET_LUMPS} lumps")
        if not all(isinstance(lp, WetLump) for lp in self.lumps):
            raise ValueError("load.lumps: every entry must be a WetLump")
        object.__setattr__(self, "lumps", tuple(self.lumps))
        in_lumps = sum(lp.dry_mass for lp in self.lumps)
        if in_lumps >= self.dry_mass:
            raise ValueError(f"load.lumps: {in_lumps:g} kg of dry lumps must be less than "
                             f"load.dry_mass = {self.dry_mass:g} kg (the rest is spread)")
        if self.foot_mu is not None:
            check_range("load.foot_mu", self.foot_mu, 0.0, 3.0, lo_open=True)
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"load.name = {self.name!r}: must be a non-empty string")

    def unbalance_moment(self) -> float:
        """|sum m r e^{i angle}| of the wet lumps at the start (kg m)."""
        wet = 1.0 + self.rmc0
        re = sum(lp.dry_mass * wet * lp.radius * math.cos(math.radians(lp.angle_deg))
                 for lp in self.lumps)
        im = sum(lp.dry_mass * wet * lp.radius * math.sin(math.radians(lp.angle_deg))
                 for lp in self.lumps)
        return math.hypot(re, im)

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["lumps"] = [asdict(lp) for lp in self.lumps]
        return d

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> WetLoad:
        if not isinstance(data, Mapping):
            raise ValueError(f"wet load spec = {data!r}: must be a mapping")
        allowed = {"dry_mass", "rmc0", "lumps", "foot_mu", "name"}
        unknown = set(data) - allowed
        if unknown:
            raise ValueError(f"wet load spec: unknown key(s) {sorted(unknown)}; allowed: "
                             f"{sorted(allowed)}")
        kwargs = parse_lumps(data, WetLump)
        try:
            return cls(**kwargs)
        except TypeError as exc:
            raise ValueError(f"wet load spec: {exc}") from None


def is_wet(data: Mapping[str, Any]) -> bool:
    """Whether a load mapping (``to_dict``) is a :class:`WetLoad`'s."""
    return "rmc0" in data


#: The features of a WetLoadDistribution, in sampling order (per lump: dry mass, radius,
#: axial, angle, release).
WET_FEATURES: tuple[str, ...] = (
    "dry_mass", "rmc0", "n_lumps", "lump_dry_mass", "lump_radius", "lump_axial",
    "lump_angle_deg", "lump_release", "foot_mu")


@dataclass(frozen=True)
class WetLoadDistribution:
    """A named distribution of wet loads, one typed, bounded feature per quantity.
    ``contains`` is its support: every feature of every lump in bounds."""

    name: str
    features: Mapping[str, UniformFeature | ChoiceFeature]

    def __post_init__(self) -> None:
        if set(self.features) != set(WET_FEATURES):
            raise ValueError(f"wet distribution {self.name}: features must be exactly "
                             f"{list(WET_FEATURES)}")
        choices = self.features["n_lumps"].choices  # type: ignore[union-attr]
        for c in choices:
            if not isinstance(c, int) or isinstance(c, bool) or not 1 <= c <= MAX_WET_LUMPS:
                raise ValueError(f"feature n_lumps.choices: {c!r} must be an integer in "
                                 f"[1, {MAX_WET_LUMPS}]")
        most = max(choices) * self.features["lump_dry_mass"].upper  # type: ignore[union-attr]
        least = self.features["dry_mass"].lower  # type: ignore[union-attr]
        if most >= least:
            raise ValueError(f"wet distribution {self.name}: {max(choices)} lumps of up to "
                             f"{most / max(choices):g} kg must weigh less than the lightest "
                             f"load, dry_mass.lower = {least:g} kg")

    def sample(self, rng: np.random.Generator | int, index: int = 0, *,
               seed: int | None = None) -> WetLoad:
        g = as_rng(rng)
        f = self.features
        dry = f["dry_mass"].sample(g)
        rmc0 = f["rmc0"].sample(g)
        n = int(f["n_lumps"].sample(g))
        lumps = tuple(WetLump(f["lump_dry_mass"].sample(g), f["lump_radius"].sample(g),
                              f["lump_axial"].sample(g), f["lump_angle_deg"].sample(g),
                              f["lump_release"].sample(g)) for _ in range(n))
        return WetLoad(dry, rmc0, lumps, f["foot_mu"].sample(g), draw_name(self.name, index,
                                                                            seed))

    def outside_features(self, spec: WetLoad) -> list[str]:
        """The features in which ``spec`` lies outside the support (empty when inside)."""
        f = self.features
        mu = DEFAULT_FOOT_MU if spec.foot_mu is None else spec.foot_mu
        out = [k for k, v in (("dry_mass", spec.dry_mass), ("rmc0", spec.rmc0),
                              ("n_lumps", len(spec.lumps)), ("foot_mu", mu))
               if not f[k].contains(v)]
        for key, attr in (("lump_dry_mass", "dry_mass"), ("lump_radius", "radius"),
                          ("lump_axial", "axial"), ("lump_angle_deg", "angle_deg"),
                          ("lump_release", "release")):
            if not all(f[key].contains(getattr(lp, attr)) for lp in spec.lumps):
                out.append(key)
        return out

    def contains(self, spec: WetLoad) -> bool:
        return not self.outside_features(spec)

    def to_dict(self) -> dict[str, Any]:
        return {k: f.to_dict() for k, f in self.features.items()}

    @classmethod
    def from_dict(cls, name: str, data: Mapping[str, Any], *,
                  source: str = "features") -> WetLoadDistribution:
        return cls(name, parse_features(data, WET_FEATURES, ("n_lumps",), source))
