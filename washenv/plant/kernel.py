"""The compiled per-step hot path: suspension force laws, bump stop, ground truth, IMU buffer.

Every physics step runs these two functions, so they are compiled with numba: in
interpreted Python the same arithmetic cost about 90 us a step against PyBullet's own
15 us ``stepSimulation``. They take raw PyBullet tuples (position, (x, y, z, w)
quaternion, velocity, angular velocity) and flat float64 arrays, so a call costs about
2 us of dispatch. ``suspension_kernel.py_func`` is the same code, interpreted; a test
checks that both agree.

Layouts are fixed by the index constants below; ``Suspension`` (suspension.py) packs the
constants and unpacks the outputs, ``GroundTruth`` (truth.py) names the accumulators.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# --- constants array: per element (2 springs, then 2 dampers) 8 values --------------
ELEMENT_SIZE = 8  # cab anchor (3), tub anchor (3), stiffness, rest length
SPRINGS = 0
DAMPERS = 2 * ELEMENT_SIZE
STICK_VELOCITY = 4 * ELEMENT_SIZE
GASKET_K = STICK_VELOCITY + 1  # 3 translational stiffnesses
GASKET_KR = GASKET_K + 3  # 3 rotational stiffnesses
GASKET_C = GASKET_KR + 3
GASKET_CR = GASKET_C + 1
TUB_DESIGN = GASKET_CR + 1  # tub COM in the cabinet COM frame at the design pose
BUMP_CLEARANCE = TUB_DESIGN + 3  # radial clearance in the cabinet's y-z plane (m)
BUMP_K = BUMP_CLEARANCE + 1  # contact stiffness K (N/m^n)
BUMP_N = BUMP_K + 1  # exponent n
BUMP_DAMPING = BUMP_N + 1  # Flores et al. (2011): 8 (1 - e) / (5 e), times K / v-
BUMP_V_MIN = BUMP_DAMPING + 1  # floor of the approach speed v- (m/s)
N_CONSTANTS = BUMP_V_MIN + 1

# --- bump-stop state, carried across steps -------------------------------------------
BUMP_IN_CONTACT = 0  # 1.0 while the tub is past the clearance
BUMP_APPROACH = 1  # v-, the approach speed at the first step of this contact (m/s)
N_BUMP_STATE = 2

# --- output array --------------------------------------------------------------------
TUB_FORCE = 0
TUB_TORQUE = 3
CAB_FORCE = 6
CAB_TORQUE = 9
DAMPER_FORCE = 12  # axial force on the tub, + pushes it away from the cabinet anchor
DAMPER_FRICTION = 14
DAMPER_STROKE = 16
DAMPER_ANGLE = 18  # to the floor
SPRING_TENSION = 20
SPRING_ANGLE = 22  # to the horizontal
TUB_OFFSET = 24  # cabinet frame, from the design position
TUB_ROTATION = 27  # rotation vector, cabinet frame
BUMP_FORCE = 30  # normal contact force of the bump stop (N, >= 0)
BUMP_PENETRATION = 31  # radial penetration past the clearance (m, 0 when clear)
BUMP_NEW = 32  # 1.0 on the first step of a contact (a strike), else 0.0
N_OUTPUTS = 33

# --- ground-truth accumulators ---------------------------------------------------------
FOOT_NORMAL = 0  # 4, last step (N)
FOOT_SLIP = 4  # 4, sliding path of each foot (m)
LIFT_OFF_TIME = 8  # time with at least one foot unloaded (s)
LIFT_OFF_RUN = 9  # current continuous lift-off duration (s)
MAX_LIFT_OFF_RUN = 10
EXCURSION = 11  # radial tub offset in the cabinet's y-z plane, last step (m)
MAX_EXCURSION = 12
MAX_EXCURSION_3D = 13
MAX_DAMPER_FORCE = 14  # 2
DRIFT = 16  # horizontal distance of the cabinet COM from its start (m)
YAW = 17  # heading change, wrapped to [-pi, pi)
START_X = 18
START_Y = 19
START_YAW = 20
IMU_PREV_VEL = 21  # 3, IMU point velocity at the previous step (world frame)
STEPS = 24  # physics steps accumulated (the N of every RMS below)
STRIKES = 25  # contacts of the tub with the bump stop
STRIKE_PEAK_FORCE = 26  # largest bump-stop force (N)
STRIKE_IMPULSE = 27  # integral of the bump-stop force over time (N s)
MAX_PENETRATION = 28  # deepest penetration past the clearance (m)
SUM_FLOOR_V2 = 29  # sum of (vertical floor reaction - static weight)^2 (N^2)
SUM_FLOOR_H2 = 30  # sum of the squared horizontal floor reaction (N^2)
PEAK_FLOOR_V = 31  # largest |vertical reaction - static weight| (N)
PEAK_FLOOR_H = 32  # largest horizontal floor reaction (N)
SUM_IMU_ACC2 = 33  # sum of |true acceleration of the IMU point|^2 ((m/s^2)^2)
SUM_IMU_RATE2 = 34  # sum of |cabinet angular rate|^2 ((rad/s)^2)
SUM_EXCURSION2 = 35  # sum of the squared radial tub excursion (m^2)
MAX_TILT = 36  # largest angle between the cabinet's z axis and the vertical (rad)
N_TRUTH = 37

# --- truth geometry array: the IMU point, the four foot contact points, the weight ---
IMU_LOCAL = 0
FEET_LOCAL = 3
STATIC_WEIGHT = FEET_LOCAL + 12  # the whole machine's weight (N): the static floor load
N_GEOMETRY = STATIC_WEIGHT + 1

# --- rotating lumps carried as forces (Plant(lump_model="forces")) -----------------
# The lumps' moments in the drum's own frame (x along the drum axis from its centre, m;
# y, z across it): lump_wrench turns them into what the lumps' masses, folded into the
# drum link at its centre with their average inertia, would lack.
LUMP_MX = 0  # sum m x (kg m): the axial first moment
LUMP_SY = 1  # sum m y, sum m z (kg m): the static unbalance
LUMP_SZ = 2
LUMP_PY = 3  # sum m x y, sum m x z (kg m^2): the couple unbalance
LUMP_PZ = 4
LUMP_QC = 5  # sum m (y^2 - z^2) / 2, sum m y z (kg m^2): the inertia's turning part
LUMP_QS = 6
N_LUMP = 7

# --- drum state carried across steps for lump_wrench -----------------------------------
DRUM_ANGLE = 0  # the drum joint's angle (rad) and rate (rad/s) at the step's start
DRUM_RATE = 1
DRUM_PREV_RATE = 2  # its rate one step earlier: the drum's angular acceleration
TUB_PREV_VEL = 3  # 3, the tub's velocity one step earlier: the drum centre's acceleration
TUB_PREV_OMEGA = 6  # 3, the tub's angular velocity one step earlier
N_DRUM = 9

# --- the lumps' wrench (world frame), applied with the suspension's ----------------------
WRENCH_FORCE = 0  # at the drum centre (the tub's COM)
WRENCH_TORQUE = 3  # across the drum axis: on the tub
WRENCH_AXIAL = 6  # along the drum axis: on the drum link, against its motor
N_WRENCH = 9

# --- floor contact summary handed to the post-step kernel ------------------------------
# (normal force of each foot (4, FOOT_NAMES order), total reaction on the cabinet (3,
# world frame)): see contact.floor_contact.


@njit(cache=True)
def quat_to_mat(q):  # pragma: no cover - compiled
    x, y, z, w = q[0], q[1], q[2], q[3]
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    return (1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy),
            2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx),
            2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy))


@njit(cache=True)
def _rot(m, x, y, z):  # pragma: no cover - compiled
    return (m[0] * x + m[1] * y + m[2] * z,
            m[3] * x + m[4] * y + m[5] * z,
            m[6] * x + m[7] * y + m[8] * z)


@njit(cache=True)
def _rot_t(m, x, y, z):  # pragma: no cover - compiled
    return (m[0] * x + m[3] * y + m[6] * z,
            m[1] * x + m[4] * y + m[7] * z,
            m[2] * x + m[5] * y + m[8] * z)


@njit(cache=True)
def _add_element_force(out, ra0, ra1, ra2, rb0, rb1, rb2, f0, f1, f2):  # pragma: no cover
    # f acts on the tub at arm rb, -f on the cabinet at arm ra (arms from the COMs).
    out[TUB_FORCE] += f0
    out[TUB_FORCE + 1] += f1
    out[TUB_FORCE + 2] += f2
    out[TUB_TORQUE] += rb1 * f2 - rb2 * f1
    out[TUB_TORQUE + 1] += rb2 * f0 - rb0 * f2
    out[TUB_TORQUE + 2] += rb0 * f1 - rb1 * f0
    out[CAB_FORCE] -= f0
    out[CAB_FORCE + 1] -= f1
    out[CAB_FORCE + 2] -= f2
    out[CAB_TORQUE] -= ra1 * f2 - ra2 * f1
    out[CAB_TORQUE + 1] -= ra2 * f0 - ra0 * f2
    out[CAB_TORQUE + 2] -= ra0 * f1 - ra1 * f0


@njit(cache=True)
def suspension_kernel(c, cp, cq, cv, cw, tp, tq, tv, tw, f_left, f_right, bump,
                      out):  # pragma: no cover - compiled
    """All suspension forces for one state; fills ``out`` (layout above).

    ``bump`` is the bump stop's state (layout above), updated in place: a contact
    remembers its approach speed from its first step to its last.
    """
    for i in range(N_OUTPUTS):
        out[i] = 0.0
    mc = quat_to_mat(cq)
    mt = quat_to_mat(tq)
    for e in range(4):
        b = e * ELEMENT_SIZE
        ra0, ra1, ra2 = _rot(mc, c[b], c[b + 1], c[b + 2])
        rb0, rb1, rb2 = _rot(mt, c[b + 3], c[b + 4], c[b + 5])
        d0 = tp[0] + rb0 - cp[0] - ra0
        d1 = tp[1] + rb1 - cp[1] - ra1
        d2 = tp[2] + rb2 - cp[2] - ra2
        length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        n0, n1, n2 = d0 / length, d1 / length, d2 / length  # cabinet -> tub
        stretch = length - c[b + 7]
        if e < 2:  # spring: tension pulls the tub towards the cabinet anchor
            tension = c[b + 6] * stretch
            _add_element_force(out, ra0, ra1, ra2, rb0, rb1, rb2,
                               -tension * n0, -tension * n1, -tension * n2)
            out[SPRING_TENSION + e] = tension
            out[SPRING_ANGLE + e] = math.asin(max(-1.0, min(1.0, -n2)))
        else:  # damper: regularised Coulomb friction on the stroke rate + element stiffness
            j = e - 2
            # Relative velocity of the anchors along the element.
            rate = ((tv[0] + tw[1] * rb2 - tw[2] * rb1 - cv[0] - cw[1] * ra2 + cw[2] * ra1) * n0
                    + (tv[1] + tw[2] * rb0 - tw[0] * rb2 - cv[1] - cw[2] * ra0 + cw[0] * ra2)
                    * n1
                    + (tv[2] + tw[0] * rb1 - tw[1] * rb0 - cv[2] - cw[0] * ra1 + cw[1] * ra0)
                    * n2)
            fmax = f_left if j == 0 else f_right
            # Not a mode switch (plant/damper_drive.py hands zero limits to released dampers and a
            # locked suspension): it keeps a zero limit's friction an exact +0.0, where
            # -0.0 * tanh(rate) is -0.0 for a positive rate (NaN for a non-finite one), which
            # would change the outputs' bits.
            friction = -fmax * math.tanh(rate / c[STICK_VELOCITY]) if fmax > 0.0 else 0.0
            axial = friction - c[b + 6] * stretch
            _add_element_force(out, ra0, ra1, ra2, rb0, rb1, rb2,
                               axial * n0, axial * n1, axial * n2)
            out[DAMPER_FORCE + j] = axial
            out[DAMPER_FRICTION + j] = friction
            out[DAMPER_STROKE + j] = stretch
            out[DAMPER_ANGLE + j] = math.asin(max(-1.0, min(1.0, n2)))

    # Gasket: a linear 6-axis bushing on the tub's pose relative to its design pose in
    # the cabinet frame, acting at the tub COM.
    r0, r1, r2 = tp[0] - cp[0], tp[1] - cp[1], tp[2] - cp[2]
    l0, l1, l2 = _rot_t(mc, r0, r1, r2)
    off0 = l0 - c[TUB_DESIGN]
    off1 = l1 - c[TUB_DESIGN + 1]
    off2 = l2 - c[TUB_DESIGN + 2]
    # Velocity of the tub COM relative to the cabinet point under it, cabinet frame.
    dv0, dv1, dv2 = _rot_t(mc, tv[0] - cv[0] - (cw[1] * r2 - cw[2] * r1),
                           tv[1] - cv[1] - (cw[2] * r0 - cw[0] * r2),
                           tv[2] - cv[2] - (cw[0] * r1 - cw[1] * r0))
    gc = c[GASKET_C]
    f0, f1, f2 = _rot(mc, -c[GASKET_K] * off0 - gc * dv0, -c[GASKET_K + 1] * off1 - gc * dv1,
                      -c[GASKET_K + 2] * off2 - gc * dv2)
    _add_element_force(out, r0, r1, r2, 0.0, 0.0, 0.0, f0, f1, f2)
    # Relative rotation q_rel = conj(q_cab) q_tub, a rotation vector in the cabinet frame.
    ax, ay, az, aw = -cq[0], -cq[1], -cq[2], cq[3]
    bx, by, bz, bw = tq[0], tq[1], tq[2], tq[3]
    qx = aw * bx + ax * bw + ay * bz - az * by
    qy = aw * by - ax * bz + ay * bw + az * bx
    qz = aw * bz + ax * by - ay * bx + az * bw
    qw = aw * bw - ax * bx - ay * by - az * bz
    if qw < 0.0:
        qx, qy, qz, qw = -qx, -qy, -qz, -qw
    s = math.sqrt(qx * qx + qy * qy + qz * qz)
    k = 2.0 if s < 1e-12 else 2.0 * math.atan2(s, qw) / s
    th0, th1, th2 = qx * k, qy * k, qz * k
    dw0, dw1, dw2 = _rot_t(mc, tw[0] - cw[0], tw[1] - cw[1], tw[2] - cw[2])
    gcr = c[GASKET_CR]
    t0, t1, t2 = _rot(mc, -c[GASKET_KR] * th0 - gcr * dw0, -c[GASKET_KR + 1] * th1 - gcr * dw1,
                      -c[GASKET_KR + 2] * th2 - gcr * dw2)
    out[TUB_TORQUE] += t0
    out[TUB_TORQUE + 1] += t1
    out[TUB_TORQUE + 2] += t2
    out[CAB_TORQUE] -= t0
    out[CAB_TORQUE + 1] -= t1
    out[CAB_TORQUE + 2] -= t2
    out[TUB_OFFSET] = off0
    out[TUB_OFFSET + 1] = off1
    out[TUB_OFFSET + 2] = off2
    out[TUB_ROTATION] = th0
    out[TUB_ROTATION + 1] = th1
    out[TUB_ROTATION + 2] = th2

    # Bump stop: the tub's rim meets the cabinet's rubber stop when the tub COM's radial
    # offset in the cabinet's y-z plane exceeds the clearance. Hunt & Crossley's
    # F = K d^n (1 + D d'/v-) with Flores et al.'s D = 8 (1 - e) / (5 e), which gives the
    # restitution e over its whole range; the force pushes the tub back along the radial
    # normal and never pulls. It acts on the tub at its COM and, equal and opposite, on
    # the cabinet at the same point, so a strike reaches the feet and the floor.
    radial = math.sqrt(off1 * off1 + off2 * off2)
    depth = radial - c[BUMP_CLEARANCE]
    out[BUMP_NEW] = 0.0
    if depth > 0.0:
        n1, n2 = off1 / radial, off2 / radial
        rate = dv1 * n1 + dv2 * n2
        if bump[BUMP_IN_CONTACT] == 0.0:
            bump[BUMP_IN_CONTACT] = 1.0
            bump[BUMP_APPROACH] = max(rate, c[BUMP_V_MIN])
            out[BUMP_NEW] = 1.0
        force = c[BUMP_K] * depth ** c[BUMP_N] * (
            1.0 + c[BUMP_DAMPING] * rate / bump[BUMP_APPROACH])
        force = max(force, 0.0)
        b0, b1, b2 = _rot(mc, 0.0, -force * n1, -force * n2)
        _add_element_force(out, r0, r1, r2, 0.0, 0.0, 0.0, b0, b1, b2)
        out[BUMP_FORCE] = force
        out[BUMP_PENETRATION] = depth
    else:
        bump[BUMP_IN_CONTACT] = 0.0
        out[BUMP_FORCE] = 0.0
        out[BUMP_PENETRATION] = 0.0


@njit(cache=True)
def post_step_kernel(geometry, cp, cq, cv, cw, tv, contact, forces, acc, gyro_buf,
                     accel_buf, row, dt, gravity):  # pragma: no cover - compiled
    """Ground truth and the IMU's raw sample after one physics step.

    ``contact`` holds the four feet's contact normal forces and the floor's total
    reaction on the cabinet (layout above), ``forces`` the suspension output the step
    was taken with. Updates ``acc`` (layout above) and writes row ``row``
    of the IMU buffers: body-frame angular rate and specific force at the IMU point.
    Returns the larger squared speed of the two bodies (NaN if a state is not finite),
    for the instability check.
    """
    m = quat_to_mat(cq)
    unloaded = False
    for i in range(4):
        n = contact[i]
        acc[FOOT_NORMAL + i] = n
        if n > 0.0:
            g = FEET_LOCAL + 3 * i
            r0, r1, r2 = _rot(m, geometry[g], geometry[g + 1], geometry[g + 2])
            vx = cv[0] + cw[1] * r2 - cw[2] * r1
            vy = cv[1] + cw[2] * r0 - cw[0] * r2
            acc[FOOT_SLIP + i] += math.sqrt(vx * vx + vy * vy) * dt
        else:
            unloaded = True
    if unloaded:
        acc[LIFT_OFF_TIME] += dt
        acc[LIFT_OFF_RUN] += dt
        if acc[LIFT_OFF_RUN] > acc[MAX_LIFT_OFF_RUN]:
            acc[MAX_LIFT_OFF_RUN] = acc[LIFT_OFF_RUN]
    else:
        acc[LIFT_OFF_RUN] = 0.0
    o0, o1, o2 = forces[TUB_OFFSET], forces[TUB_OFFSET + 1], forces[TUB_OFFSET + 2]
    acc[EXCURSION] = math.sqrt(o1 * o1 + o2 * o2)
    acc[MAX_EXCURSION] = max(acc[MAX_EXCURSION], acc[EXCURSION])
    acc[MAX_EXCURSION_3D] = max(acc[MAX_EXCURSION_3D], math.sqrt(o0 * o0 + o1 * o1 + o2 * o2))
    for j in range(2):
        acc[MAX_DAMPER_FORCE + j] = max(acc[MAX_DAMPER_FORCE + j], abs(forces[DAMPER_FORCE + j]))
    acc[DRIFT] = math.hypot(cp[0] - acc[START_X], cp[1] - acc[START_Y])
    yaw = math.atan2(m[3], m[0]) - acc[START_YAW]
    acc[YAW] = (yaw + math.pi) % (2 * math.pi) - math.pi
    acc[SUM_EXCURSION2] += acc[EXCURSION] * acc[EXCURSION]
    acc[MAX_TILT] = max(acc[MAX_TILT], math.acos(max(-1.0, min(1.0, m[8]))))
    acc[STEPS] += 1.0

    # Strikes: counted at the first step of each contact.
    bump_force = forces[BUMP_FORCE]
    if forces[BUMP_NEW] != 0.0:
        acc[STRIKES] += 1.0
    acc[STRIKE_PEAK_FORCE] = max(acc[STRIKE_PEAK_FORCE], bump_force)
    acc[STRIKE_IMPULSE] += bump_force * dt
    acc[MAX_PENETRATION] = max(acc[MAX_PENETRATION], forces[BUMP_PENETRATION])

    # Dynamic floor force: the reaction minus the static weight.
    fv = contact[6] - geometry[STATIC_WEIGHT]
    fh2 = contact[4] * contact[4] + contact[5] * contact[5]
    acc[SUM_FLOOR_V2] += fv * fv
    acc[SUM_FLOOR_H2] += fh2
    acc[PEAK_FLOOR_V] = max(acc[PEAK_FLOOR_V], abs(fv))
    acc[PEAK_FLOOR_H] = max(acc[PEAK_FLOOR_H], math.sqrt(fh2))

    # IMU: velocity of the sensor point, differenced into the specific force (a sensor at
    # rest reads +1 g on z), both rotated into the cabinet (sensor) frame.
    r0, r1, r2 = _rot(m, geometry[IMU_LOCAL], geometry[IMU_LOCAL + 1], geometry[IMU_LOCAL + 2])
    v0 = cv[0] + cw[1] * r2 - cw[2] * r1
    v1 = cv[1] + cw[2] * r0 - cw[0] * r2
    v2 = cv[2] + cw[0] * r1 - cw[1] * r0
    p = IMU_PREV_VEL
    a0 = (v0 - acc[p]) / dt
    a1 = (v1 - acc[p + 1]) / dt
    a2 = (v2 - acc[p + 2]) / dt
    acc[SUM_IMU_ACC2] += a0 * a0 + a1 * a1 + a2 * a2
    acc[SUM_IMU_RATE2] += cw[0] * cw[0] + cw[1] * cw[1] + cw[2] * cw[2]
    a2 += gravity
    acc[p], acc[p + 1], acc[p + 2] = v0, v1, v2
    gyro_buf[row, 0], gyro_buf[row, 1], gyro_buf[row, 2] = _rot_t(m, cw[0], cw[1], cw[2])
    accel_buf[row, 0], accel_buf[row, 1], accel_buf[row, 2] = _rot_t(m, a0, a1, a2)
    sc = cv[0] * cv[0] + cv[1] * cv[1] + cv[2] * cv[2]
    st = tv[0] * tv[0] + tv[1] * tv[1] + tv[2] * tv[2]
    # Any non-finite state, the cabinet's angular rate and pose included (they feed the
    # IMU), is reported as unstable (NaN), never handed on.
    check = (sc + st + cw[0] + cw[1] + cw[2] + cp[0] + cp[1] + cp[2]
             + cq[0] + cq[1] + cq[2] + cq[3])
    if not math.isfinite(check):
        return math.nan
    return max(sc, st)


@njit(cache=True)
def _cross(a0, a1, a2, b0, b1, b2):  # pragma: no cover - compiled
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@njit(cache=True)
def lump_wrench(lumps, tq, tv, tw, drum, dt, gravity, wrench):  # pragma: no cover - compiled
    """The wrench (layout WRENCH_*) that point masses riding on the drum exert on it,
    beyond what their masses at the drum's centre exert (Plant(lump_model="forces")).

    The drum link carries the lumps' masses at its centre c with their inertia about c
    averaged over a turn (world.rotating_mass_properties), so Bullet gives the total mass,
    its weight, the spin inertia and the mean gyroscopic terms. Lumps at d_i from c, rigid
    on the drum, whose absolute angular velocity is W = Omega + w e_x (the tub's, plus the
    joint's rate about the drum axis), add exactly

        f = -W' x mu - W x (W x mu)
        tau = mu x (g - a_c) - dI W' - W x (dI W)

    about c, with mu = sum m d_i (the static unbalance and the axial first moment, from
    the moments ``lumps``, layout LUMP_*, turned by the drum angle) and dI the lumps'
    point-mass inertia minus its average (the couple's products sum m x y, sum m x z, and
    the part turning at twice the drum angle). Their main terms are the rotating
    unbalance force w^2 S, the couple's moment w^2 e_x x P and the gravity torque
    m g r sin(phi) the drive's ripple reads. W' and a_c come from the last step (the
    rates read after it; the step's own are not known before it). The torque along the
    drum axis goes on the drum link, where its motor answers it; the rest, with the
    force, on the tub.
    """
    m = quat_to_mat(tq)
    phi, w = drum[DRUM_ANGLE], drum[DRUM_RATE]
    c, s = math.cos(phi), math.sin(phi)
    c2, s2 = c * c - s * s, 2.0 * s * c
    # The moments in the tub's frame.
    u0 = lumps[LUMP_MX]
    u1 = lumps[LUMP_SY] * c - lumps[LUMP_SZ] * s
    u2 = lumps[LUMP_SY] * s + lumps[LUMP_SZ] * c
    py = lumps[LUMP_PY] * c - lumps[LUMP_PZ] * s
    pz = lumps[LUMP_PY] * s + lumps[LUMP_PZ] * c
    qc = lumps[LUMP_QC] * c2 - lumps[LUMP_QS] * s2
    qs = lumps[LUMP_QC] * s2 + lumps[LUMP_QS] * c2
    # The drum's absolute angular velocity and acceleration, the weight less the drum
    # centre's acceleration, all in the tub's frame.
    o0, o1, o2 = _rot_t(m, tw[0], tw[1], tw[2])
    od0, od1, od2 = _rot_t(m, (tw[0] - drum[TUB_PREV_OMEGA]) / dt,
                           (tw[1] - drum[TUB_PREV_OMEGA + 1]) / dt,
                           (tw[2] - drum[TUB_PREV_OMEGA + 2]) / dt)
    wd = (w - drum[DRUM_PREV_RATE]) / dt
    w0, w1, w2 = o0 + w, o1, o2
    # d/dt (w e_x) = w' e_x + w Omega x e_x, with Omega x e_x = (0, o2, -o1)
    a0, a1, a2 = od0 + wd, od1 + w * o2, od2 - w * o1
    g0, g1, g2 = _rot_t(m, -(tv[0] - drum[TUB_PREV_VEL]) / dt,
                        -(tv[1] - drum[TUB_PREV_VEL + 1]) / dt,
                        -gravity - (tv[2] - drum[TUB_PREV_VEL + 2]) / dt)
    x0, x1, x2 = _cross(a0, a1, a2, u0, u1, u2)
    v0, v1, v2 = _cross(w0, w1, w2, u0, u1, u2)
    y0, y1, y2 = _cross(w0, w1, w2, v0, v1, v2)
    f0, f1, f2 = -x0 - y0, -x1 - y1, -x2 - y2
    # dI = [[0, -py, -pz], [-py, -qc, -qs], [-pz, -qs, qc]]
    ia0 = -py * a1 - pz * a2
    ia1 = -py * a0 - qc * a1 - qs * a2
    ia2 = -pz * a0 - qs * a1 + qc * a2
    iw0 = -py * w1 - pz * w2
    iw1 = -py * w0 - qc * w1 - qs * w2
    iw2 = -pz * w0 - qs * w1 + qc * w2
    z0, z1, z2 = _cross(w0, w1, w2, iw0, iw1, iw2)
    k0, k1, k2 = _cross(u0, u1, u2, g0, g1, g2)
    t0, t1, t2 = k0 - ia0 - z0, k1 - ia1 - z1, k2 - ia2 - z2
    f0, f1, f2 = _rot(m, f0, f1, f2)
    t0, t1, t2 = _rot(m, t0, t1, t2)
    e0, e1, e2 = m[0], m[3], m[6]
    along = t0 * e0 + t1 * e1 + t2 * e2
    wrench[WRENCH_FORCE] = f0
    wrench[WRENCH_FORCE + 1] = f1
    wrench[WRENCH_FORCE + 2] = f2
    wrench[WRENCH_TORQUE] = t0 - along * e0
    wrench[WRENCH_TORQUE + 1] = t1 - along * e1
    wrench[WRENCH_TORQUE + 2] = t2 - along * e2
    wrench[WRENCH_AXIAL] = along * e0
    wrench[WRENCH_AXIAL + 1] = along * e1
    wrench[WRENCH_AXIAL + 2] = along * e2


def new_output() -> np.ndarray:
    return np.zeros(N_OUTPUTS)


def new_bump_state() -> np.ndarray:
    return np.zeros(N_BUMP_STATE)
