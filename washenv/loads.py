"""Laundry loads: typed, bounded load specs (laundry mass and lumped unbalance masses).

A lump's ``axial`` position runs from -1 (back of the drum) to +1 (front, the door);
its ``angle_deg`` is its angular position in the drum's y-z plane at t = 0, measured
from +y towards +z.

Below the load specs: typed, bounded features (:class:`UniformFeature`,
:class:`ChoiceFeature`), a :class:`LoadDistribution` over loads, and :class:`LoadSet`
(a distribution or a fixed list) read from ``configs/loads/<name>.yaml`` by
:func:`load_set`: ``train`` (a distribution), ``validation``, ``test`` and ``paper``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from washenv.params import CONFIG_DIR, CabinetParams, check_range, config_file, read_yaml
from washenv.rng import as_rng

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


# ---------------------------------------------------------------------------------------
# Load distributions and load sets (train / validation / test / paper).
#
# In the style of CARL's context features: every varied quantity of a load is a typed,
# bounded feature with a default and a distribution. A ``LoadDistribution`` names one
# feature per quantity; a ``LoadSet`` is either such a distribution (training samples
# from it) or a fixed list of loads (validation, test, the paper's case). Load sets live
# in ``configs/loads/<name>.yaml``; the format is described at the top of each file and
# in :func:`load_set`.
# ---------------------------------------------------------------------------------------

#: The machine's default foot friction; a load with ``foot_mu = None`` stands on it.
DEFAULT_FOOT_MU: float = CabinetParams().foot_mu

LOAD_DIR: Path = CONFIG_DIR / "loads"

#: Physical bounds of the features a LoadDistribution uses, as LoadSpec / UnbalanceLump
#: validate them: name -> (low, high, low_open, unit).
PHYSICAL_BOUNDS: dict[str, tuple[float, float, bool, str]] = {
    "laundry_mass": (0.0, 10.0, False, "kg"),
    "lump_mass": (0.0, 3.0, True, "kg"),
    "lump_radius": (0.0, 0.4, True, "m"),
    "lump_axial": (-1.0, 1.0, False, ""),
    "lump_angle_deg": (-360.0, 360.0, False, "deg"),
    "foot_mu": (0.0, 3.0, True, ""),
}


def _as_rng(rng: np.random.Generator | int) -> np.random.Generator:
    return as_rng(rng)


def _is_number(value: Any) -> bool:
    return (isinstance(value, int | float | np.integer | np.floating)
            and not isinstance(value, bool) and math.isfinite(float(value)))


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
            if not _is_number(v):
                raise ValueError(f"feature {self.name}.{attr} = {v!r}: must be a finite number")
            object.__setattr__(self, attr, float(v))
        if self.lower > self.upper:
            raise ValueError(f"feature {self.name}: lower = {self.lower} must be <= "
                             f"upper = {self.upper}")
        if not self.lower <= self.default <= self.upper:
            raise ValueError(f"feature {self.name}: default = {self.default} must lie in "
                             f"[lower, upper] = [{self.lower}, {self.upper}]")
        if self.period is not None:
            if not _is_number(self.period) or self.period <= 0:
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
        return float(_as_rng(rng).uniform(self.lower, self.upper))

    def contains(self, value: float | None) -> bool:
        if value is None or not _is_number(value):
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
        return self.choices[int(_as_rng(rng).integers(len(self.choices)))]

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
        g = _as_rng(rng)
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
        if not isinstance(data, Mapping):
            raise ValueError(f"{source}: must be a mapping of features, "
                             f"got {type(data).__name__}")
        unknown = set(data) - set(DISTRIBUTION_FEATURES)
        if unknown:
            raise ValueError(f"{source}: unknown feature(s) {sorted(map(str, unknown))}; "
                             f"allowed: {list(DISTRIBUTION_FEATURES)}")
        missing = [k for k in DISTRIBUTION_FEATURES if k not in data]
        if missing:
            raise ValueError(f"{source}: missing feature(s) {missing}")
        feats: dict[str, Feature] = {}
        for key in DISTRIBUTION_FEATURES:
            raw = data[key]
            where = f"{source}.{key}"
            if not isinstance(raw, Mapping):
                raise ValueError(f"{where}: must be a mapping, got {raw!r}")
            if key == "n_lumps":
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
                if key == "n_lumps":
                    choices = raw["choices"]
                    if not isinstance(choices, list) or not choices:
                        raise ValueError(f"feature {key}.choices = {choices!r}: must be a "
                                         "non-empty list")
                    feats[key] = ChoiceFeature(key, tuple(choices),
                                               raw.get("default", choices[0]))
                else:
                    lo, hi = raw["lower"], raw["upper"]
                    default = raw.get("default")
                    if default is None:  # the midpoint (a bad bound is named below)
                        both = _is_number(lo) and _is_number(hi)
                        default = (float(lo) + float(hi)) / 2 if both else lo
                    feats[key] = UniformFeature(key, lo, hi, default, raw.get("period"))
            except (ValueError, TypeError) as exc:
                raise ValueError(f"{where}: {exc}") from None
        return cls(name, **feats)  # type: ignore[arg-type]


LOAD_SET_KINDS: tuple[str, ...] = ("distribution", "fixed")


@dataclass(frozen=True)
class LoadSet:
    """A named set of loads: a distribution to sample from, or a fixed list of loads.

    ``loads_for(n_episodes, seed)`` gives the loads of an evaluation or training run:
    deterministic in ``seed`` in any process (a distribution draws with
    ``np.random.default_rng(seed)`` and names draw ``i`` ``<name>-s<seed>-<i>``, see
    :func:`draw_name`; a fixed set cycles its loads in order, keeps their names and
    ignores the seed).
    """

    name: str
    kind: str
    distribution: LoadDistribution | None = None
    loads: tuple[LoadSpec, ...] = ()
    description: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"load set name = {self.name!r}: must be a non-empty string")
        if self.kind not in LOAD_SET_KINDS:
            raise ValueError(f"load set {self.name}: kind = {self.kind!r} must be one of "
                             f"{list(LOAD_SET_KINDS)}")
        object.__setattr__(self, "loads", tuple(self.loads))
        if self.kind == "distribution":
            if not isinstance(self.distribution, LoadDistribution) or self.loads:
                raise ValueError(f"load set {self.name}: a distribution set needs a "
                                 "LoadDistribution and no fixed loads")
        else:
            if self.distribution is not None or not self.loads:
                raise ValueError(f"load set {self.name}: a fixed set needs a non-empty list "
                                 "of loads and no distribution")
            if not all(isinstance(ld, LoadSpec) for ld in self.loads):
                raise ValueError(f"load set {self.name}: every load must be a LoadSpec")
            names = [ld.name for ld in self.loads]
            dupes = sorted({n for n in names if names.count(n) > 1})
            if dupes:
                raise ValueError(f"load set {self.name}: load names must be unique, "
                                 f"repeated: {dupes}")

    @classmethod
    def from_distribution(cls, dist: LoadDistribution, description: str = "") -> LoadSet:
        return cls(dist.name, "distribution", distribution=dist, description=description)

    @classmethod
    def fixed(cls, name: str, loads: Sequence[LoadSpec], description: str = "") -> LoadSet:
        return cls(name, "fixed", loads=tuple(loads), description=description)

    def __len__(self) -> int:
        if self.kind != "fixed":
            raise TypeError(f"load set {self.name} is a distribution and has no length")
        return len(self.loads)

    def loads_for(self, n_episodes: int, seed: int) -> list[LoadSpec]:
        """The loads of ``n_episodes`` episodes: same seed, same list (any process)."""
        if not isinstance(n_episodes, int | np.integer) or isinstance(n_episodes, bool) \
                or n_episodes < 0:
            raise ValueError(f"n_episodes = {n_episodes!r}: must be a non-negative integer")
        if not isinstance(seed, int | np.integer) or isinstance(seed, bool) or seed < 0:
            raise ValueError(f"seed = {seed!r}: must be a non-negative integer")
        if self.kind == "fixed":
            return [self.loads[i % len(self.loads)] for i in range(int(n_episodes))]
        assert self.distribution is not None
        rng = np.random.default_rng(int(seed))
        return [self.distribution.sample(rng, index=i, seed=int(seed))
                for i in range(int(n_episodes))]

    def contains(self, spec: LoadSpec) -> bool:
        """Distribution: is ``spec`` in its support. Fixed: is it one of the loads (any name)."""
        if self.kind == "distribution":
            assert self.distribution is not None
            return self.distribution.contains(spec)
        return any(replace(spec, name=ld.name) == ld for ld in self.loads)


def available_load_sets() -> list[str]:
    """The names of the load sets in ``configs/loads``."""
    return sorted(p.stem for p in LOAD_DIR.glob("*.yaml"))


def load_set(name_or_path: str | Path) -> LoadSet:
    """Read a load set: ``configs/loads/<name>.yaml`` or a path to a YAML file.

    Format (a mapping; ``name`` defaults to the file's stem, ``description`` is free text)::

        kind: distribution
        features:
          laundry_mass:   {lower: 2.0, upper: 5.0, default: 4.0}       # kg
          n_lumps:        {choices: [1], default: 1}
          lump_mass:      {lower: 0.3, upper: 0.8, default: 0.5}       # kg
          lump_radius:    {lower: 0.16, upper: 0.24, default: 0.22}    # m
          lump_axial:     {lower: -0.5, upper: 0.5, default: 0.0}      # -1 back .. +1 front
          lump_angle_deg: {lower: 0.0, upper: 360.0, default: 0.0, period: 360.0}
          foot_mu:        {lower: 0.4, upper: 0.7, default: 0.5}

    or::

        kind: fixed
        loads:
          - name: heavy-1.2kg          # unique within the set
            laundry_mass: 4.0          # kg
            foot_mu: null              # optional; null = the machine's default
            lumps:
              - {mass: 1.2, radius: 0.22, axial: 0.0, angle_deg: 0.0}

    Any problem (no such file, not a mapping, unknown or missing key, value out of
    range) raises ValueError naming the file and the key.
    """
    path = _resolve_load_set(name_or_path)
    src = str(path)
    data = read_yaml(path)  # ValueError naming the file: invalid YAML, duplicate keys
    if not isinstance(data, Mapping):
        raise ValueError(f"{src}: must hold a mapping with key 'kind', "
                         f"got {type(data).__name__}")
    kind = data.get("kind")
    if kind not in LOAD_SET_KINDS:
        raise ValueError(f"{src}: kind = {kind!r}: must be one of {list(LOAD_SET_KINDS)}")
    body = "features" if kind == "distribution" else "loads"
    allowed = {"kind", "name", "description", body}
    unknown = set(data) - allowed
    if unknown:
        raise ValueError(f"{src}: unknown key(s) {sorted(map(str, unknown))}; allowed for "
                         f"kind {kind}: {sorted(allowed)}")
    if body not in data:
        raise ValueError(f"{src}: missing key {body!r} (required for kind {kind})")
    name = data.get("name", path.stem)
    description = data.get("description", "")
    if not isinstance(name, str) or not name:
        raise ValueError(f"{src}: name = {name!r}: must be a non-empty string")
    if not isinstance(description, str):
        raise ValueError(f"{src}: description: must be a string")
    if kind == "distribution":
        dist = LoadDistribution.from_dict(name, data["features"], source=f"{src}: features")
        return replace(LoadSet.from_distribution(dist, description), source=src)
    raw = data["loads"]
    if not isinstance(raw, list) or not raw:
        raise ValueError(f"{src}: loads: must be a non-empty list of load mappings")
    loads = []
    for i, item in enumerate(raw):
        where = f"{src}: loads[{i}]"
        if not isinstance(item, Mapping):
            raise ValueError(f"{where}: must be a mapping, got {item!r}")
        lacking = [k for k in ("name", "laundry_mass", "lumps") if k not in item]
        if lacking:
            raise ValueError(f"{where}: missing key(s) {lacking}")
        lumps = item["lumps"]
        if isinstance(lumps, list):
            for j, lp in enumerate(lumps):
                if isinstance(lp, Mapping):
                    short = [k for k in ("mass", "radius", "axial", "angle_deg") if k not in lp]
                    if short:
                        raise ValueError(f"{where}.lumps[{j}]: missing key(s) {short}")
        try:
            loads.append(LoadSpec.from_dict(item))
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{where} ({item.get('name')!r}): {exc}") from None
    try:
        return replace(LoadSet.fixed(name, loads, description), source=src)
    except ValueError as exc:
        raise ValueError(f"{src}: loads: {exc}") from None


def _resolve_load_set(name_or_path: str | Path) -> Path:
    return config_file(name_or_path, LOAD_DIR, "load set")
