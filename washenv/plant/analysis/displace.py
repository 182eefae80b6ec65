"""A free vibration's or a strike's initial condition: the tub moved and set moving."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import pybullet as pb

from washenv.plant.kinematics import Vec

if TYPE_CHECKING:
    from washenv.plant.plant import Plant


def displace_tub(plant: Plant, q: Sequence[float],
                 velocity: Vec = (0.0, 0.0, 0.0)) -> None:
    """Move ``plant``'s tub by q = (dx, dy, dz, rx, ry, rz) (m, rotation vector in rad,
    world frame, about its COM) and give it ``velocity`` (m/s, world frame; default: stop
    it)."""
    kw = {"physicsClientId": plant.client}
    _, tub = plant.body_states()
    r = q[3:]
    angle = math.sqrt(sum(v * v for v in r))
    axis = [v / angle for v in r] if angle > 0 else [1.0, 0.0, 0.0]
    dq = pb.getQuaternionFromAxisAngle(axis, angle)
    _, q0 = pb.getBasePositionAndOrientation(plant.ids.tub, **kw)
    _, q_new = pb.multiplyTransforms((0, 0, 0), dq, (0, 0, 0), q0)
    pos = tuple(float(a + b) for a, b in zip(tub.pos, q[:3], strict=True))
    pb.resetBasePositionAndOrientation(plant.ids.tub, pos, q_new, **kw)
    pb.resetBaseVelocity(plant.ids.tub, velocity, (0, 0, 0), **kw)
    plant.reload_bodies()
