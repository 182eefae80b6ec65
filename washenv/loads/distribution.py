"""Distributions over loads, in the style of CARL's context features.

Every varied quantity of a load is a typed, bounded feature with a default and a
distribution (:class:`UniformFeature`, :class:`ChoiceFeature`); a
:class:`LoadDistribution` names one feature per quantity, samples loads and says
whether a load lies in its support. Draws are named by :func:`draw_name`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from washenv.loads.spec import DEFAULT_FOOT_MU, MAX_LUMPS, LoadSpec, UnbalanceLump
from washenv.params import check_range, is_finite_number
from washenv.rng import as_rng

#: Physical bounds of the features a LoadDistribution uses, as LoadSpec / UnbalanceLump
#: validate them: name -> (low, high, low_open, unit).
PHYSICAL_BOUNDS: Mapping[str, tuple[float, float, bool, str]] = MappingProxyType({
    "laundry_mass": (0.0, 10.0, False, "kg"),
    "lump_mass": (0.0, 3.0, True, "kg"),
    "lump_radius": (0.0, 0.4, True, "m"),
    "lump_axial": (-1.0, 1.0, False, ""),
    "lump_angle_deg": (-360.0, 360.0, False, "deg"),
    "foot_mu": (0.0, 3.0, True, ""),
})


@dataclass(frozen=True)
class UniformFeature:
    """A real-valued feature, uniform on ``[lower, upper]``, with a ``default``.

    ``period`` (optional) makes the feature circular, for angles: ``contains`` first wraps
    a value into ``[lower, lower + period)``. A full circle is ``lower = 0, upper = 360,
    period = 360``. ``lower == upper`` is a constant feature.
    """

    name: str
    lower: float
    upper: float
    default: float
    period: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"feature name = {self.name!r}: must be a non-empty string")
        for attr in ("lower", "upper", "default"):
            v = getattr(self, attr)
            if not is_finite_number(v):
                raise ValueError(f"feature {self.name}.{attr} = {v!r}: must be a finite number")
            object.__setattr__(self, attr, float(v))
        if self.lower > self.upper:
            raise ValueError(f"feature {self.name}: lower = {self.lower} must be <= "
                             f"upper = {self.upper}")
        if not self.lower <= self.default <= self.upper:
            raise ValueError(f"feature {self.name}: default = {self.default} must lie in "
                             f"[lower, upper] = [{self.lower}, {self.upper}]")
        if self.period is not None:
            if not is_finite_number(self.period) or self.period <= 0:
                raise ValueError(f"feature {self.name}.period = {self.period!r}: must be a "
                                 "positive number or null")
            object.__setattr__(self, "period", float(self.period))
            if self.upper - self.lower > self.period:
                raise ValueError(f"feature {self.name}: upper - lower = "
                                 f"{self.upper - self.lower} exceeds period = {self.period}")
        if self.name in PHYSICAL_BOUNDS:
            lo, hi, lo_open, unit = PHYSICAL_BOUNDS[self.name]
            for attr in ("lower", "upper"):
                check_range(f"feature {self.name}.{attr}", getattr(self, attr), lo, hi,
                            lo_open=lo_open, unit=unit)

    def sample(self, rng: np.random.Generator | int) -> float:
        """One draw, uniform on [lower, upper) (the constant itself if lower == upper)."""
        return float(as_rng(rng).uniform(self.lower, self.upper))

    def contains(self, value: float | None) -> bool:
        if value is None or not is_finite_number(value):
            return False
        v = float(value)
        if self.period is not None:
            v = self.lower + (v - self.lower) % self.period
        return self.lower <= v <= self.upper

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"lower": self.lower, "upper": self.upper, "default": self.default}
        if self.period is not None:
            d["period"] = self.period
        return d


@dataclass(frozen=True)
class ChoiceFeature:
    """A discrete feature: one of ``choices``, each equally likely, with a ``default``."""

    name: str
    choices: tuple[Any, ...]
    default: Any

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"feature name = {self.name!r}: must be a non-empty string")
        if not isinstance(self.choices, tuple | list) or not self.choices:
            raise ValueError(f"feature {self.name}.choices = {self.choices!r}: must be a "
                             "non-empty list")
        object.__setattr__(self, "choices", tuple(self.choices))
        if len(set(self.choices)) != len(self.choices):
            raise ValueError(f"feature {self.name}.choices = {list(self.choices)}: "
                             "must not repeat a value")
        if self.default not in self.choices:
            raise ValueError(f"feature {self.name}: default = {self.default!r} must be one "
                             f"of choices = {list(self.choices)}")

    def sample(self, rng: np.random.Generator | int) -> Any:
        return self.choices[int(as_rng(rng).integers(len(self.choices)))]

    def contains(self, value: Any) -> bool:
        return value in self.choices

    def to_dict(self) -> dict[str, Any]:
        return {"choices": list(self.choices), "default": self.default}


Feature = UniformFeature | ChoiceFeature


def draw_name(name: str, index: int, seed: int | None = None) -> str:
    """The name of draw ``index`` from distribution ``name``: ``<name>-s<seed>-<index>``.

    The same draw (same distribution, seed and index) has the same name in any process;
    different draws have different names. Without a seed: ``<name>-<index:06d>``.
    """
    if seed is None:
        return f"{name}-{index:06d}"
    return f"{name}-s{int(seed)}-{int(index)}"


#: The features of a LoadDistribution, in sampling order (per lump: mass, radius, axial,
#: angle).
DISTRIBUTION_FEATURES: tuple[str, ...] = (
    "laundry_mass", "n_lumps", "lump_mass", "lump_radius", "lump_axial", "lump_angle_deg",
    "foot_mu")


@dataclass(frozen=True)
class LoadDistribution:
    """A named distribution of loads: one feature per varied quantity.

    Every lump of a load draws its mass, radius, axial position and angle independently
    from the ``lump_*`` features; ``n_lumps`` says how many lumps. ``contains`` is the
    support: a load is inside when every feature of every lump, the lump count, the
    laundry mass and the foot friction (None = the machine's default) are in bounds.
    """

    name: str
    laundry_mass: UniformFeature
    n_lumps: ChoiceFeature
    lump_mass: UniformFeature
    lump_radius: UniformFeature
    lump_axial: UniformFeature
    lump_angle_deg: UniformFeature
    foot_mu: UniformFeature

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"distribution name = {self.name!r}: must be a non-empty string")
        for key in DISTRIBUTION_FEATURES:
            feat = getattr(self, key)
            want = ChoiceFeature if key == "n_lumps" else UniformFeature
            if not isinstance(feat, want):
                raise ValueError(f"distribution {self.name}: {key} must be a {want.__name__}")
            if feat.name != key:
                raise ValueError(f"distribution {self.name}: feature {key} is named "
                                 f"{feat.name!r}")
        for c in self.n_lumps.choices:
            if not isinstance(c, int) or isinstance(c, bool) or not 1 <= c <= MAX_LUMPS:
                raise ValueError(f"feature n_lumps.choices: {c!r} must be an integer in "
                                 f"[1, {MAX_LUMPS}]")

    @property
    def features(self) -> dict[str, Feature]:
        return {key: getattr(self, key) for key in DISTRIBUTION_FEATURES}

    def default(self) -> LoadSpec:
        """The load of every feature's default (lumps identical, as many as n_lumps' default)."""
        lump = UnbalanceLump(self.lump_mass.default, self.lump_radius.default,
                             self.lump_axial.default, self.lump_angle_deg.default)
        return LoadSpec(self.laundry_mass.default, (lump,) * self.n_lumps.default,
                        self.foot_mu.default, f"{self.name}-default")

    def sample(self, rng: np.random.Generator | int, index: int = 0, *,
               seed: int | None = None) -> LoadSpec:
        """One load drawn with ``rng``, named :func:`draw_name` (``name``, ``seed``, ``index``).

        ``seed`` is the seed ``rng`` was made from, when there is one (``LoadSet.loads_for``
        passes it): the name then identifies the draw in any process.
        """
        g = as_rng(rng)
        laundry = self.laundry_mass.sample(g)
        n = int(self.n_lumps.sample(g))
        lumps = tuple(
            UnbalanceLump(self.lump_mass.sample(g), self.lump_radius.sample(g),
                          self.lump_axial.sample(g), self.lump_angle_deg.sample(g))
            for _ in range(n))
        return LoadSpec(laundry, lumps, self.foot_mu.sample(g),
                        draw_name(self.name, index, seed))

    def contains(self, spec: LoadSpec) -> bool:
        if not isinstance(spec, LoadSpec):
            raise TypeError(f"contains: expected a LoadSpec, got {type(spec).__name__}")
        mu = DEFAULT_FOOT_MU if spec.foot_mu is None else spec.foot_mu
        return (self.laundry_mass.contains(spec.laundry_mass)
                and self.n_lumps.contains(len(spec.lumps))
                and self.foot_mu.contains(mu)
                and all(self.lump_mass.contains(lp.mass)
                        and self.lump_radius.contains(lp.radius)
                        and self.lump_axial.contains(lp.axial)
                        and self.lump_angle_deg.contains(lp.angle_deg)
                        for lp in spec.lumps))

    def outside_features(self, spec: LoadSpec) -> list[str]:
        """The features in which ``spec`` lies outside the support (empty when inside)."""
        mu = DEFAULT_FOOT_MU if spec.foot_mu is None else spec.foot_mu
        out = []
        if not self.laundry_mass.contains(spec.laundry_mass):
            out.append("laundry_mass")
        if not self.n_lumps.contains(len(spec.lumps)):
            out.append("n_lumps")
        for key, attr in (("lump_mass", "mass"), ("lump_radius", "radius"),
                          ("lump_axial", "axial"), ("lump_angle_deg", "angle_deg")):
            feat = getattr(self, key)
            if not all(feat.contains(getattr(lp, attr)) for lp in spec.lumps):
                out.append(key)
        if not self.foot_mu.contains(mu):
            out.append("foot_mu")
        return out

    def to_dict(self) -> dict[str, Any]:
        return {key: f.to_dict() for key, f in self.features.items()}

    @classmethod
    def from_dict(cls, name: str, data: Mapping[str, Any], *,
                  source: str = "features") -> LoadDistribution:
        """Build from ``{feature: {lower, upper[, default][, period]} | {choices[, default]}}``.

        A uniform feature's default is the midpoint when omitted; a choice feature's the
        first choice. Errors name ``source`` and the key.
        """
        feats = parse_features(data, DISTRIBUTION_FEATURES, ("n_lumps",), source)
        return cls(name, **feats)  # type: ignore[arg-type]


def parse_features(data: Mapping[str, Any], names: tuple[str, ...],
                   choice_names: tuple[str, ...], source: str) -> dict[str, Feature]:
    """Features ``names`` (each required) from ``{feature: {lower, upper[, default][,
    period]} | {choices[, default]}}``; ``choice_names`` are the choice features.

    A uniform feature's default is the midpoint when omitted; a choice feature's the
    first choice. Errors name ``source`` and the key.
    """
    if not isinstance(data, Mapping):
        raise ValueError(f"{source}: must be a mapping of features, "
                         f"got {type(data).__name__}")
    unknown = set(data) - set(names)
    if unknown:
        raise ValueError(f"{source}: unknown feature(s) {sorted(map(str, unknown))}; "
                         f"allowed: {list(names)}")
    missing = [k for k in names if k not in data]
    if missing:
        raise ValueError(f"{source}: missing feature(s) {missing}")
    feats: dict[str, Feature] = {}
    for key in names:
        raw = data[key]
        where = f"{source}.{key}"
        if not isinstance(raw, Mapping):
            raise ValueError(f"{where}: must be a mapping, got {raw!r}")
        if key in choice_names:
            allowed, required = {"choices", "default"}, {"choices"}
        else:
            allowed, required = {"lower", "upper", "default", "period"}, {"lower", "upper"}
        bad = set(raw) - allowed
        if bad:
            raise ValueError(f"{where}: unknown key(s) {sorted(map(str, bad))}; "
                             f"allowed: {sorted(allowed)}")
        lacking = sorted(required - set(raw))
        if lacking:
            raise ValueError(f"{where}: missing key(s) {lacking}")
        try:
            if key in choice_names:
                choices = raw["choices"]
                if not isinstance(choices, list) or not choices:
                    raise ValueError(f"feature {key}.choices = {choices!r}: must be a "
                                     "non-empty list")
                feats[key] = ChoiceFeature(key, tuple(choices), raw.get("default", choices[0]))
            else:
                lo, hi = raw["lower"], raw["upper"]
                default = raw.get("default")
                if default is None:  # the midpoint (a bad bound is named below)
                    both = is_finite_number(lo) and is_finite_number(hi)
                    default = (float(lo) + float(hi)) / 2 if both else lo
                feats[key] = UniformFeature(key, lo, hi, default, raw.get("period"))
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{where}: {exc}") from None
    return feats
