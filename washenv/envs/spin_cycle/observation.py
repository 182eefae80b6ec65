"""SpinCycle's observation: its layout and names, the scales, and the window of IMU
samples it is built from.

Physical value = observation * scale; values are clipped to +-OBS_CLIP.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from washenv.envs.spin_cycle.config import SpinCycleConfig
from washenv.params import N_LEVELS
from washenv.plant import Plant
from washenv.sensors import ImuSample

# Measured on the default machine's 60 s ramp at level 0: mean |theta| 0.02-0.8 deg
# (gyro-bias drift dominates), mean |alpha| 0.03-0.15 deg/s^2, peaks about 4x the means;
# these scales put them at O(0.1-1).
SIGNAL_SCALES: dict[str, float] = {
    "theta_x": 2.0, "theta_y": 2.0, "theta_z": 2.0,
    "alpha_x": 0.5, "alpha_y": 0.5, "alpha_z": 0.5,
}
RATE_SCALE = 5.0  # deg/s
ACCEL_SCALE = 0.05  # g, after removing 1 g on z
# Window RMS of the AC part per host period. Measured at level 0 over the default ramp:
# gyro 0.05-2 deg/s, accelerometer 0.002-0.1 g; these scales put them at O(0.1-1).
RATE_RMS_SCALE = 1.0  # deg/s
ACCEL_RMS_SCALE = 0.02  # g
OBS_CLIP = 10.0


def sample_names(history: int, raw_imu: bool, window_rms: bool) -> list[str]:
    """The names of the IMU part: each kept sample's signals, ``[t-k]`` marking the
    older ones."""
    names = []
    per_sample = list(SIGNAL_SCALES)
    if raw_imu:
        per_sample += ["rate_x", "rate_y", "rate_z", "accel_x", "accel_y", "accel_z"]
    if window_rms:
        per_sample += [f"{s}_rms_{a}" for s in ("gyro", "accel") for a in "xyz"]
    for k in range(history):
        lag = history - 1 - k
        names += [f"{s}[t-{lag}]" if lag else s for s in per_sample]
    return names


def sample_values(samples: list[ImuSample], raw_imu: bool, window_rms: bool) -> list[float]:
    """The IMU part of an observation, scaled, oldest sample first."""
    vals: list[float] = []
    for smp in samples:
        vals += [v / SIGNAL_SCALES["theta_x"] for v in smp.theta_deg]
        vals += [v / SIGNAL_SCALES["alpha_x"] for v in smp.alpha_dps2]
        if raw_imu:
            vals += [v / RATE_SCALE for v in smp.rate_dps]
            a = smp.accel_g
            vals += [a[0] / ACCEL_SCALE, a[1] / ACCEL_SCALE, (a[2] - 1.0) / ACCEL_SCALE]
        if window_rms:
            vals += [v / RATE_RMS_SCALE for v in smp.gyro_rms_dps]
            vals += [v / ACCEL_RMS_SCALE for v in smp.accel_rms_g]
    return vals


def finish(vals: list[float]) -> np.ndarray:
    """The observation array: float32, clipped to +-OBS_CLIP, never NaN."""
    obs = np.clip(np.asarray(vals, dtype=np.float32), -OBS_CLIP, OBS_CLIP)
    return np.nan_to_num(obs, nan=0.0, posinf=OBS_CLIP, neginf=-OBS_CLIP)


def observation_names(config: SpinCycleConfig) -> list[str]:
    """One name per observation entry: each kept sample's signals (``[t-k]`` marks the
    older ones), then the drum speed, both levels and the profile's phase."""
    names = sample_names(config.history, config.raw_imu, config.window_rms)
    return names + ["drum_rpm", "level_left", "level_right", "phase"]


class Observation:
    """The last IMU samples (oldest first) and the observation built from them."""

    def __init__(self, config: SpinCycleConfig) -> None:
        self.names = observation_names(config)
        self.space = spaces.Box(-OBS_CLIP, OBS_CLIP, (len(self.names),), np.float32)
        self._history = config.history
        self._raw_imu = config.raw_imu
        self._window_rms = config.window_rms
        self._profile = config.profile
        # G needs the last two samples even when the observation shows only one.
        self._kept = max(config.history, 2)
        self.samples: list[ImuSample] = []

    def reset(self, first: ImuSample) -> None:
        """Start a window from the reset's sample: every kept slot holds it."""
        self.samples = [first] * self._kept

    def push(self, sample: ImuSample) -> None:
        self.samples = (self.samples + [sample])[-self._kept:]

    def build(self, plant: Plant) -> np.ndarray:
        vals = sample_values(self.samples[-self._history:], self._raw_imu, self._window_rms)
        lvl = plant.levels
        vals += [plant.drum_rpm() / 1000.0, lvl[0] / (N_LEVELS - 1), lvl[1] / (N_LEVELS - 1),
                 self._profile.phase(plant.t)]
        return finish(vals)
