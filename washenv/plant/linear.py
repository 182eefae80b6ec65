"""A linear model of the suspended unit, for validation and for choosing defaults.

Coordinates: the tub's centre-of-mass displacement (x, y, z) and small rotation about
it (rx, ry, rz), world frame, about a given static pose, with the cabinet held still.
The mass matrix is assembled from the tub and the (non-spinning) drum link; the
stiffness matrix is the central-difference Jacobian of the suspension's wrench plus
gravity's, computed from the same force laws the simulation applies. The frequencies
come from the generalised eigenproblem K phi = w^2 M phi. Nothing here calls PyBullet's
integrator, so comparing these frequencies with a simulated free vibration checks the
integration, the mass properties and the coupling between the bodies.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from washenv.plant.kernel import quat_to_mat
from washenv.plant.kinematics import BodyState, Mat, Vec, mat_to_quat
from washenv.plant.suspension import Suspension

DOF_NAMES = ("x", "y", "z", "rx", "ry", "rz")


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def _rotvec_mat(r: np.ndarray) -> np.ndarray:
    angle = float(np.linalg.norm(r))
    if angle < 1e-15:
        return np.eye(3)
    k = _skew(r / angle)
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


@dataclass(frozen=True)
class RigidPart:
    mass: float
    com: np.ndarray  # world
    inertia: np.ndarray  # 3x3, world, about its own COM


@dataclass(frozen=True)
class Modes:
    frequencies_hz: np.ndarray  # ascending
    shapes: np.ndarray  # columns, M-orthonormal
    mass: np.ndarray
    stiffness: np.ndarray

    def dominant_dof(self, j: int) -> str:
        """Name of the coordinate with the largest share of mode j's kinetic energy."""
        phi = self.shapes[:, j]
        share = phi * (self.mass @ phi)
        return DOF_NAMES[int(np.argmax(np.abs(share)))]


def mass_matrix(parts: list[RigidPart], origin: np.ndarray) -> np.ndarray:
    m6 = np.zeros((6, 6))
    for p in parts:
        c = _skew(p.com - origin)
        m6[:3, :3] += p.mass * np.eye(3)
        m6[:3, 3:] += -p.mass * c
        m6[3:, :3] += p.mass * c
        m6[3:, 3:] += p.inertia + p.mass * (c.T @ c)
    return m6


def stiffness_matrix(susp: Suspension, cab: BodyState, tub: BodyState, parts: list[RigidPart],
                     gravity: float, f_left: float = 0.0, f_right: float = 0.0,
                     h: float = 1e-6) -> np.ndarray:
    """K = -d(wrench on the tub)/dq, by central differences about ``tub``'s pose."""
    p0 = np.array(tub.pos)
    r0 = np.array(tub.mat).reshape(3, 3)
    zero: Vec = (0.0, 0.0, 0.0)

    def wrench(q: np.ndarray) -> np.ndarray:
        rq = _rotvec_mat(q[3:])
        pos = p0 + q[:3]
        mat = rq @ r0
        state = BodyState(tuple(pos), mat_to_quat(tuple(mat.reshape(-1))), zero, zero)
        out = susp.compute(cab, state, f_left, f_right)
        w = np.concatenate([out.tub_force, out.tub_torque])
        for part in parts:  # gravity moment about the displaced tub COM
            arm = rq @ (part.com - p0)
            w[3:] += np.cross(arm, np.array([0.0, 0.0, -part.mass * gravity]))
        return w

    k = np.zeros((6, 6))
    for j in range(6):
        dq = np.zeros(6)
        dq[j] = h
        k[:, j] = -(wrench(dq) - wrench(-dq)) / (2 * h)
    return k


def modes(mass: np.ndarray, stiffness: np.ndarray) -> Modes:
    # The preloaded springs make K slightly unsymmetric in rotation; its symmetric part
    # is the conservative stiffness that sets the frequencies.
    ks = 0.5 * (stiffness + stiffness.T)
    w2, phi = scipy.linalg.eigh(ks, mass)
    if np.any(w2 <= 0):
        raise ValueError(f"the suspension is unstable: eigenvalues {w2}")
    return Modes(np.sqrt(w2) / (2 * math.pi), phi, mass, stiffness)


def plant_modes(plant) -> Modes:  # plant: washenv.plant.Plant
    """Modes of a built plant's suspended unit about its current (settled) pose."""
    import pybullet as pb

    kw = {"physicsClientId": plant.client}
    ids = plant.ids
    cab, tub = plant.body_states()
    tub_inertia = np.diag(plant.params.tub.inertia)
    r_tub = np.array(tub.mat).reshape(3, 3)
    parts = [RigidPart(plant.params.tub.mass, np.array(tub.pos), r_tub @ tub_inertia @ r_tub.T)]
    ls = pb.getLinkState(ids.tub, ids.drum_joint, **kw)
    r_d = np.array(quat_to_mat(ls[1])).reshape(3, 3)
    parts.append(RigidPart(ids.drum.mass, np.array(ls[0]),
                           r_d @ np.diag(ids.drum.inertia) @ r_d.T))
    for i, m in enumerate(ids.drum.lump_masses):
        lump = pb.getLinkState(ids.tub, ids.drum_joint + 1 + i, **kw)
        parts.append(RigidPart(m, np.array(lump[0]), np.zeros((3, 3))))
    m6 = mass_matrix(parts, np.array(tub.pos))
    k6 = stiffness_matrix(plant.suspension, cab, tub, parts, plant.params.sim.gravity)
    return modes(m6, k6)


def tub_coordinates(ref_pos: Vec, ref_mat: Mat, pos: Vec, mat: Mat) -> np.ndarray:
    """The 6 coordinates of a tub pose relative to a reference pose (world frame)."""
    r0 = np.array(ref_mat).reshape(3, 3)
    r1 = np.array(mat).reshape(3, 3)
    rel = r1 @ r0.T
    angle = math.acos(max(-1.0, min(1.0, (np.trace(rel) - 1) / 2)))
    if angle < 1e-12:
        rv = 0.5 * np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
    else:
        rv = angle / (2 * math.sin(angle)) * np.array(
            [rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
    return np.concatenate([np.array(pos) - np.array(ref_pos), rv])
