"""The wet laundry of one SpinControl episode: the water the spin extracts, its masses as
the water leaves, and what tumbling does to its lumps.

**Water leaves, masses fall.** Each portion (the evenly spread laundry and each lump)
has its dry mass and its own RMC, extracted (:func:`extract`, the model below) at its own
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

**Water extraction** (:class:`ExtractionParams`, :func:`extract`): the remaining
moisture content (RMC, kg of water per kg of dry laundry) over the spin, driven by the
g-level and the time at speed. The model (assumptions stated, reference points cited):

- **An equilibrium that falls with the g-level** ``G = omega^2 r / g`` at the drum wall:
  ``RMC_eq(G) = rmc_limit + span / (1 + G / g_half)``. Centrifugal dewatering removes
  water a fabric holds less firmly than the centrifugal pressure, so more g always
  removes more, with diminishing returns, down to the water held inside the fibres.
- **Bounded below by the mechanical limit** ``rmc_limit`` = 0.35: about 30-40 % for
  cotton (Denton, J. Textile Inst. 1974); no spin goes below it.
- **Anchored** at two manufacturer figures (low confidence, spin-control.md): about
  50-60 % at 1,000 rpm and 44-49 % at 1,600 rpm. With a 0.24 m drum these are
  G = 268 and 687; the curve through 0.55 at 268 g and 0.465 at 687 g is
  ``span = 0.380``, ``g_half = 297.6`` g. It gives 0.487 at 1,400 rpm (EU label class
  B, 45-54 %) and 0.59 at 800 rpm (class C, 54-63 %), as machines of those speeds are
  rated.
- **A first-order approach in time**, ``dRMC/dt = -(RMC - RMC_eq(G)) / tau``, only
  while RMC is above the equilibrium (water that has left does not come back). No
  published extraction curve was found; ``tau`` = 25 s is an assumption that puts most
  of a spin's extraction in its first minute at speed, as spin cycles of 5-15 minutes
  that reach their label RMC suggest. A fabric's ``release`` factor divides its tau.

Integrated exactly over a control step with the step's mean of omega^2 (the g-level
varies little within one): ``RMC' = RMC_eq + (RMC - RMC_eq) exp(-dt / tau)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from washenv.loads import LoadSpec, UnbalanceLump
from washenv.loads.spec import PointLump
from washenv.loads.wet import WetLoad
from washenv.params import bounded, check_bounds

#: rpm -> rad/s
RPM = math.pi / 30.0


@dataclass(frozen=True)
class ExtractionParams:
    # The mechanical limit.
    rmc_limit: float = bounded(0.35, 0.0, 1.0, unit="kg/kg")
    # RMC_eq at G = 0 is rmc_limit + span.
    span: float = bounded(0.380, 0.0, 3.0, lo_open=True, unit="kg/kg")
    # The g-level at which RMC_eq is halfway to the limit.
    g_half: float = bounded(297.6, 1.0, 1e4, unit="g")
    # Time constant of the approach to RMC_eq.
    tau_s: float = bounded(25.0, 0.1, 3600.0, unit="s")
    # Where G is taken.
    drum_radius: float = bounded(0.24, 0.05, 0.5, unit="m")

    def __post_init__(self) -> None:
        check_bounds(self, "water")


def g_level(rpm: float, radius: float, gravity: float = 9.81) -> float:
    """omega^2 r / g at ``radius`` (m)."""
    w = rpm * RPM
    return w * w * radius / gravity


def equilibrium_rmc(g: float, p: ExtractionParams) -> float:
    """RMC_eq(G): where a long spin at g-level ``g`` ends."""
    return p.rmc_limit + p.span / (1.0 + max(g, 0.0) / p.g_half)


def extract(rmc: float, g: float, dt: float, p: ExtractionParams, release: float = 1.0
            ) -> float:
    """The RMC after ``dt`` seconds at g-level ``g`` (never up, never below the limit)."""
    eq = equilibrium_rmc(g, p)
    if rmc <= eq:
        return rmc
    return eq + (rmc - eq) * math.exp(-dt * release / p.tau_s)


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
