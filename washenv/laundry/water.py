"""Water extraction: the remaining moisture content (RMC, kg of water per kg of dry
laundry) over the spin, driven by the g-level and the time at speed.

The model (assumptions stated, reference points cited):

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
