"""Force laws of the suspension: top springs, semi-active friction dampers, door gasket.

The tub and the cabinet are separate free bodies in PyBullet; every suspension element
is an explicit force between an anchor on each. The laws are evaluated in plain Python
floats (see kinematics.py for why) and summed into one force and one torque per body.

- Springs: linear, preloaded: their free length is chosen at build time so that, at the
  design pose, their tension carries the whole suspended weight.
- Dampers: regularised Coulomb friction bounded by the level's maximum force,
  ``-F_max tanh(v / v0)``, plus the polyurethane element's axial stiffness (zero force at
  the design length). See ``DamperParams`` for the stick-slip choice.
- Gasket: a 6-axis linear bushing at the tub's centre of mass, on the tub's pose relative
  to its design pose in the cabinet frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from washenv.params import MachineParams
from washenv.plant.kinematics import Mat, Vec, cross, relative_rotation_vector, rot, rot_t


@dataclass(frozen=True)
class BodyState:
    """Pose and velocity of a body's centre-of-mass frame, world frame."""

    pos: Vec
    mat: Mat
    vel: Vec
    omega: Vec


@dataclass(frozen=True)
class Element:
    """A two-point element: anchors in the cabinet and tub centre-of-mass frames."""

    name: str
    cab_anchor: Vec
    tub_anchor: Vec
    stiffness: float
    rest_length: float  # length at which the elastic force is zero


@dataclass
class SuspensionOutput:
    cab_force: Vec
    cab_torque: Vec
    tub_force: Vec
    tub_torque: Vec
    # Per damper (left, right): axial force on the tub (N, + pushes the tub away from the
    # cabinet anchor), stroke from the design length (m), angle to the floor (rad).
    damper_force: tuple[float, float]
    damper_friction: tuple[float, float]
    damper_stroke: tuple[float, float]
    damper_angle: tuple[float, float]
    # Per spring (left, right): tension (N) and angle to the horizontal (rad).
    spring_tension: tuple[float, float]
    spring_angle: tuple[float, float]
    # Tub centre relative to its design position, cabinet frame (m); rotation vector (rad).
    tub_offset: Vec
    tub_rotation: Vec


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

    # The per-step hot path: plain floats only.
    def compute(self, cab: BodyState, tub: BodyState, f_left: float,
                f_right: float) -> SuspensionOutput:
        cf = [0.0, 0.0, 0.0]
        ct = [0.0, 0.0, 0.0]
        tf = [0.0, 0.0, 0.0]
        tt = [0.0, 0.0, 0.0]

        def apply(ra: Vec, rb: Vec, f: Vec) -> None:
            # f acts on the tub at rb, -f on the cabinet at ra (both arms from the COMs).
            tq = cross(rb, f)
            ta = cross(ra, f)
            for i in range(3):
                tf[i] += f[i]
                tt[i] += tq[i]
                cf[i] -= f[i]
                ct[i] -= ta[i]

        def element_geometry(e: Element) -> tuple[Vec, Vec, Vec, float, float]:
            ra = rot(cab.mat, e.cab_anchor)
            rb = rot(tub.mat, e.tub_anchor)
            d = (tub.pos[0] + rb[0] - cab.pos[0] - ra[0],
                 tub.pos[1] + rb[1] - cab.pos[1] - ra[1],
                 tub.pos[2] + rb[2] - cab.pos[2] - ra[2])
            length = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
            n = (d[0] / length, d[1] / length, d[2] / length)  # cabinet -> tub
            va = cross(cab.omega, ra)
            vb = cross(tub.omega, rb)
            rate = ((tub.vel[0] + vb[0] - cab.vel[0] - va[0]) * n[0]
                    + (tub.vel[1] + vb[1] - cab.vel[1] - va[1]) * n[1]
                    + (tub.vel[2] + vb[2] - cab.vel[2] - va[2]) * n[2])
            return ra, rb, n, length, rate

        spring_tension = []
        spring_angle = []
        for e in self.springs:
            ra, rb, n, length, _ = element_geometry(e)
            tension = e.stiffness * (length - e.rest_length)
            apply(ra, rb, (-tension * n[0], -tension * n[1], -tension * n[2]))
            spring_tension.append(tension)
            spring_angle.append(math.asin(max(-1.0, min(1.0, -n[2]))))

        damper_force = []
        damper_friction = []
        damper_stroke = []
        damper_angle = []
        v0 = self.stick_velocity
        for e, fmax in zip(self.dampers, (f_left, f_right), strict=True):
            ra, rb, n, length, rate = element_geometry(e)
            stroke = length - e.rest_length
            friction = -fmax * math.tanh(rate / v0) if fmax > 0.0 else 0.0
            axial = friction - e.stiffness * stroke
            apply(ra, rb, (axial * n[0], axial * n[1], axial * n[2]))
            damper_force.append(axial)
            damper_friction.append(friction)
            damper_stroke.append(stroke)
            damper_angle.append(math.asin(max(-1.0, min(1.0, n[2]))))

        # Gasket: tub pose relative to design, in the cabinet frame.
        rel = rot_t(cab.mat, (tub.pos[0] - cab.pos[0], tub.pos[1] - cab.pos[1],
                              tub.pos[2] - cab.pos[2]))
        off = (rel[0] - self.tub_design[0], rel[1] - self.tub_design[1],
               rel[2] - self.tub_design[2])
        r_tub = (tub.pos[0] - cab.pos[0], tub.pos[1] - cab.pos[1], tub.pos[2] - cab.pos[2])
        # Velocity of the tub COM relative to the cabinet point under it, cabinet frame.
        vc = cross(cab.omega, r_tub)
        dv = rot_t(cab.mat, (tub.vel[0] - cab.vel[0] - vc[0], tub.vel[1] - cab.vel[1] - vc[1],
                             tub.vel[2] - cab.vel[2] - vc[2]))
        k, c = self.gasket_k, self.gasket_c
        f_local = (-k[0] * off[0] - c * dv[0], -k[1] * off[1] - c * dv[1],
                   -k[2] * off[2] - c * dv[2])
        f_world = rot(cab.mat, f_local)
        apply(r_tub, (0.0, 0.0, 0.0), f_world)
        theta = relative_rotation_vector(cab.mat, tub.mat)
        dw = rot_t(cab.mat, (tub.omega[0] - cab.omega[0], tub.omega[1] - cab.omega[1],
                             tub.omega[2] - cab.omega[2]))
        kr, cr = self.gasket_kr, self.gasket_cr
        t_local = (-kr[0] * theta[0] - cr * dw[0], -kr[1] * theta[1] - cr * dw[1],
                   -kr[2] * theta[2] - cr * dw[2])
        t_world = rot(cab.mat, t_local)
        for i in range(3):
            tt[i] += t_world[i]
            ct[i] -= t_world[i]

        return SuspensionOutput(
            cab_force=(cf[0], cf[1], cf[2]), cab_torque=(ct[0], ct[1], ct[2]),
            tub_force=(tf[0], tf[1], tf[2]), tub_torque=(tt[0], tt[1], tt[2]),
            damper_force=(damper_force[0], damper_force[1]),
            damper_friction=(damper_friction[0], damper_friction[1]),
            damper_stroke=(damper_stroke[0], damper_stroke[1]),
            damper_angle=(damper_angle[0], damper_angle[1]),
            spring_tension=(spring_tension[0], spring_tension[1]),
            spring_angle=(spring_angle[0], spring_angle[1]),
            tub_offset=off, tub_rotation=theta)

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
