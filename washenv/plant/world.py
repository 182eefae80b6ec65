"""The PyBullet world: floor, cabinet on four compliant feet, tub, drum with its load.

Nothing here computes a force law; the suspension lives in suspension.py. Masses and
inertias are always explicit: PyBullet derives inertia from collision shapes otherwise,
and a shapeless body would get a meaningless one.

Bodies:
- floor: a static plane, friction 1.0 (PyBullet multiplies the two coefficients, so the
  feet's coefficient is the effective one);
- cabinet: a free body whose only collision shapes are four sphere feet;
- tub: a free body without collision shapes (tub strikes are detected kinematically,
  from the excursion and the clearance), carrying the drum on a revolute joint about x;
- drum link: drum + laundry + unbalance lumps combined into one rigid link whose centre
  of mass and principal axes are computed here (fewer links keep the step cheap).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pybullet as pb

from washenv.loads import LoadSpec
from washenv.params import MachineParams
from washenv.plant.kinematics import Vec

# Laundry spread over the drum wall region: radius of gyration as a fraction of the drum
# radius (an annulus from 0.5 r to r has k^2 = 0.625 r^2).
LAUNDRY_GYRATION = math.sqrt(0.625)


@dataclass(frozen=True)
class DrumMassProperties:
    """The drum link (drum + laundry, axisymmetric) and the lumps riding on it."""

    mass: float
    inertia: Vec  # principal, about the axis (x) and transverse
    lump_masses: tuple[float, ...]
    lump_positions: tuple[Vec, ...]  # drum frame

    @property
    def total_mass(self) -> float:
        return self.mass + sum(self.lump_masses)


def drum_mass_properties(params: MachineParams, load: LoadSpec) -> DrumMassProperties:
    """Drum shell plus evenly spread laundry; lumps stay separate point masses.

    Each lump is its own link on a fixed joint rather than folded into the drum link's
    inertia: PyBullet ignores a link's inertial-frame orientation, so the products of
    inertia that carry a lump's axial offset (its dynamic unbalance, the yaw and pitch
    moment) would be lost. Measured: folded in, a front lump gave the floor 18 % of its
    yaw moment.
    """
    d = params.drum
    r = d.radius
    k2 = (LAUNDRY_GYRATION * r) ** 2
    m = load.laundry_mass
    axial = d.axial_inertia + m * k2
    transverse = d.transverse_inertia + m * (k2 / 2 + d.length ** 2 / 12)
    positions = []
    for lump in load.lumps:
        if lump.radius > r:
            raise ValueError(f"lump.radius = {lump.radius} m: must be at most the drum radius "
                             f"drum.radius = {r} m")
        positions.append((lump.axial * d.length / 2, lump.radius * math.cos(lump.angle_rad),
                          lump.radius * math.sin(lump.angle_rad)))
    return DrumMassProperties(d.mass + m, (axial, transverse, transverse),
                              tuple(lp.mass for lp in load.lumps), tuple(positions))


# A point mass still needs a positive inertia in PyBullet; this is negligible against the
# m r^2 of any lump (0.1 kg at 0.05 m is 2.5e-4 kg m^2).
LUMP_INERTIA = 1e-4


@dataclass(frozen=True)
class WorldIds:
    client: int
    floor: int
    cabinet: int
    tub: int
    drum_joint: int
    feet_local: tuple[Vec, ...]  # foot contact points (bottom of spheres), cabinet COM frame
    cab_com: Vec  # design COM positions, machine frame
    tub_com: Vec
    imu_local: Vec  # IMU position, cabinet COM frame
    drum: DrumMassProperties
    lock_constraint: int | None


def build_world(client: int, params: MachineParams, load: LoadSpec,
                foot_mu: float) -> WorldIds:
    """Create every body in ``client`` (which must be empty) and return their ids."""
    cab, tub_p, sim = params.cabinet, params.tub, params.sim
    kw = {"physicsClientId": client}
    pb.setGravity(0, 0, -sim.gravity, **kw)
    pb.setPhysicsEngineParameter(fixedTimeStep=sim.dt, numSolverIterations=sim.solver_iterations,
                                 numSubSteps=0, deterministicOverlappingPairs=1,
                                 enableConeFriction=1, **kw)

    plane = pb.createCollisionShape(pb.GEOM_PLANE, **kw)
    floor = pb.createMultiBody(0, plane, **kw)
    pb.changeDynamics(floor, -1, lateralFriction=1.0, rollingFriction=0.0,
                      spinningFriction=0.0, restitution=0.0, **kw)

    cab_com = (0.0, 0.0, cab.com_height)
    fr = cab.foot_radius
    fx, fy = cab.foot_half_spacing_x, cab.foot_half_spacing_y
    feet_centres = [(sx * fx, sy * fy, fr - cab.com_height) for sx in (1, -1) for sy in (1, -1)]
    feet_shape = pb.createCollisionShapeArray(
        [pb.GEOM_SPHERE] * 4, radii=[fr] * 4, collisionFramePositions=feet_centres, **kw)
    half = (cab.depth / 2, cab.width / 2, cab.height / 2)
    cab_visual = pb.createVisualShape(
        pb.GEOM_BOX, halfExtents=half, rgbaColor=(0.92, 0.92, 0.95, 0.35),
        visualFramePosition=(0, 0, cab.height / 2 - cab.com_height), **kw)
    cab_mass = 0.0 if sim.cabinet_fixed else cab.mass
    cabinet = pb.createMultiBody(cab_mass, feet_shape, cab_visual, basePosition=cab_com, **kw)
    pb.changeDynamics(cabinet, -1, localInertiaDiagonal=cab.principal_inertia(),
                      lateralFriction=foot_mu, rollingFriction=0.0, spinningFriction=0.0,
                      restitution=0.0, linearDamping=0.0, angularDamping=0.0,
                      contactStiffness=cab.foot_stiffness, contactDamping=cab.foot_damping,
                      **kw)

    tub_com = (tub_p.center_x, 0.0, tub_p.center_height)
    drum = drum_mass_properties(params, load)
    tub_visual = pb.createVisualShape(pb.GEOM_CYLINDER, radius=tub_p.outer_radius,
                                      length=tub_p.length, rgbaColor=(0.55, 0.57, 0.6, 1),
                                      visualFrameOrientation=pb.getQuaternionFromEuler(
                                          (0, math.pi / 2, 0)), **kw)
    lump_visual = pb.createVisualShape(pb.GEOM_SPHERE, radius=0.03, rgbaColor=(0.8, 0.1, 0.1, 1),
                                       **kw)
    n_lumps = len(drum.lump_masses)
    tub = pb.createMultiBody(
        tub_p.mass, -1, tub_visual, basePosition=tub_com,
        linkMasses=[drum.mass, *drum.lump_masses],
        linkCollisionShapeIndices=[-1] * (1 + n_lumps),
        linkVisualShapeIndices=[-1] + [lump_visual] * n_lumps,
        linkPositions=[(0, 0, 0), *drum.lump_positions],
        linkOrientations=[(0, 0, 0, 1)] * (1 + n_lumps),
        linkInertialFramePositions=[(0, 0, 0)] * (1 + n_lumps),
        linkInertialFrameOrientations=[(0, 0, 0, 1)] * (1 + n_lumps),
        linkParentIndices=[0] + [1] * n_lumps,
        linkJointTypes=[pb.JOINT_REVOLUTE] + [pb.JOINT_FIXED] * n_lumps,
        linkJointAxis=[(1, 0, 0)] * (1 + n_lumps), **kw)
    # PyBullet 3.2.7 writes a link's localInertiaDiagonal onto the base when the same
    # changeDynamics call also carries a body or joint property (damping, velocity cap):
    # measured, so inertias go in calls of their own, links before the base, and are
    # read back below.
    pb.changeDynamics(tub, -1, linearDamping=0.0, angularDamping=0.0, **kw)
    pb.changeDynamics(tub, 0, jointDamping=0.0,
                      maxJointVelocity=params.drum.max_rpm * math.pi / 30, **kw)
    pb.changeDynamics(tub, 0, localInertiaDiagonal=drum.inertia, **kw)
    for link in range(1, 1 + n_lumps):
        pb.changeDynamics(tub, link, localInertiaDiagonal=(LUMP_INERTIA,) * 3, **kw)
    pb.changeDynamics(tub, -1, localInertiaDiagonal=tub_p.inertia, **kw)
    _check_inertia(client, cabinet, -1, cab.principal_inertia() if cab_mass > 0 else None)
    _check_inertia(client, tub, -1, tub_p.inertia)
    _check_inertia(client, tub, 0, drum.inertia)
    # The tub never collides: not with the floor, not with the cabinet's feet.
    for link in range(-1, 1 + n_lumps):
        pb.setCollisionFilterGroupMask(tub, link, 0, 0, **kw)

    lock = None
    if sim.suspension_locked:
        rel = tuple(t - c for t, c in zip(tub_com, cab_com, strict=True))
        lock = pb.createConstraint(cabinet, -1, tub, -1, pb.JOINT_FIXED, (0, 0, 0), rel,
                                   (0, 0, 0), **kw)
        pb.changeConstraint(lock, maxForce=1e6, **kw)

    feet_local = tuple((x, y, z - fr) for x, y, z in feet_centres)
    ip = params.imu.position
    imu_local = (ip[0] - cab_com[0], ip[1] - cab_com[1], ip[2] - cab_com[2])
    return WorldIds(client, floor, cabinet, tub, 0, feet_local, cab_com, tub_com, imu_local,
                    drum, lock)


def _check_inertia(client: int, body: int, link: int, expected) -> None:
    """Read the inertia back: PyBullet silently misroutes some changeDynamics calls."""
    if expected is None:
        return
    got = pb.getDynamicsInfo(body, link, physicsClientId=client)[2]
    if any(abs(g - e) > 1e-9 * max(1.0, abs(e)) for g, e in zip(got, expected, strict=True)):
        raise RuntimeError(f"PyBullet holds inertia {got} for body {body} link {link}, "
                           f"expected {tuple(expected)}")

