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

What ``render`` draws are visual shapes only (no collision shape, no mass, no extra link,
so the dynamics are the same with and without a camera): the floor; the cabinet as a
frame of thin edges and a back panel (PyBullet's TinyRenderer ignores
alpha, so solid panels would hide the tub); the springs and dampers as rods fixed to the
cabinet along their design lines (static: the tub moves by millimetres); the IMU; the
tub; the drum's front face with a stripe, and each unbalance lump as a red ball on that
face at its radius and angle, sized by its mass, turning with the drum.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import pybullet as pb

from washenv.loads import LoadSpec, UnbalanceLump
from washenv.loads.spec import PointLump
from washenv.params import MachineParams
from washenv.plant.kinematics import Vec

# Laundry spread over the drum wall region: radius of gyration as a fraction of the drum
# radius (an annulus from 0.5 r to r has k^2 = 0.625 r^2).
LAUNDRY_GYRATION = math.sqrt(0.625)


#: How the plant carries the load's lumps: "links" (each a point-mass link fixed on the
#: drum) or "forces" (their masses folded into the drum link, their unbalance applied as
#: a wrench every step: kernel.lump_wrench).
LUMP_MODELS = ("links", "forces")


@dataclass(frozen=True)
class DrumMassProperties:
    """The drum link (drum + laundry, axisymmetric) and the lumps riding on it: links of
    their own (``lump_masses``, ``lump_positions``), or folded into the drum link with
    their first moments (``moments``, kernel.LUMP_* layout) for the wrench."""

    mass: float
    inertia: Vec  # principal, about the axis (x) and transverse
    lump_masses: tuple[float, ...]
    lump_positions: tuple[Vec, ...]  # drum frame
    moments: tuple[float, ...] = ()

    @property
    def total_mass(self) -> float:
        return self.mass + sum(self.lump_masses)


def drum_mass_properties(params: MachineParams, load: LoadSpec,
                         lump_model: str = "links") -> DrumMassProperties:
    """The drum link of ``load``: :func:`rotating_mass_properties` of its laundry and
    lumps."""
    return rotating_mass_properties(params, load.laundry_mass, load.lumps, lump_model)


def rotating_mass_properties(params: MachineParams, laundry_mass: float,
                             lumps: Sequence[UnbalanceLump | PointLump],
                             lump_model: str = "links") -> DrumMassProperties:
    """Drum shell plus evenly spread laundry; lumps as point masses (none while the
    laundry tumbles, with ``"forces"``).

    With ``lump_model="links"`` each lump is its own link on a fixed joint rather than
    folded into the drum link's inertia: PyBullet ignores a link's inertial-frame
    orientation, so the products of inertia that carry a lump's axial offset (its dynamic
    unbalance, the yaw and pitch moment) would be lost. Measured: folded in, a front lump
    gave the floor 18 % of its yaw moment. With ``"forces"`` the lumps' masses are folded
    in (their m r^2 in the axial inertia, their transverse inertia as its average over a
    turn, m (x^2 + r^2 / 2)), and their static and couple unbalance, exact, come back as
    the wrench of kernel.lump_wrench from ``moments``: no link per lump, and a lump can
    move or change its mass without rebuilding the body.
    """
    if lump_model not in LUMP_MODELS:
        raise ValueError(f"lump_model = {lump_model!r}: must be one of {list(LUMP_MODELS)}")
    d = params.drum
    r = d.radius
    k2 = (LAUNDRY_GYRATION * r) ** 2
    m = laundry_mass
    axial = d.axial_inertia + m * k2
    transverse = d.transverse_inertia + m * (k2 / 2 + d.length ** 2 / 12)
    positions = []
    for lump in lumps:
        if lump.radius > r:
            raise ValueError(f"lump.radius = {lump.radius} m: must be at most the drum radius "
                             f"drum.radius = {r} m")
        angle = math.radians(lump.angle_deg)
        positions.append((lump.axial * d.length / 2, lump.radius * math.cos(angle),
                          lump.radius * math.sin(angle)))
    if lump_model == "links":
        return DrumMassProperties(d.mass + m, (axial, transverse, transverse),
                                  tuple(lp.mass for lp in lumps), tuple(positions))
    mx = sy = sz = py = pz = qc = qs = total = 0.0
    for lump, (x, y, z) in zip(lumps, positions, strict=True):
        mu = lump.mass
        total += mu
        axial += mu * (y * y + z * z)
        transverse += mu * (x * x + (y * y + z * z) / 2)
        mx += mu * x
        sy += mu * y
        sz += mu * z
        py += mu * x * y
        pz += mu * x * z
        qc += mu * (y * y - z * z) / 2
        qs += mu * y * z
    return DrumMassProperties(d.mass + m + total, (axial, transverse, transverse), (), (),
                              (mx, sy, sz, py, pz, qc, qs))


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
                foot_mu: float, lump_model: str = "links") -> WorldIds:
    """Create every body in ``client`` (which must be empty) and return their ids."""
    cab, tub_p, sim = params.cabinet, params.tub, params.sim
    kw = {"physicsClientId": client}
    pb.setGravity(0, 0, -sim.gravity, **kw)
    pb.setPhysicsEngineParameter(fixedTimeStep=sim.dt, numSolverIterations=sim.solver_iterations,
                                 numSubSteps=0, deterministicOverlappingPairs=1,
                                 enableConeFriction=1, **kw)

    plane = pb.createCollisionShape(pb.GEOM_PLANE, **kw)
    # A plain visual box: the plane's default checkerboard costs 6 ms of texture per build.
    floor_visual = pb.createVisualShape(pb.GEOM_BOX, halfExtents=(20.0, 20.0, 0.001),
                                        visualFramePosition=(0, 0, -0.001),
                                        rgbaColor=FLOOR_RGBA, **kw)
    floor = pb.createMultiBody(0, plane, floor_visual, **kw)
    pb.changeDynamics(floor, -1, lateralFriction=1.0, rollingFriction=0.0,
                      spinningFriction=0.0, restitution=0.0, **kw)

    cab_com = (0.0, 0.0, cab.com_height)
    fr = cab.foot_radius
    fx, fy = cab.foot_half_spacing_x, cab.foot_half_spacing_y
    feet_centres = [(sx * fx, sy * fy, fr - cab.com_height) for sx in (1, -1) for sy in (1, -1)]
    feet_shape = pb.createCollisionShapeArray(
        [pb.GEOM_SPHERE] * 4, radii=[fr] * 4, collisionFramePositions=feet_centres, **kw)
    tub_com = (tub_p.center_x, 0.0, tub_p.center_height)
    cab_visual = create_visuals(client, cabinet_visuals(params, cab_com, tub_com))
    cab_mass = 0.0 if sim.cabinet_fixed else cab.mass
    cabinet = pb.createMultiBody(cab_mass, feet_shape, cab_visual, basePosition=cab_com, **kw)
    pb.changeDynamics(cabinet, -1, localInertiaDiagonal=cab.principal_inertia(),
                      lateralFriction=foot_mu, rollingFriction=0.0, spinningFriction=0.0,
                      restitution=0.0, linearDamping=0.0, angularDamping=0.0,
                      contactStiffness=cab.foot_stiffness, contactDamping=cab.foot_damping,
                      **kw)

    drum = drum_mass_properties(params, load, lump_model)
    tub_visual = create_visuals(client, [Visual(
        pb.GEOM_CYLINDER, TUB_RGBA, orientation=ALONG_X, radius=tub_p.outer_radius,
        length=tub_p.length)])
    face_x = tub_p.length / 2 + 0.002  # the drum's face, just proud of the tub's front
    # Lumps carried as forces are drawn on the drum's own face where the load puts them
    # at the start (a redistribution moves their forces, not these shapes).
    folded = [] if drum.lump_masses else [
        _lump_visual(face_x, lp.mass, lp.radius * math.cos(lp.angle_rad),
                     lp.radius * math.sin(lp.angle_rad)) for lp in load.lumps]
    drum_visual = create_visuals(client, [
        Visual(pb.GEOM_CYLINDER, DRUM_RGBA, (face_x, 0, 0), ALONG_X,
               radius=params.drum.radius, length=0.004),
        Visual(pb.GEOM_BOX, STRIPE_RGBA, (face_x + 0.003, 0, params.drum.radius / 2),
               half_extents=(0.001, 0.012, params.drum.radius / 2)), *folded])
    lump_visuals = [
        create_visuals(client, [Visual(
            pb.GEOM_SPHERE, LUMP_RGBA, (face_x + 0.004 - pos[0], 0, 0),
            radius=_lump_radius(m))])
        for m, pos in zip(drum.lump_masses, drum.lump_positions, strict=True)]
    n_lumps = len(drum.lump_masses)
    tub = pb.createMultiBody(
        tub_p.mass, -1, tub_visual, basePosition=tub_com,
        linkMasses=[drum.mass, *drum.lump_masses],
        linkCollisionShapeIndices=[-1] * (1 + n_lumps),
        linkVisualShapeIndices=[drum_visual, *lump_visuals],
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


# ---------------------------------------------------------------- visual shapes
FLOOR_RGBA = (0.78, 0.76, 0.72, 1.0)
CABINET_RGBA = (0.93, 0.93, 0.96, 0.4)  # alpha: seen in the GUI, ignored by TinyRenderer
PANEL_RGBA = (0.80, 0.82, 0.86, 1.0)
SPRING_RGBA = (0.95, 0.65, 0.10, 1.0)
DAMPER_BODY_RGBA = (0.10, 0.35, 0.75, 1.0)
DAMPER_ROD_RGBA = (0.75, 0.78, 0.82, 1.0)
IMU_RGBA = (0.10, 0.70, 0.20, 1.0)
TUB_RGBA = (0.52, 0.55, 0.60, 1.0)
DRUM_RGBA = (0.22, 0.24, 0.28, 1.0)
STRIPE_RGBA = (0.90, 0.90, 0.90, 1.0)
LUMP_RGBA = (0.85, 0.10, 0.10, 1.0)
ALONG_X = (0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5))  # turns a cylinder's z axis onto x
EDGE = 0.008  # half thickness of the cabinet's frame edges (m)
MAX_VISUALS = 16  # shapes per createVisualShapeArray call


@dataclass(frozen=True)
class Visual:
    """One visual-only shape in a body's frame (PyBullet quaternion order x, y, z, w)."""

    shape: int
    rgba: tuple[float, float, float, float]
    position: Vec = (0.0, 0.0, 0.0)
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    half_extents: Vec = (0.0, 0.0, 0.0)
    radius: float = 0.0
    length: float = 0.0


def _lump_radius(mass: float) -> float:
    """A lump's ball on the drum's face, sized by its mass (m)."""
    return 0.02 * (mass / 0.5) ** (1 / 3) + 0.01


def _lump_visual(face_x: float, mass: float, y: float, z: float) -> Visual:
    return Visual(pb.GEOM_SPHERE, LUMP_RGBA, (face_x + 0.004, y, z), radius=_lump_radius(mass))


def create_visuals(client: int, visuals: list[Visual]) -> int:
    if not 1 <= len(visuals) <= MAX_VISUALS:  # PyBullet 3.2.7 segfaults beyond 16
        raise ValueError(f"{len(visuals)} visual shapes: PyBullet takes 1 to {MAX_VISUALS}")
    return pb.createVisualShapeArray(
        [v.shape for v in visuals], radii=[v.radius for v in visuals],
        halfExtents=[v.half_extents for v in visuals], lengths=[v.length for v in visuals],
        visualFramePositions=[v.position for v in visuals],
        visualFrameOrientations=[v.orientation for v in visuals],
        rgbaColors=[v.rgba for v in visuals], physicsClientId=client)


def _rod(a: Vec, b: Vec, radius: float, rgba: tuple[float, float, float, float]) -> Visual:
    """A cylinder from ``a`` to ``b``."""
    d = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
    length = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
    ux, uy, uz = (c / length for c in d)
    # the rotation taking z onto u: axis z x u = (-uy, ux, 0), angle acos(uz)
    s = math.hypot(ux, uy)
    if s < 1e-12:
        quat = (0.0, 0.0, 0.0, 1.0) if uz > 0 else (1.0, 0.0, 0.0, 0.0)
    else:
        half = math.acos(max(-1.0, min(1.0, uz))) / 2
        k = math.sin(half) / s
        quat = (-uy * k, ux * k, 0.0, math.cos(half))
    mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2)
    return Visual(pb.GEOM_CYLINDER, rgba, mid, quat, radius=radius, length=length)


def suspension_lines(params: MachineParams, tub_com: Vec) -> list[tuple[str, Vec, Vec]]:
    """(name, cabinet anchor, tub anchor) of each spring and damper at the design pose,
    machine frame: the anchors suspension.Suspension resolves."""
    sp, dp = params.spring, params.damper
    cx = tub_com[0]
    reach = (dp.tub_anchor_z - dp.cabinet_anchor_z) / math.tan(math.radians(dp.angle_deg))
    lines = []
    for side, sign in (("left", 1.0), ("right", -1.0)):
        lines.append((f"spring_{side}", (cx, sign * sp.cabinet_anchor_y, sp.cabinet_anchor_z),
                      (cx, sign * sp.tub_anchor_y, sp.tub_anchor_z)))
        lines.append((f"damper_{side}",
                      (cx, sign * (dp.tub_anchor_y + reach), dp.cabinet_anchor_z),
                      (cx, sign * dp.tub_anchor_y, dp.tub_anchor_z)))
    return lines


def cabinet_visuals(params: MachineParams, cab_com: Vec, tub_com: Vec) -> list[Visual]:
    """The cabinet's visual shapes, in its centre-of-mass frame (at most 16: no feet, which
    are 12 mm spheres)."""
    cab = params.cabinet
    hx, hy, h = cab.depth / 2, cab.width / 2, cab.height
    z0 = -cab.com_height  # the cabinet's bottom, COM frame

    def local(p: Vec) -> Vec:
        return (p[0] - cab_com[0], p[1] - cab_com[1], p[2] - cab_com[2])

    # The back panel, then the frame's other 8 edges (the panel covers the back 4).
    out = [Visual(pb.GEOM_BOX, PANEL_RGBA, (-hx + EDGE, 0, z0 + h / 2),
                  half_extents=(EDGE, hy, h / 2))]
    for y in (-hy, hy):
        for z in (z0 + EDGE, z0 + h - EDGE):
            out.append(Visual(pb.GEOM_BOX, CABINET_RGBA, (0, y, z), half_extents=(hx, EDGE, EDGE)))
        out.append(Visual(pb.GEOM_BOX, CABINET_RGBA, (hx - EDGE, y, z0 + h / 2),
                          half_extents=(EDGE, EDGE, h / 2)))
    for z in (z0 + EDGE, z0 + h - EDGE):
        out.append(Visual(pb.GEOM_BOX, CABINET_RGBA, (hx - EDGE, 0, z),
                          half_extents=(EDGE, hy, EDGE)))
    for name, a, b in suspension_lines(params, tub_com):
        a, b = local(a), local(b)
        if name.startswith("spring"):
            out.append(_rod(a, b, 0.013, SPRING_RGBA))
        else:  # the damper's body on the cabinet, its rod up to the tub
            mid = tuple(a[i] + 0.55 * (b[i] - a[i]) for i in range(3))
            out.append(_rod(a, mid, 0.022, DAMPER_BODY_RGBA))  # type: ignore[arg-type]
            out.append(_rod(mid, b, 0.009, DAMPER_ROD_RGBA))  # type: ignore[arg-type]
    imu = local(params.imu.position)
    out.append(Visual(pb.GEOM_BOX, IMU_RGBA, (imu[0] - 0.01, imu[1], imu[2]),
                      half_extents=(0.01, 0.02, 0.015)))
    assert len(out) <= MAX_VISUALS
    return out


def _check_inertia(client: int, body: int, link: int, expected) -> None:
    """Read the inertia back: PyBullet silently misroutes some changeDynamics calls."""
    if expected is None:
        return
    got = pb.getDynamicsInfo(body, link, physicsClientId=client)[2]
    if any(abs(g - e) > 1e-9 * max(1.0, abs(e)) for g, e in zip(got, expected, strict=True)):
        raise RuntimeError(f"PyBullet holds inertia {got} for body {body} link {link}, "
                           f"expected {tuple(expected)}")

