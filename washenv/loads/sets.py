"""Load sets: the named train / validation / test / paper loads, read from YAML.

A :class:`LoadSet` is either a :class:`~washenv.loads.distribution.LoadDistribution`
(training samples from it) or a fixed list of loads (validation, test, the paper's
case). Load sets live in ``configs/loads/<name>.yaml``; the format is described at the
top of each file and in :func:`load_set`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from washenv import ENV_ID, SPIN_CONTROL_ID
from washenv.loads.distribution import LoadDistribution
from washenv.loads.spec import LoadSpec
from washenv.loads.wet import WetLoad, WetLoadDistribution
from washenv.params import CONFIG_DIR, config_file, read_yaml

LOAD_DIR: Path = CONFIG_DIR / "loads"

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
    distribution: LoadDistribution | WetLoadDistribution | None = None
    loads: tuple[LoadSpec | WetLoad, ...] = ()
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
            if not isinstance(self.distribution, LoadDistribution | WetLoadDistribution) \
                    or self.loads:
                raise ValueError(f"load set {self.name}: a distribution set needs a "
                                 "LoadDistribution and no fixed loads")
        else:
            if self.distribution is not None or not self.loads:
                raise ValueError(f"load set {self.name}: a fixed set needs a non-empty list "
                                 "of loads and no distribution")
            if not (all(isinstance(ld, LoadSpec) for ld in self.loads)
                    or all(isinstance(ld, WetLoad) for ld in self.loads)):
                raise ValueError(f"load set {self.name}: every load must be a LoadSpec, or "
                                 "every load a WetLoad")
            names = [ld.name for ld in self.loads]
            dupes = sorted({n for n in names if names.count(n) > 1})
            if dupes:
                raise ValueError(f"load set {self.name}: load names must be unique, "
                                 f"repeated: {dupes}")

    @property
    def wet(self) -> bool:
        """A set of SpinControl's wet loads (``load: wet`` in its file)."""
        return isinstance(self.distribution, WetLoadDistribution) or bool(
            self.loads and isinstance(self.loads[0], WetLoad))

    @property
    def env_id(self) -> str:
        """The env whose loads these are, as the set's file declares (``load: wet``:
        SpinControl's; dry, the default: SpinCycle's)."""
        return SPIN_CONTROL_ID if self.wet else ENV_ID

    @classmethod
    def from_distribution(cls, dist: LoadDistribution | WetLoadDistribution,
                          description: str = "") -> LoadSet:
        return cls(dist.name, "distribution", distribution=dist, description=description)

    @classmethod
    def fixed(cls, name: str, loads: Sequence[LoadSpec | WetLoad],
              description: str = "") -> LoadSet:
        return cls(name, "fixed", loads=tuple(loads), description=description)

    def __len__(self) -> int:
        if self.kind != "fixed":
            raise TypeError(f"load set {self.name} is a distribution and has no length")
        return len(self.loads)

    def evaluation_loads(self, episodes: int | None, seed: int) -> list[Any]:
        """The loads of an evaluation of ``episodes`` episodes; None: one per load of a
        fixed set, 10 draws of a distribution (what the harness plans and its figures
        read back)."""
        n = episodes if episodes is not None else (len(self) if self.kind == "fixed" else 10)
        return self.loads_for(n, seed)

    def loads_for(self, n_episodes: int, seed: int) -> list[Any]:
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

    def contains(self, spec: Any) -> bool:
        """Distribution: is ``spec`` in its support. Fixed: is it one of the loads (any name)."""
        if self.kind == "distribution":
            assert self.distribution is not None
            return bool(self.distribution.contains(spec))
        return any(replace(spec, name=ld.name) == ld for ld in self.loads)


def is_test_split(name_or_path: str | Path) -> bool:
    """Whether a load-set name or YAML path names a held-out test split (``test``,
    ``test-id``, SpinControl's ``spin-test``, ``spin-test-id``: any name or file stem
    starting with 'test', or with 'spin-test'). Nothing is trained, tuned or selected on
    one; only the harness scores it."""
    def held_out(text: str) -> bool:
        text = text.lower()
        return text.startswith("test") or text.removeprefix("spin-").startswith("test")

    name = str(name_or_path)
    return held_out(name) or held_out(Path(name).stem)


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
    allowed = {"kind", "name", "description", "load", body}
    load_kind = data.get("load", "dry")
    if load_kind not in ("dry", "wet"):
        raise ValueError(f"{src}: load = {load_kind!r}: must be 'dry' (SpinCycle's loads, "
                         "the default) or 'wet' (SpinControl's)")
    wet = load_kind == "wet"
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
        dist: LoadDistribution | WetLoadDistribution = (
            WetLoadDistribution if wet else LoadDistribution).from_dict(
                name, data["features"], source=f"{src}: features")
        return replace(LoadSet.from_distribution(dist, description), source=src)
    raw = data["loads"]
    if not isinstance(raw, list) or not raw:
        raise ValueError(f"{src}: loads: must be a non-empty list of load mappings")
    loads = []
    for i, item in enumerate(raw):
        where = f"{src}: loads[{i}]"
        if not isinstance(item, Mapping):
            raise ValueError(f"{where}: must be a mapping, got {item!r}")
        needed = ("name", "dry_mass", "rmc0", "lumps") if wet else ("name", "laundry_mass",
                                                                    "lumps")
        lacking = [k for k in needed if k not in item]
        if lacking:
            raise ValueError(f"{where}: missing key(s) {lacking}")
        lumps = item["lumps"]
        lump_keys = (("dry_mass", "radius", "axial", "angle_deg", "release") if wet
                     else ("mass", "radius", "axial", "angle_deg"))
        if isinstance(lumps, list):
            for j, lp in enumerate(lumps):
                if isinstance(lp, Mapping):
                    short = [k for k in lump_keys if k not in lp]
                    if short:
                        raise ValueError(f"{where}.lumps[{j}]: missing key(s) {short}")
        try:
            loads.append(WetLoad.from_dict(item) if wet else LoadSpec.from_dict(item))
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{where} ({item.get('name')!r}): {exc}") from None
    try:
        return replace(LoadSet.fixed(name, loads, description), source=src)
    except ValueError as exc:
        raise ValueError(f"{src}: loads: {exc}") from None


def _resolve_load_set(name_or_path: str | Path) -> Path:
    return config_file(name_or_path, LOAD_DIR, "load set")
