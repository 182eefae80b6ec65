"""Small 3-vector and rotation helpers on plain tuples.

On 3-vectors, plain float arithmetic is an order of magnitude faster than numpy
(np.cross costs about 16 us against 0.6 us here), and these run on every physics step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from washenv.plant.kernel import quat_to_mat

Vec = tuple[float, float, float]
Mat = tuple[float, float, float, float, float, float, float, float, float]  # row-major
Quat = tuple[float, float, float, float]  # PyBullet order (x, y, z, w)


@dataclass(frozen=True)
class BodyState:
    """Pose and velocity of a body's centre-of-mass frame, world frame."""

    pos: Vec
    quat: Quat  # PyBullet order (x, y, z, w)
    vel: Vec
    omega: Vec

    @property
    def mat(self) -> Mat:
        return quat_to_mat(self.quat)


def mat_to_quat(m: Mat) -> tuple[float, float, float, float]:
    """Row-major rotation matrix to an (x, y, z, w) quaternion (Shepperd's method)."""
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = m
    tr = m00 + m11 + m22
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        return ((m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, 0.25 * s)
    if m00 > m11 and m00 > m22:
        s = math.sqrt(1.0 + m00 - m11 - m22) * 2
        return (0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s)
    if m11 > m22:
        s = math.sqrt(1.0 + m11 - m00 - m22) * 2
        return ((m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s)
    s = math.sqrt(1.0 + m22 - m00 - m11) * 2
    return ((m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s)


def rot(m: Mat, v: Vec) -> Vec:
    return (m[0] * v[0] + m[1] * v[1] + m[2] * v[2],
            m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
            m[6] * v[0] + m[7] * v[1] + m[8] * v[2])


def rot_t(m: Mat, v: Vec) -> Vec:
    """Apply the transpose (inverse) rotation."""
    return (m[0] * v[0] + m[3] * v[1] + m[6] * v[2],
            m[1] * v[0] + m[4] * v[1] + m[7] * v[2],
            m[2] * v[0] + m[5] * v[1] + m[8] * v[2])


def cross(a: Vec, b: Vec) -> Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
