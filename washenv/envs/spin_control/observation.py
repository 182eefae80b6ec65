"""SpinControl's observation: what a washer's firmware has, never the load.

Per IMU sample (the last ``history``, oldest first): theta and alpha as in SpinCycle, and
the window RMS of each gyro and accelerometer axis. Per drive sample (the last
``history``): the torque's mean over the host period and its ripple RMS over the last
drum revolution (:mod:`washenv.sensors.drive`). Then the measured drum speed, the speed
commanded, the damper level, whether a redistribution is running, how many were done,
and the fraction of the time budget left. Physical value = observation x scale.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from washenv.envs.spin_cycle.signals import OBS_CLIP, finish, sample_names, sample_values
from washenv.params import N_LEVELS
from washenv.sensors import DriveSample, ImuSample

TORQUE_SCALE = 10.0  # N m: the drive's mean torque
RIPPLE_SCALE = 2.0  # N m: 1.3 N m RMS is 0.9 kg at 0.21 m
RPM_SCALE = 1000.0
MAX_REDISTRIBUTIONS_SCALE = 3.0


def observation_names(history: int) -> list[str]:
    names = sample_names(history, raw_imu=False, window_rms=True)
    for k in range(history):
        lag = history - 1 - k
        names += [f"{s}[t-{lag}]" if lag else s for s in ("torque_mean", "torque_ripple_rms")]
    return names + ["drum_rpm", "target_rpm", "level", "redistributing", "redistributions",
                    "time_left"]


class SpinObservation:
    """The last samples of both sensors and the observation built from them."""

    def __init__(self, history: int) -> None:
        self.history = history
        self.names = observation_names(history)
        self.space = spaces.Box(-OBS_CLIP, OBS_CLIP, (len(self.names),), np.float32)
        self.samples: list[ImuSample] = []
        self.drive: list[DriveSample] = []

    def reset(self, first: ImuSample) -> None:
        self.samples = [first] * self.history
        rest = DriveSample(0.0, 0.0, 0.0, 0.0, 0.0)
        self.drive = [rest] * self.history

    def push(self, sample: ImuSample) -> None:
        """Called by the simulation for each new IMU sample of the policy's period."""
        self.samples = (self.samples + [sample])[-self.history:]

    def push_drive(self, samples: list[DriveSample]) -> None:
        self.drive = (self.drive + samples)[-self.history:]

    def build(self, drum_rpm: float, target_rpm: float, level: int, redistributing: bool,
              redistributions: int, time_left: float) -> np.ndarray:
        vals = sample_values(self.samples, raw_imu=False, window_rms=True)
        for d in self.drive:
            vals += [d.period_mean_nm / TORQUE_SCALE, d.ripple_rms_nm / RIPPLE_SCALE]
        vals += [drum_rpm / RPM_SCALE, target_rpm / RPM_SCALE, level / (N_LEVELS - 1),
                 float(redistributing), redistributions / MAX_REDISTRIBUTIONS_SCALE,
                 time_left]
        return finish(vals)
