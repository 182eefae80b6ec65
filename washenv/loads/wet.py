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

**Static and couple.** Lumps unbalance the drum two ways. Their total first moment
``sum m r e^{i angle}`` is the *static* unbalance (kg m): it turns the drum's centre of
mass off its axis, and the drive's torque ripple reads it. Their moment along the axis,
``sum m r a e^{i angle}`` (``a`` the axial place, -1 back .. +1 front), is the *couple*
(kg m at the drum's ends): a heavy item balled at the back and another at the door, on
opposite sides, rock the tub about its vertical and transverse axes with almost no
static unbalance, so the ripple barely sees them, and they walk the cabinet. A load's
``couple_dominated`` says its couple exceeds its static unbalance.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from washenv.loads.distribution import ChoiceFeature, UniformFeature, draw_name, parse_features
from washenv.loads.spec import DEFAULT_FOOT_MU, LoadFamily, parse_lumps, static_unbalance
from washenv.params import bounded, check_bounds, check_keys, check_range
from washenv.rng import as_rng

MAX_WET_LUMPS = 3
CAPACITY_KG = 7.0  # the machine's rated dry load


@dataclass(frozen=True)
class WetLump:
    dry_mass: float = bounded(0.3, 0.0, 3.0, lo_open=True, unit="kg")
    # From the drum axis.
    radius: float = bounded(0.22, 0.0, 0.4, lo_open=True, unit="m")
    # -1 back .. +1 front.
    axial: float = bounded(0.0, -1.0, 1.0)
    # In the drum's y-z plane at t = 0, from +y towards +z.
    angle_deg: float = bounded(0.0, -360.0, 360.0, unit="deg")
    # Water release rate relative to the spread laundry.
    release: float = bounded(1.0, 0.1, 10.0)

    def __post_init__(self) -> None:
        check_bounds(self, "lump")


@dataclass(frozen=True)
class WetLoad(LoadFamily):
    dry_mass: float = 4.0
    rmc0: float = 1.0
    lumps: tuple[WetLump, ...] = (WetLump(),)
    foot_mu: float | None = None
    name: str = "default"

    def __post_init__(self) -> None:
        check_range("load.dry_mass", self.dry_mass, 0.0, CAPACITY_KG, lo_open=True, unit="kg")
        check_range("load.rmc0", self.rmc0, 0.3, 3.0, unit="kg/kg")
        self._check_shared(WetLump, MAX_WET_LUMPS)
        in_lumps = sum(lp.dry_mass for lp in self.lumps)
        if in_lumps >= self.dry_mass:
            raise ValueError(f"load.lumps: {in_lumps:g} kg of dry lumps must be less than "
                             f"load.dry_mass = {self.dry_mass:g} kg (the rest is spread)")

    def unbalance_moment(self) -> float:
        """|sum m r e^{i angle}| of the wet lumps at the start (kg m)."""
        wet = 1.0 + self.rmc0
        return static_unbalance((lp.dry_mass * wet, lp) for lp in self.lumps)

    def couple_moment(self) -> float:
        """|sum m r a e^{i angle}| of the wet lumps at the start (kg m at the drum's ends;
        a is the axial place, -1 .. +1)."""
        wet = 1.0 + self.rmc0
        return abs(sum(lp.dry_mass * wet * lp.radius * lp.axial
                       * complex(math.cos(math.radians(lp.angle_deg)),
                                 math.sin(math.radians(lp.angle_deg))) for lp in self.lumps))

    @property
    def couple_dominated(self) -> bool:
        """Whether the couple exceeds the static unbalance (what the torque ripple reads)."""
        return self.couple_moment() > self.unbalance_moment()

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> WetLoad:
        if not isinstance(data, Mapping):
            raise ValueError(f"wet load spec = {data!r}: must be a mapping")
        check_keys("wet load spec", data, ("dry_mass", "rmc0", "lumps", "foot_mu", "name"))
        kwargs = parse_lumps(data, WetLump)
        try:
            return cls(**kwargs)
        except TypeError as exc:
            raise ValueError(f"wet load spec: {exc}") from None


#: The features of a WetLoadDistribution, in sampling order (per lump: dry mass, radius,
#: axial, the axial place at an end of the drum, angle, release).
WET_FEATURES: tuple[str, ...] = (
    "dry_mass", "rmc0", "n_lumps", "lump_layout", "lump_dry_mass", "lump_radius",
    "lump_axial", "lump_end_axial", "lump_angle_deg", "lump_release", "foot_mu")
#: ``lump_layout``'s choices: every lump anywhere along the drum (``lump_axial``), or the
#: first two at its ends, the first at the back and the second at the door
#: (``lump_end_axial``, its sign by the end), as a heavy item balled at the back and
#: another at the door lie. Where around the drum each lies stays uniform: opposite
#: sides make a couple, the same side a static unbalance.
LAYOUTS: tuple[str, ...] = ("scattered", "ends")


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
        layouts = self.features["lump_layout"].choices  # type: ignore[union-attr]
        if not set(layouts) <= set(LAYOUTS):
            raise ValueError(f"feature lump_layout.choices = {list(layouts)}: each must be "
                             f"one of {list(LAYOUTS)}")
        end, axial = self.features["lump_end_axial"], self.features["lump_axial"]
        lo, hi = getattr(end, "lower", None), getattr(end, "upper", None)
        if lo is None or hi is None or not 0 <= lo <= hi <= 1.0 or \
                not axial.contains(hi) or not axial.contains(-hi):
            raise ValueError(f"feature lump_end_axial: [{lo}, {hi}] must lie in [0, 1] and "
                             "within lump_axial's bounds (an end lump lies inside the "
                             "support)")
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
        layout = f["lump_layout"].sample(g)
        lumps = []
        for i in range(n):
            mass, radius = f["lump_dry_mass"].sample(g), f["lump_radius"].sample(g)
            axial, end = f["lump_axial"].sample(g), f["lump_end_axial"].sample(g)
            if layout == "ends" and n >= 2 and i < 2:
                axial = end if i else -end
            lumps.append(WetLump(mass, radius, axial, f["lump_angle_deg"].sample(g),
                                 f["lump_release"].sample(g)))
        return WetLoad(dry, rmc0, tuple(lumps), f["foot_mu"].sample(g),
                       draw_name(self.name, index, seed))

    def outside_features(self, spec: WetLoad) -> list[str]:
        """The features in which ``spec`` lies outside the support (empty when inside).
        The layout is no feature of a load's own (an end lump's place lies within
        ``lump_axial``'s bounds): it is never the reason."""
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
        return cls(name, parse_features(data, WET_FEATURES, ("n_lumps", "lump_layout"), source))
