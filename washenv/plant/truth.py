"""Ground truth the paper could not measure: foot forces, slip, lift-off, tub excursion.

Updated after every physics step from the contact solver's normal forces and the
cabinet's kinematics; everything is cumulative over the episode unless named ``last``.
"""

from __future__ import annotations

import math

import pybullet as pb

from washenv.plant.kinematics import cross, rot
from washenv.plant.suspension import BodyState, SuspensionOutput

N_FEET = 4
FOOT_NAMES = ("front_left", "front_right", "back_left", "back_right")


class GroundTruth:
    """Running ground-truth accumulators of one episode (SI units)."""

    def __init__(self, ids, cab0: BodyState) -> None:  # ids: WorldIds
        self._ids = ids
        self.start_pos = cab0.pos
        self.start_yaw = _yaw(cab0)
        self.foot_normal = [0.0] * N_FEET
        self.foot_slip = [0.0] * N_FEET  # path length of each foot's sliding (m)
        self.lift_off_time = 0.0  # time with at least one foot unloaded (s)
        self.lift_off_run = 0.0  # current continuous lift-off duration (s)
        self.max_lift_off_run = 0.0
        self.max_excursion = 0.0  # radial tub offset in the y-z plane, cabinet frame (m)
        self.excursion = 0.0
        self.max_excursion_3d = 0.0
        self.max_damper_force = [0.0, 0.0]
        self.drift = 0.0
        self.yaw = 0.0
        self._update_pose(cab0)

    def _update_pose(self, cab: BodyState) -> None:
        dx = cab.pos[0] - self.start_pos[0]
        dy = cab.pos[1] - self.start_pos[1]
        self.drift = math.hypot(dx, dy)
        self.yaw = _wrap(_yaw(cab) - self.start_yaw)

    def update(self, cab: BodyState, out: SuspensionOutput, dt: float) -> None:
        ids = self._ids
        contacts = pb.getContactPoints(ids.cabinet, ids.floor, physicsClientId=ids.client)
        normal = [0.0] * N_FEET
        for c in contacts:
            p = c[5]
            # Foot by side of the cabinet COM in the cabinet frame (x front, y left).
            lx = (p[0] - cab.pos[0]) * cab.mat[0] + (p[1] - cab.pos[1]) * cab.mat[3] \
                + (p[2] - cab.pos[2]) * cab.mat[6]
            ly = (p[0] - cab.pos[0]) * cab.mat[1] + (p[1] - cab.pos[1]) * cab.mat[4] \
                + (p[2] - cab.pos[2]) * cab.mat[7]
            normal[(0 if lx > 0 else 2) + (0 if ly > 0 else 1)] += c[9]
        self.foot_normal = normal
        for i, n in enumerate(normal):
            if n > 0.0:
                r = rot(cab.mat, ids.feet_local[i])
                w = cross(cab.omega, r)
                vx, vy = cab.vel[0] + w[0], cab.vel[1] + w[1]
                self.foot_slip[i] += math.sqrt(vx * vx + vy * vy) * dt
        if min(normal) <= 0.0:
            self.lift_off_time += dt
            self.lift_off_run += dt
            if self.lift_off_run > self.max_lift_off_run:
                self.max_lift_off_run = self.lift_off_run
        else:
            self.lift_off_run = 0.0
        off = out.tub_offset
        self.excursion = math.hypot(off[1], off[2])
        if self.excursion > self.max_excursion:
            self.max_excursion = self.excursion
        e3 = math.sqrt(off[0] * off[0] + off[1] * off[1] + off[2] * off[2])
        if e3 > self.max_excursion_3d:
            self.max_excursion_3d = e3
        for i in (0, 1):
            f = abs(out.damper_force[i])
            if f > self.max_damper_force[i]:
                self.max_damper_force[i] = f
        self._update_pose(cab)

    @property
    def slip(self) -> float:
        """Mean sliding path of the four feet (m): the cabinet's walking distance."""
        return sum(self.foot_slip) / N_FEET

    def summary(self) -> dict[str, float]:
        return {
            "slip_mm": 1e3 * self.slip,
            "drift_mm": 1e3 * self.drift,
            "yaw_deg": math.degrees(self.yaw),
            "lift_off_s": self.lift_off_time,
            "max_lift_off_run_s": self.max_lift_off_run,
            "max_excursion_mm": 1e3 * self.max_excursion,
            "max_excursion_3d_mm": 1e3 * self.max_excursion_3d,
        }


def _yaw(cab: BodyState) -> float:
    # Heading of the cabinet's x axis in the floor plane.
    return math.atan2(cab.mat[3], cab.mat[0])


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi
