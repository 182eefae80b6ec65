"""The walking index (eq. 15-19) of one plant and load: the paper's, from the forces
the damper levels command and Table 2's geometry, and the measured one, from the
simulated suspension's forces and the simulated machine's geometry.
"""

from __future__ import annotations

import math

from washenv import metrics
from washenv.loads import LoadSpec
from washenv.plant import Plant
from washenv.plant.suspension import SuspensionOutput


def walk_geometry(plant: Plant, load: LoadSpec) -> metrics.WalkGeometry:
    """Eq. 19's inputs for the simulated machine with ``load``."""
    p = plant.params
    lumps = load.lumps
    m_u = sum(lp.mass for lp in lumps)
    x_lump = sum(lp.mass * lp.axial * p.drum.length / 2 for lp in lumps) / m_u
    r_lump = sum(lp.mass * lp.radius for lp in lumps) / m_u
    back = p.cabinet.foot_half_spacing_x  # depths are measured from the back feet
    return metrics.WalkGeometry(
        machine_mass=plant.total_mass, x1=back + 0.0, x2=back + p.tub.center_x + x_lump,
        friction_n=plant.foot_mu, unbalance_mass=m_u, unbalance_radius=r_lump)


class WalkingIndex:
    """Both walking indices (rpm) of ``plant`` running ``load``; built at each reset."""

    def __init__(self, plant: Plant, load: LoadSpec) -> None:
        self._plant = plant
        self._geometry = walk_geometry(plant, load)

    def paper(self, t: float) -> float:
        """Eq. 19 at time ``t`` with the forces the current levels command."""
        plant = self._plant
        f_left, f_right = plant.dampers.commanded(plant.levels)
        return metrics.omega_walk_paper(t, f_left, f_right, plant.params.paper_index,
                                        plant.params.sim.gravity)

    def measured(self, out: SuspensionOutput) -> float:
        """Eq. 15-16 with the simulated elements: each damper's actual force magnitude and
        each spring's change of tension from its preload, at their actual angles."""
        plant = self._plant
        a = b = 0.0
        for f, ang in zip(out.damper_force, out.damper_angle, strict=True):
            a -= abs(f) * math.sin(ang)
            b -= abs(f) * math.cos(ang)
        t0 = plant.suspension.design_spring_tension
        for f, ang in zip(out.spring_tension, out.spring_angle, strict=True):
            a -= (f - t0) * math.sin(abs(ang))
            b -= (f - t0) * math.cos(abs(ang))
        return metrics.omega_walk_measured(a, b, self._geometry, plant.params.sim.gravity)
