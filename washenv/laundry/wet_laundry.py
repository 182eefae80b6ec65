"""The wet laundry of one SpinControl episode: its masses as the water leaves, and what
tumbling does to its lumps.

**Water leaves, masses fall.** Each portion (the evenly spread laundry and each lump)
has its dry mass and its own RMC, extracted by :mod:`washenv.laundry.water` at its own
rate (a lump's ``release``). Its wet mass ``dry (1 + RMC)`` is what the plant carries:
the spread part in the drum link (mass and inertia), the lumps as point masses. So the
drum gets lighter and the unbalance changes during the spin, faster or slower than the
rest as the lumps' fabrics release their water.

**Lumps where they lie.** The plant carries the lumps as forces (``Plant(lump_model=
"forces")``, washenv.plant.kernel.lump_wrench): each lump is a point mass at its own
radius, angle and axial place, its mass folded into the drum link, its static and couple
unbalance exact, so a lump can move (a redistribution) or lose water (every step) without
rebuilding the body: :meth:`Laundry.rotating` is what the plant is told once a step.

**Redistribution** (:meth:`Laundry.tumble`, :meth:`Laundry.replaster`): below the
plastering speed the laundry falls and tumbles, the lumps dissolve into the spread
part; on re-plastering new lumps form. Each lump's dry mass is drawn given its old one,
``m' = m x``, ``x`` log-normal with median ``median_ratio`` and log-sd ``sigma``,
clipped to ``[min_ratio, max_ratio]``: usually smaller (the drum evens the load), now
and then larger. Its new axial position is uniform on ``[-axial_span, axial_span]``,
its angle uniform; its radius and its fabric (``release``) stay. Dry mass and water move
between the lump and the spread part and are conserved. The draws come from the
generator given, the env's episode stream: a seed fixes them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from washenv.laundry.water import ExtractionParams, extract
from washenv.loads import LoadSpec, UnbalanceLump
from washenv.loads.spec import PointLump
from washenv.loads.wet import WetLoad
from washenv.params import bounded, check_bounds


@dataclass(frozen=True)
class RedistributionParams:
    median_ratio: float = bounded(0.55, 0.01, 2.0)
    sigma: float = bounded(0.6, 0.0, 3.0)
    min_ratio: float = bounded(0.05, 0.0, 1.0)
    max_ratio: float = bounded(1.6, 1.0, 5.0)
    axial_span: float = bounded(0.8, 0.0, 1.0)

    def __post_init__(self) -> None:
        check_bounds(self, "redistribution")


@dataclass
class Portion:
    """Dry mass (kg) and RMC (kg/kg) of a part of the laundry; a lump also has a place."""

    dry: float
    rmc: float
    release: float = 1.0
    radius: float = 0.0
    axial: float = 0.0
    angle_deg: float = 0.0

    @property
    def wet(self) -> float:
        return self.dry * (1.0 + self.rmc)

    @property
    def water(self) -> float:
        return self.dry * self.rmc


def _phasor(angle_deg: float) -> complex:
    a = math.radians(angle_deg)
    return complex(math.cos(a), math.sin(a))


def _merge(into: Portion, dry: float, rmc: float) -> None:
    """Move ``dry`` kg of laundry at ``rmc`` into a portion (water conserved)."""
    water = into.water + dry * rmc
    into.dry += dry
    into.rmc = water / into.dry if into.dry > 0 else 0.0


class Laundry:
    """The wet laundry of one episode (see the module docstring)."""

    def __init__(self, load: WetLoad, water: ExtractionParams,
                 redistribution: RedistributionParams) -> None:
        self.load = load
        self.water_params = water
        self.redistribution = redistribution
        in_lumps = sum(lp.dry_mass for lp in load.lumps)
        self.spread = Portion(load.dry_mass - in_lumps, load.rmc0)
        self.lumps = [Portion(lp.dry_mass, load.rmc0, lp.release, lp.radius, lp.axial,
                              lp.angle_deg) for lp in load.lumps]
        self.tumbling = False
        self._dissolved: list[Portion] = []

    # ------------------------------------------------------------------ state
    def _portions(self) -> list[Portion]:
        return [self.spread, *self.lumps, *self._dissolved]

    @property
    def dry_mass(self) -> float:
        return sum(p.dry for p in self._portions())

    @property
    def water_kg(self) -> float:
        return sum(p.water for p in self._portions())

    @property
    def wet_mass(self) -> float:
        return sum(p.wet for p in self._portions())

    @property
    def rmc(self) -> float:
        """The whole load's RMC: water / dry mass."""
        return self.water_kg / self.dry_mass

    def unbalance_kgm(self) -> float:
        """The static unbalance of the wet lumps now, |sum m r e^{i angle}| (kg m); 0
        while tumbling."""
        return abs(sum((lp.wet * lp.radius * _phasor(lp.angle_deg) for lp in self.lumps), 0j))

    def couple_kgm(self) -> float:
        """The couple unbalance of the wet lumps now, |sum m r a e^{i angle}| (kg m, a the
        axial place, -1 back .. +1 front): what each end of the drum carries against the
        other, which the torque ripple cannot see; 0 while tumbling."""
        # The 0j start: with no lumps the sum is a complex 0, its abs the float 0.0 that
        # every other episode writes (an int 0 reads back as 0.0 on a resume).
        return abs(sum((lp.wet * lp.radius * lp.axial * _phasor(lp.angle_deg)
                        for lp in self.lumps), 0j))

    def lump_kg(self) -> float:
        """The wet lumps' mass now (kg): 'the unbalance' in a washer manual's grams."""
        return sum(lp.wet for lp in self.lumps)

    # ------------------------------------------------------------------ the plant's view
    def rotating(self) -> tuple[float, tuple[PointLump, ...]]:
        """(the wet laundry spread on the drum wall, kg; the wet lumps where they lie):
        what the plant carries now (Plant.set_rotating_masses), every step. The total is
        the wet mass."""
        lumps = tuple(PointLump(lp.wet, lp.radius, lp.axial, lp.angle_deg)
                      for lp in self.lumps)
        return self.wet_mass - sum(lp.mass for lp in lumps), lumps

    def plant_load(self, foot_mu: float | None) -> LoadSpec:
        """The laundry now as the LoadSpec a plant is built with (validated)."""
        spread, lumps = self.rotating()
        return LoadSpec(spread, tuple(UnbalanceLump(*lp) for lp in lumps), foot_mu,
                        self.load.name)

    # ------------------------------------------------------------------ changes
    def extract(self, dt: float, g: float) -> float:
        """``dt`` seconds at g-level ``g``: every portion gives water; returns the kg
        that left."""
        before = self.water_kg
        p = self.water_params
        for portion in self._portions():
            portion.rmc = extract(portion.rmc, g, dt, p, portion.release)
        return before - self.water_kg

    def tumble(self) -> None:
        """Below the plastering speed: the lumps fall into the tumbling laundry (they
        keep drying at their own rate until they form again)."""
        if self.tumbling:
            return
        self.tumbling = True
        self._dissolved = self.lumps
        self.lumps = []

    def replaster(self, rng: np.random.Generator) -> None:
        """Back on the wall: new lumps, each drawn given the one it was."""
        if not self.tumbling:
            return
        r = self.redistribution
        new = []
        for old in self._dissolved:
            ratio = math.exp(math.log(r.median_ratio) + r.sigma * float(rng.standard_normal()))
            ratio = min(max(ratio, r.min_ratio), r.max_ratio)
            axial = float(rng.uniform(-r.axial_span, r.axial_span))
            angle = float(rng.uniform(0.0, 360.0))
            # Never more than half of what the spread part holds, nor over 3 kg dry.
            dry = min(old.dry * ratio, 3.0, old.dry + 0.5 * self.spread.dry)
            lump = Portion(old.dry, old.rmc, old.release, old.radius, axial, angle)
            if dry < old.dry:
                _merge(self.spread, old.dry - dry, old.rmc)
                lump.dry = dry
            else:
                take = dry - old.dry
                spread_rmc = self.spread.rmc
                self.spread.dry -= take
                _merge(lump, take, spread_rmc)
            new.append(lump)
        self.lumps = new
        self._dissolved = []
        self.tumbling = False
