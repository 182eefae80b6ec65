"""SpinCycle's render modes: rgb_array frames from PyBullet's TinyRenderer, and whether
"human" can open PyBullet's GUI.
"""

from __future__ import annotations

import os
import sys
import warnings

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
