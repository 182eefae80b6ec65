"""Shared by the IMU tests: the physics step, the sensor's LSBs, a noiseless IMU, inputs
at rest, and the DLPF's state at rest."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from scipy.signal import lfilter_zi

from washenv.params import ImuParams
from washenv.sensors import Imu, ImuSample

DT = 1e-3
G = 9.81
D2R = math.pi / 180.0
GYRO_LSB = 2000.0 / 2**15
ACCEL_LSB = 16.0 / 2**15

QUIET = replace(ImuParams(), gyro_noise_density=0.0, accel_noise_density=0.0,
                gyro_bias_std_dps=0.0, accel_bias_std_g=0.0)


def rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(seed)


def at_rest(n: int) -> tuple[np.ndarray, np.ndarray]:
    sf = np.zeros((n, 3))
    sf[:, 2] = G
    return np.zeros((n, 3)), sf


def run_blocks(imu: Imu, gyro: np.ndarray, sf: np.ndarray) -> list[ImuSample]:
    n = imu.block_length
    assert gyro.shape[0] % n == 0
    return [imu.process(gyro[i:i + n], sf[i:i + n]) for i in range(0, gyro.shape[0], n)]


def rest_zi(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    rest = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    return lfilter_zi(b, a)[:, None] * rest[None, :]
