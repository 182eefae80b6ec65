"""SpinCycle's observation: the last IMU samples' signals (washenv.envs.core.signals),
then the drum speed, both damper levels and the profile's phase."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from washenv.envs.core.signals import OBS_CLIP, finish, sample_names, sample_values
from washenv.envs.spin_cycle.cycle_config import SpinCycleConfig
from washenv.params import N_LEVELS
from washenv.plant import Plant
from washenv.sensors import DriveSample, ImuSample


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

    def push_drive(self, sample: DriveSample) -> None:
        """Nothing: SpinCycle's observation has no drive part, so a torque sensor attached
        to its plant (Plant.attach_drive_sensor) is read but not observed."""

    def build(self, plant: Plant) -> np.ndarray:
        vals = sample_values(self.samples[-self._history:], self._raw_imu, self._window_rms)
        lvl = plant.levels
        vals += [plant.drum_rpm() / 1000.0, lvl[0] / (N_LEVELS - 1), lvl[1] / (N_LEVELS - 1),
                 self._profile.phase(plant.t)]
        return finish(vals)
