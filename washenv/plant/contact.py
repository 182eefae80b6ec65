"""The floor's contact summary, from pybullet's contact points (the interpreted loop).

stepper._floor_contact computes the same from Bullet's C API in the compiled loop; both
hand the post-step kernel the layout kernel.py describes.
"""

from __future__ import annotations

from collections.abc import Sequence

from washenv.plant.kinematics import Quat, Vec

FloorContact = tuple[float, float, float, float, float, float, float]


def floor_contact(contacts: Sequence, cp: Vec, cq: Quat) -> FloorContact:
    """Contact normal force per foot (FOOT_NAMES order), then the floor's total reaction
    on the cabinet (world frame: normal plus both friction forces of every point).

    A point belongs to the foot on its side of the cabinet COM in the cabinet frame (x to
    the front, y to the left); both axes are columns of the cabinet's rotation matrix.
    PyBullet's contact normal points from the floor (body B) to the cabinet, and its
    friction directions carry their forces' signs (measured: on a locked machine the
    reaction is -m_u omega^2 r of the lump, correlation -1.000).
    """
    x, y, z, w = cq
    ax0, ax1, ax2 = 1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)
    ay0, ay1, ay2 = 2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)
    normal = [0.0, 0.0, 0.0, 0.0]
    fx = fy = fz = 0.0
    for c in contacts:
        p = c[5]
        d0, d1, d2 = p[0] - cp[0], p[1] - cp[1], p[2] - cp[2]
        front = d0 * ax0 + d1 * ax1 + d2 * ax2 > 0.0
        left = d0 * ay0 + d1 * ay1 + d2 * ay2 > 0.0
        fn, n, f1, u, f2, w = c[9], c[7], c[10], c[11], c[12], c[13]
        normal[(0 if front else 2) + (0 if left else 1)] += fn
        fx += fn * n[0] + f1 * u[0] + f2 * w[0]
        fy += fn * n[1] + f1 * u[1] + f2 * w[1]
        fz += fn * n[2] + f1 * u[2] + f2 * w[2]
    return normal[0], normal[1], normal[2], normal[3], fx, fy, fz
