"""SpinCycle's render modes: rgb_array frames from PyBullet's TinyRenderer, and whether
"human" can open PyBullet's GUI.
"""

from __future__ import annotations

import os
import sys
import warnings
from typing import Any

import numpy as np
import pybullet as pb

#: rgb_array frames: size (pixels) and camera (target in m, distance m, yaw and pitch deg).
FRAME_SIZE = (400, 300)
CAMERA = {"target": (0.03, 0.0, 0.40), "distance": 1.7, "yaw": 62.0, "pitch": -16.0}


def wants_gui(render_mode: str | None) -> bool:
    """render_mode 'human': PyBullet's GUI, unless there is no display (a warning, which
    points at the caller's caller: the code that called reset)."""
    gui = render_mode == "human"
    headless = sys.platform.startswith(("linux", "freebsd")) and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    if gui and headless:
        warnings.warn("render_mode = 'human': no display (DISPLAY is unset), so "
                      "PyBullet's GUI cannot open; running without a window (use "
                      "render_mode = 'rgb_array' for frames)", RuntimeWarning,
                      stacklevel=3)
        gui = False
    return gui


def rgb_frame(client: int) -> np.ndarray:
    """The machine now, a (300, 400, 3) uint8 frame of PyBullet client ``client``.

    PyBullet's TinyRenderer on the CPU (no display needed), from visual-only shapes
    (washenv/plant/world.py): rendering never changes the simulation.
    """
    kw = {"physicsClientId": client}
    w, h = FRAME_SIZE
    view = pb.computeViewMatrixFromYawPitchRoll(
        CAMERA["target"], CAMERA["distance"], CAMERA["yaw"], CAMERA["pitch"], 0, 2, **kw)
    proj = pb.computeProjectionMatrixFOV(45, w / h, 0.1, 10, **kw)
    _, _, rgba, _, _ = pb.getCameraImage(w, h, view, proj, renderer=pb.ER_TINY_RENDERER, **kw)
    return np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3].copy()


class MotionView:
    """The plant drawn for a video: a second PyBullet client holding the same bodies,
    posed from the plant's, never stepped, so the simulation is untouched.

    - **It follows the cabinet**: the camera keeps the cabinet where ``rgb_frame``'s
      camera sees it at rest, and a floor grid (lines every ``GRID_M``) shows the
      walking.
    - **Displacements scaled by** ``scale``: each body is drawn at its rest pose plus
      ``scale`` times its displacement from it (translation and rotation angle), so the
      millimetres of the cabinet's and tub's motion are visible; ``scale = 1`` is true.
    - **Not stroboscopic at the drum's speed**: a frame is the mean of ``subframes``
      renders with the drum at the angles it swept during the last ``exposure_s``
      (a camera's exposure), so the drum shows its rotation as a blur whatever the
      frame rate, instead of standing still or turning backwards.
    """

    GRID_M = 0.1

    def __init__(self, plant: Any, scale: float = 10.0, exposure_s: float = 0.02,
                 subframes: int = 6, *, grid: bool = True) -> None:
        from washenv.plant.world import build_world

        if not (isinstance(scale, int | float) and 1.0 <= scale <= 1000.0):
            raise ValueError(f"scale = {scale!r}: must be a number in [1, 1000]")
        if not (isinstance(exposure_s, int | float) and 0.0 <= exposure_s <= 1.0):
            raise ValueError(f"exposure_s = {exposure_s!r}: must be in [0, 1] s")
        if isinstance(subframes, bool) or not isinstance(subframes, int) or \
                not 1 <= subframes <= 64:
            raise ValueError(f"subframes = {subframes!r}: must be an integer in [1, 64]")
        self.scale, self.exposure_s, self.subframes = float(scale), float(exposure_s), subframes
        self._plant = plant
        self.client = pb.connect(pb.DIRECT)
        self.ids = build_world(self.client, plant.params, plant.load, plant.foot_mu)
        if grid:
            self._add_grid()
        src = plant.ids
        kw = {"physicsClientId": plant.client}
        self._rest = [pb.getBasePositionAndOrientation(b, **kw)
                      for b in (src.cabinet, src.tub)]

    def _add_grid(self) -> None:
        from washenv.plant.world import Visual, create_visuals

        n = 10  # lines each side of the origin, along x and along y
        half = n * self.GRID_M
        lines = [Visual(pb.GEOM_BOX, (0.55, 0.55, 0.55, 1.0), (k * self.GRID_M, 0.0, 0.0005),
                        half_extents=(0.002, half, 0.0005)) for k in range(-n, n + 1)]
        lines += [Visual(pb.GEOM_BOX, (0.55, 0.55, 0.55, 1.0), (0.0, k * self.GRID_M, 0.0005),
                         half_extents=(half, 0.002, 0.0005)) for k in range(-n, n + 1)]
        for i in range(0, len(lines), 16):  # at most 16 shapes a call
            shape = create_visuals(self.client, lines[i:i + 16])
            pb.createMultiBody(0, -1, shape, physicsClientId=self.client)

    def poses(self) -> list[tuple[tuple[float, ...], tuple[float, ...]]]:
        """The cabinet's and the tub's drawn poses: rest + scale x displacement."""
        src, kw = self._plant.ids, {"physicsClientId": self._plant.client}
        out = []
        for body, (p0, q0) in zip((src.cabinet, src.tub), self._rest, strict=True):
            p, q = pb.getBasePositionAndOrientation(body, **kw)
            _, q0_inv = pb.invertTransform((0, 0, 0), q0)
            _, dq = pb.multiplyTransforms((0, 0, 0), q, (0, 0, 0), q0_inv)
            axis, angle = pb.getAxisAngleFromQuaternion(dq)
            dq_scaled = pb.getQuaternionFromAxisAngle(axis, angle * self.scale)
            _, q_vis = pb.multiplyTransforms((0, 0, 0), dq_scaled, (0, 0, 0), q0)
            out.append((tuple(a + self.scale * (b - a) for a, b in zip(p0, p, strict=True)),
                        tuple(q_vis)))
        return out

    def drum_angles(self) -> list[float]:
        """The drum angles the frame's subframes are drawn at: the last ``exposure_s``
        of its rotation, oldest first."""
        src, kw = self._plant.ids, {"physicsClientId": self._plant.client}
        angle, omega = pb.getJointState(src.tub, src.drum_joint, **kw)[:2]
        n = self.subframes
        return [angle - omega * self.exposure_s * (n - 1 - i) / max(n - 1, 1)
                for i in range(n)]

    def frame(self) -> np.ndarray:
        """The machine now, as ``rgb_frame`` draws it, scaled, followed and exposed."""
        kw = {"physicsClientId": self.client}
        (cab_p, cab_q), (tub_p, tub_q) = self.poses()
        pb.resetBasePositionAndOrientation(self.ids.cabinet, cab_p, cab_q, **kw)
        pb.resetBasePositionAndOrientation(self.ids.tub, tub_p, tub_q, **kw)
        rest = self._rest[0][0]
        aim: tuple[float, float, float] = CAMERA["target"]  # type: ignore[assignment]
        target = tuple(t + c - r for t, c, r in zip(aim, cab_p, rest, strict=True))
        w, h = FRAME_SIZE
        view = pb.computeViewMatrixFromYawPitchRoll(
            target, CAMERA["distance"], CAMERA["yaw"], CAMERA["pitch"], 0, 2, **kw)
        proj = pb.computeProjectionMatrixFOV(45, w / h, 0.1, 10, **kw)
        total = np.zeros((h, w, 3))
        angles = self.drum_angles()
        for angle in angles:
            pb.resetJointState(self.ids.tub, self.ids.drum_joint, angle, 0.0, **kw)
            _, _, rgba, _, _ = pb.getCameraImage(w, h, view, proj,
                                                 renderer=pb.ER_TINY_RENDERER, **kw)
            total += np.asarray(rgba, dtype=np.float64).reshape(h, w, 4)[:, :, :3]
        return np.rint(total / len(angles)).astype(np.uint8)

    def close(self) -> None:
        if self.client is not None:
            pb.disconnect(physicsClientId=self.client)
            self.client = None
