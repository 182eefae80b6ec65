"""The wet laundry of one SpinControl episode: its masses as the water leaves, and what
tumbling does to its lumps.

**Water leaves, masses fall.** Each portion (the evenly spread laundry and each lump)
has its dry mass and its own RMC, extracted by :mod:`washenv.spin.water` at its own
rate (a lump's ``release``). Its wet mass ``dry (1 + RMC)`` is what the plant carries:
the spread part in the drum link (mass and inertia), the lumps as point masses. So the
drum gets lighter and the unbalance changes during the spin, faster or slower than the
rest as the lumps' fabrics release their water.

**Lumps as first moments in eight slots.** A link's position is fixed when PyBullet
builds a body, but the lumps move when the laundry is redistributed. So the plant
carries eight lump links at fixed places, two planes (``SLOT_PLANES``, axial -0.8 and
+0.8 of the half length) by four angles (``SLOT_ANGLES_DEG``) at ``SLOT_RADIUS``, and a
lump is represented by the slot masses that give the same first moment in each plane:
the same static unbalance and the same couple unbalance (the moments that drive the
rigid-body response, the floor force and the torque ripple). Its axial position splits
it linearly between the planes, its angle between the two neighbouring slots
(``m cos``, ``m sin``), its radius scales it by ``r / SLOT_RADIUS``. The slots'
total mass then differs from the lumps' (up to sqrt 2 times at 45 deg); the difference
is taken from (or given to) the spread laundry, so the total mass is exact. What is not
exact is the lumps' own moment of inertia about the drum axis, a few per cent of the
drum's. Slots never empty: 0.1 g (``MIN_SLOT_KG``) stays, PyBullet's links need a mass.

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

from washenv.loads import LoadSpec, UnbalanceLump
from washenv.loads.wet import WetLoad
from washenv.params import check_range
from washenv.spin.water import ExtractionParams, extract

SLOT_PLANES: tuple[float, float] = (-0.8, 0.8)
SLOT_ANGLES_DEG: tuple[float, ...] = (0.0, 90.0, 180.0, 270.0)
SLOT_RADIUS = 0.22  # m
MIN_SLOT_KG = 1e-4
N_SLOTS = len(SLOT_PLANES) * len(SLOT_ANGLES_DEG)


@dataclass(frozen=True)
class RedistributionParams:
    median_ratio: float = 0.55
    sigma: float = 0.6
    min_ratio: float = 0.05
    max_ratio: float = 1.6
    axial_span: float = 0.8

    def __post_init__(self) -> None:
        check_range("redistribution.median_ratio", self.median_ratio, 0.01, 2.0)
        check_range("redistribution.sigma", self.sigma, 0.0, 3.0)
        check_range("redistribution.min_ratio", self.min_ratio, 0.0, 1.0)
        check_range("redistribution.max_ratio", self.max_ratio, 1.0, 5.0)
        check_range("redistribution.axial_span", self.axial_span, 0.0, 1.0)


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
        """|sum m r e^{i angle}| of the wet lumps now (kg m); 0 while tumbling."""
        re = sum(lp.wet * lp.radius * math.cos(math.radians(lp.angle_deg)) for lp in self.lumps)
        im = sum(lp.wet * lp.radius * math.sin(math.radians(lp.angle_deg)) for lp in self.lumps)
        return math.hypot(re, im)

    def lump_kg(self) -> float:
        """The wet lumps' mass now (kg): 'the unbalance' in a washer manual's grams."""
        return sum(lp.wet for lp in self.lumps)

    # ------------------------------------------------------------------ the plant's view
    def slots(self) -> tuple[float, list[float]]:
        """(the spread laundry's wet mass as the drum link carries it, the eight slot
        masses): the lumps' first moments in the slots, the total mass exact."""
        masses = [0.0] * N_SLOTS
        for lp in self.lumps:
            scale = lp.wet * lp.radius / SLOT_RADIUS
            front = min(max((lp.axial - SLOT_PLANES[0]) / (SLOT_PLANES[1] - SLOT_PLANES[0]),
                            0.0), 1.0)
            ux = scale * math.cos(math.radians(lp.angle_deg))
            uy = scale * math.sin(math.radians(lp.angle_deg))
            for plane, weight in ((0, 1.0 - front), (1, front)):
                base = plane * len(SLOT_ANGLES_DEG)
                masses[base + (0 if ux >= 0 else 2)] += weight * abs(ux)
                masses[base + (1 if uy >= 0 else 3)] += weight * abs(uy)
        masses = [max(m, MIN_SLOT_KG) for m in masses]
        return max(self.wet_mass - sum(masses), 0.0), masses

    def plant_load(self, foot_mu: float | None) -> LoadSpec:
        """The slots and the spread laundry as the LoadSpec the plant is built with."""
        spread, masses = self.slots()
        lumps = tuple(UnbalanceLump(m, SLOT_RADIUS, SLOT_PLANES[i // len(SLOT_ANGLES_DEG)],
                                    SLOT_ANGLES_DEG[i % len(SLOT_ANGLES_DEG)])
                      for i, m in enumerate(masses))
        return LoadSpec(spread, lumps, foot_mu, f"{self.load.name}-slots")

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
