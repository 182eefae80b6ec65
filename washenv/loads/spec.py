"""Laundry loads: typed, bounded load specs (laundry mass and lumped unbalance masses), and
what the two tasks' loads share (:class:`LoadFamily`: the lumps, the floor, the name, the
static unbalance and the dict form; SpinControl's wet load is ``washenv.loads.wet``).

A lump's ``axial`` position runs from -1 (back of the drum) to +1 (front, the door);
its ``angle_deg`` is its angular position in the drum's y-z plane at t = 0, measured
from +y towards +z.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import asdict, dataclass, fields
from typing import Any, NamedTuple

from washenv.params import CabinetParams, bounded, check_bounds, check_keys, check_range

#: A SpinCycle load (a file's, a distribution's) has 1-4 lumps of up to 3 kg and up to
#: 10 kg of laundry; the plant takes up to 8 lumps of up to 12 kg and 20 kg of laundry,
#: for SpinControl's wet laundry (washenv.laundry.wet_laundry).
MAX_LUMPS = 4
MAX_LAUNDRY_KG = 10.0
MAX_LUMP_KG = 3.0
PLANT_MAX_LUMPS = 8
PLANT_MAX_LAUNDRY_KG = 20.0
#: A wet lump: SpinControl's 3 kg dry at RMC 3 (washenv.loads.wet's bounds).
PLANT_MAX_LUMP_KG = 12.0


@dataclass(frozen=True)
class UnbalanceLump:
    mass: float = bounded(0.5, 0.0, PLANT_MAX_LUMP_KG, lo_open=True, unit="kg")
    radius: float = bounded(0.22, 0.0, 0.4, lo_open=True, unit="m")
    axial: float = bounded(0.0, -1.0, 1.0)
    angle_deg: float = bounded(0.0, -360.0, 360.0, unit="deg")

    def __post_init__(self) -> None:
        check_bounds(self, "lump")

    @property
    def angle_rad(self) -> float:
        return math.radians(self.angle_deg)


class PointLump(NamedTuple):
    """A lump as the plant carries it once a step (Plant.set_rotating_masses): mass
    (kg), radius (m), axial place and angle (deg), as :class:`UnbalanceLump`'s fields.
    Plain data, not checked again: the load it came from was, when it was made."""

    mass: float
    radius: float
    axial: float
    angle_deg: float


def static_unbalance(lumps: Iterable[tuple[float, Any]]) -> float:
    """|sum m r e^{i angle}| (kg m) of (mass, lump) pairs, each lump with ``radius`` and
    ``angle_deg``: the first moment that turns the drum's centre of mass off its axis."""
    pairs = list(lumps)
    re = sum(m * lp.radius * math.cos(math.radians(lp.angle_deg)) for m, lp in pairs)
    im = sum(m * lp.radius * math.sin(math.radians(lp.angle_deg)) for m, lp in pairs)
    return math.hypot(re, im)


class LoadFamily:
    """What every load shares, dry (:class:`LoadSpec`) or wet (``WetLoad``): its lumps,
    each placed by ``radius``, ``axial`` and ``angle_deg``; the floor it stands on
    (``foot_mu``, None: the machine's); its name; and its dict form. A mixin of the two
    frozen dataclasses (each keeps its own fields, in its own order)."""

    lumps: tuple[Any, ...]
    foot_mu: float | None
    name: str

    def _check_shared(self, lump_type: type, max_lumps: int) -> None:
        """The shared fields' checks (ValueError naming the field); the lumps become a
        tuple."""
        if not isinstance(self.lumps, tuple | list) or not 1 <= len(self.lumps) <= max_lumps:
            raise ValueError(f"load.lumps: must be a list of 1 to {max_lumps} lumps")
        if not all(isinstance(lp, lump_type) for lp in self.lumps):
            raise ValueError(f"load.lumps: every entry must be of type {lump_type.__name__}")
        object.__setattr__(self, "lumps", tuple(self.lumps))
        if self.foot_mu is not None:
            check_range("load.foot_mu", self.foot_mu, 0.0, 3.0, lo_open=True)
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"load.name = {self.name!r}: must be a non-empty string")

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)  # type: ignore[call-overload]
        d["lumps"] = [asdict(lp) for lp in self.lumps]
        return d


@dataclass(frozen=True)
class LoadSpec(LoadFamily):
    """One load: evenly spread laundry plus one or more lumped unbalance masses.

    ``foot_mu`` optionally overrides the machine's foot friction for this load (the floor
    the machine stands on is part of the test condition).
    """

    laundry_mass: float = 4.0
    lumps: tuple[UnbalanceLump, ...] = (UnbalanceLump(),)
    foot_mu: float | None = None
    name: str = "default"

    def __post_init__(self) -> None:
        check_range("load.laundry_mass", self.laundry_mass, 0.0, PLANT_MAX_LAUNDRY_KG, unit="kg")
        self._check_shared(UnbalanceLump, PLANT_MAX_LUMPS)

    @property
    def unbalance_mass(self) -> float:
        return sum(lp.mass for lp in self.lumps)

    def unbalance_moment(self) -> float:
        """|sum m r e^{i angle}|: the static unbalance (kg m) of the lumps."""
        return static_unbalance((lp.mass, lp) for lp in self.lumps)

    def check_spin_cycle(self) -> LoadSpec:
        """Itself, if it is a SpinCycle load (1-4 lumps, at most 10 kg of laundry);
        ValueError naming the field otherwise."""
        check_range("load.laundry_mass", self.laundry_mass, 0.0, MAX_LAUNDRY_KG, unit="kg")
        if len(self.lumps) > MAX_LUMPS:
            raise ValueError(f"load.lumps: must be a list of 1 to {MAX_LUMPS} lumps")
        for lp in self.lumps:
            check_range("lump.mass", lp.mass, 0.0, MAX_LUMP_KG, lo_open=True, unit="kg")
        return self

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> LoadSpec:
        if not isinstance(data, Mapping):
            raise ValueError(f"load spec = {data!r}: must be a mapping")
        check_keys("load spec", data, ("laundry_mass", "lumps", "foot_mu", "name"))
        return cls(**parse_lumps(data, UnbalanceLump)).check_spin_cycle()


def parse_lumps(data: Mapping[str, Any], lump_class: type) -> dict[str, Any]:
    """A load mapping's keyword arguments with its ``lumps`` built as ``lump_class``
    (a frozen dataclass); ValueError naming the lump and the keys allowed."""
    kwargs = dict(data)
    if "lumps" in kwargs:
        raw = kwargs["lumps"]
        if not isinstance(raw, list | tuple):
            raise ValueError("load.lumps: must be a list of mappings")
        keys = {f.name for f in fields(lump_class)}
        lumps = []
        for i, lp in enumerate(raw):
            if not isinstance(lp, Mapping) or set(lp) - keys:
                raise ValueError(f"load.lumps[{i}] = {lp!r}: must be a mapping with keys "
                                 f"from {sorted(keys)}")
            try:
                lumps.append(lump_class(**lp))
            except (ValueError, TypeError) as exc:
                raise ValueError(f"load.lumps[{i}]: {exc}") from None
        kwargs["lumps"] = tuple(lumps)
    return kwargs


DEFAULT_LOAD = LoadSpec()

#: The machine's default foot friction; a load with ``foot_mu = None`` stands on it.
DEFAULT_FOOT_MU: float = CabinetParams().foot_mu
