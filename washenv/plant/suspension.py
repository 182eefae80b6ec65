"""Force laws of the suspension: top springs, semi-active friction dampers, door gasket.

The tub and the cabinet are separate free bodies in PyBullet; every suspension element
is an explicit force between an anchor on each. The laws are evaluated in the compiled
kernel (kernel.py) and summed into one force and one torque per body; this module
resolves the anchors (truth.SuspensionOutput names the outputs).

- Springs: linear, preloaded: their free length is chosen at build time so that, at the
  design pose, their tension carries the whole suspended weight.
- Dampers: regularised Coulomb friction bounded by the level's maximum force,
  ``-F_max tanh(v / v0)``, plus the polyurethane element's axial stiffness (zero force at
  the design length). See ``DamperParams`` for the stick-slip choice.
- Gasket: a 6-axis linear bushing at the tub's centre of mass, on the tub's pose relative
  to its design pose in the cabinet frame.
- Bump stop: a stiff, nonlinear, one-sided contact beyond ``tub.clearance`` (the tub
  meeting the cabinet's inner wall), Hunt & Crossley's law with Flores et al.'s
  damping for a documented restitution; see ``TubParams`` and ``kernel.py``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from washenv.params import MachineParams
from washenv.plant import kernel
from washenv.plant.kinematics import BodyState, Vec, rot
from washenv.plant.truth import SuspensionOutput, output_from_array


@dataclass(frozen=True)
class Element:
    """A two-point element: anchors in the cabinet and tub centre-of-mass frames."""

    name: str
    cab_anchor: Vec
    tub_anchor: Vec
    stiffness: float
    rest_length: float  # length at which the elastic force is zero


class Suspension:
    """The suspension of one built machine (anchors resolved for its suspended mass)."""

    def __init__(self, params: MachineParams, cab_com: Vec, tub_com: Vec,
                 suspended_weight: float) -> None:
        sp, dp = params.spring, params.damper
        cx = tub_com[0]

        def cab_local(p: Vec) -> Vec:
            return (p[0] - cab_com[0], p[1] - cab_com[1], p[2] - cab_com[2])

        def tub_local(p: Vec) -> Vec:
            return (p[0] - tub_com[0], p[1] - tub_com[1], p[2] - tub_com[2])

        springs = []
        for side, sign in (("left", 1.0), ("right", -1.0)):
            a = (cx, sign * sp.cabinet_anchor_y, sp.cabinet_anchor_z)
            b = (cx, sign * sp.tub_anchor_y, sp.tub_anchor_z)
            length = math.dist(a, b)
            springs.append((side, a, b, length))
        # Preload: the vertical components of both tensions carry the suspended weight.
        vertical = sum((a[2] - b[2]) / length for _, a, b, length in springs)
        tension = suspended_weight / vertical
        self.springs: tuple[Element, ...] = tuple(
            Element(f"spring_{side}", cab_local(a), tub_local(b), sp.stiffness,
                    length - tension / sp.stiffness)
            for side, a, b, length in springs)
        for s in self.springs:
            if s.rest_length <= 0.0:
                raise ValueError(
                    f"spring.stiffness = {sp.stiffness} N/m is too soft to hold "
                    f"{suspended_weight:.0f} N at the design height (free length would be "
                    f"{s.rest_length:.3f} m); allowed: stiffness > "
                    f"{tension / math.dist(springs[0][1], springs[0][2]):.0f} N/m")
        self.design_spring_tension = tension

        tan_b = math.tan(math.radians(dp.angle_deg))
        dampers = []
        for side, sign in (("left", 1.0), ("right", -1.0)):
            b = (cx, sign * dp.tub_anchor_y, dp.tub_anchor_z)
            reach = (dp.tub_anchor_z - dp.cabinet_anchor_z) / tan_b
            a = (cx, sign * (dp.tub_anchor_y + reach), dp.cabinet_anchor_z)
            dampers.append(Element(f"damper_{side}", cab_local(a), tub_local(b),
                                   dp.element_stiffness, math.dist(a, b)))
        self.dampers: tuple[Element, ...] = tuple(dampers)
        self.stick_velocity = dp.stick_velocity

        g = params.gasket
        self.gasket_k = tuple(float(k) for k in g.translational_stiffness)
        self.gasket_kr = tuple(float(k) for k in g.rotational_stiffness)
        self.gasket_c = float(g.translational_damping)
        self.gasket_cr = float(g.rotational_damping)
        self.tub_design = cab_local(tub_com)  # tub COM in the cabinet frame at design
        self.bump = params.tub
        self.constants = self._pack_constants()

    def _pack_constants(self) -> np.ndarray:
        c = np.zeros(kernel.N_CONSTANTS)
        for i, e in enumerate(self.springs + self.dampers):
            b = i * kernel.ELEMENT_SIZE
            c[b:b + 8] = (*e.cab_anchor, *e.tub_anchor, e.stiffness, e.rest_length)
        c[kernel.STICK_VELOCITY] = self.stick_velocity
        c[kernel.GASKET_K:kernel.GASKET_K + 3] = self.gasket_k
        c[kernel.GASKET_KR:kernel.GASKET_KR + 3] = self.gasket_kr
        c[kernel.GASKET_C] = self.gasket_c
        c[kernel.GASKET_CR] = self.gasket_cr
        c[kernel.TUB_DESIGN:kernel.TUB_DESIGN + 3] = self.tub_design
        restitution = self.bump.bump_restitution
        c[kernel.BUMP_CLEARANCE] = self.bump.clearance
        c[kernel.BUMP_K] = self.bump.bump_stiffness
        c[kernel.BUMP_N] = self.bump.bump_exponent
        c[kernel.BUMP_DAMPING] = 8.0 * (1.0 - restitution) / (5.0 * restitution)
        c[kernel.BUMP_V_MIN] = self.bump.bump_min_approach_speed
        return c

    def compute_into(self, out: np.ndarray, cab: BodyState, tub: BodyState, f_left: float,
                     f_right: float, bump: np.ndarray | None = None) -> None:
        """The forces into a flat array (``kernel`` layout): the per-step path. ``bump``
        is the bump stop's running state (None: a fresh one, as at a first contact)."""
        kernel.suspension_kernel(self.constants, cab.pos, cab.quat, cab.vel, cab.omega,
                                 tub.pos, tub.quat, tub.vel, tub.omega, f_left, f_right,
                                 kernel.new_bump_state() if bump is None else bump, out)

    def compute(self, cab: BodyState, tub: BodyState, f_left: float,
                f_right: float) -> SuspensionOutput:
        out = kernel.new_output()
        self.compute_into(out, cab, tub, f_left, f_right)
        return output_from_array(out)

    def elastic_energy(self, cab: BodyState, tub: BodyState) -> float:
        """Potential energy stored in springs, damper elements and gasket (J)."""
        energy = 0.0
        for e in self.springs + self.dampers:
            ra = rot(cab.mat, e.cab_anchor)
            rb = rot(tub.mat, e.tub_anchor)
            length = math.dist((cab.pos[0] + ra[0], cab.pos[1] + ra[1], cab.pos[2] + ra[2]),
                               (tub.pos[0] + rb[0], tub.pos[1] + rb[1], tub.pos[2] + rb[2]))
            energy += 0.5 * e.stiffness * (length - e.rest_length) ** 2
        out = self.compute(cab, tub, 0.0, 0.0)
        energy += 0.5 * sum(k * x * x for k, x in zip(self.gasket_k, out.tub_offset,
                                                       strict=True))
        energy += 0.5 * sum(k * x * x for k, x in zip(self.gasket_kr, out.tub_rotation,
                                                       strict=True))
        return energy
