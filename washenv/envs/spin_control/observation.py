"""SpinControl's observation: what a washer's firmware has, never the load.

Per IMU sample (the last ``history``, oldest first): theta and alpha as in SpinCycle, and
the window RMS of each gyro and accelerometer axis over its host period. Per drive sample
(the last ``history``): the torque's mean over the host period and its ripple RMS over
the last whole drum revolution (:mod:`washenv.sensors.drive`). Then the measured drum
speed, the speed the drive commands now, its set-point, the damper level, whether a
redistribution is running, how many were done, and the fraction of the time budget left.
Physical value = observation x scale.

**Every slot is a real reading.** The window starts empty at reset; the env's warm-up
(the drum turning at the plateau before the episode starts) fills it, and
:meth:`SpinObservation.build` refuses a window that is not full, or a drive sample whose
ripple covers less than a whole revolution (``DriveSample.complete``), rather than hand
out a placeholder.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from washenv.envs.core.signals import OBS_CLIP, finish, sample_names, sample_values
from washenv.params import N_LEVELS
from washenv.sensors import DriveSample, ImuSample

TORQUE_SCALE = 10.0  # N m: the drive's mean torque
RIPPLE_SCALE = 2.0  # N m: 1.3 N m RMS is 0.9 kg at 0.21 m
RPM_SCALE = 1000.0
MAX_REDISTRIBUTIONS_SCALE = 3.0
DRIVE_SIGNALS = ("torque_mean", "torque_ripple_rms")
STATE_SIGNALS = ("drum_rpm", "commanded_rpm", "set_point_rpm", "level", "redistributing",
                 "redistributions", "time_left")


def observation_names(history: int) -> list[str]:
    names = sample_names(history, raw_imu=False, window_rms=True)
    for k in range(history):
        lag = history - 1 - k
        names += [f"{s}[t-{lag}]" if lag else s for s in DRIVE_SIGNALS]
    return names + list(STATE_SIGNALS)


class SpinObservation:
    """The last samples of both sensors and the observation built from them."""

    def __init__(self, history: int) -> None:
        self.history = history
        self.names = observation_names(history)
        self.space = spaces.Box(-OBS_CLIP, OBS_CLIP, (len(self.names),), np.float32)
        self.samples: list[ImuSample] = []
        self.drive: list[DriveSample] = []

    def reset(self) -> None:
        """An empty window: the warm-up's samples fill it."""
        self.samples = []
        self.drive = []

    def push(self, sample: ImuSample) -> None:
        """Called by the simulation for each new IMU sample of the policy's period."""
        self.samples = (self.samples + [sample])[-self.history:]

    def push_drive(self, sample: DriveSample) -> None:
        """Called by the simulation for each new drive sample (the policy's period too)."""
        self.drive = (self.drive + [sample])[-self.history:]

    @property
    def full(self) -> bool:
        """Whether every slot holds a reading, each drive sample of a whole revolution."""
        return (len(self.samples) == self.history and len(self.drive) == self.history
                and all(d.complete for d in self.drive))

    def build(self, drum_rpm: float, commanded_rpm: float, set_point_rpm: float, level: int,
              redistributing: bool, redistributions: int, time_left: float) -> np.ndarray:
        if not self.full:
            raise RuntimeError(
                f"the observation's window holds {len(self.samples)} IMU and "
                f"{len(self.drive)} drive samples ({sum(d.complete for d in self.drive)} of "
                "whole revolutions), not {self.history} of each: the warm-up is too "
                "short to give every slot a real reading")
        vals = sample_values(self.samples, raw_imu=False, window_rms=True)
        for d in self.drive:
            vals += [d.period_mean_nm / TORQUE_SCALE, d.ripple_rms_nm / RIPPLE_SCALE]
        vals += [drum_rpm / RPM_SCALE, commanded_rpm / RPM_SCALE, set_point_rpm / RPM_SCALE,
                 level / (N_LEVELS - 1), float(redistributing),
                 redistributions / MAX_REDISTRIBUTIONS_SCALE, time_left]
        return finish(vals)
