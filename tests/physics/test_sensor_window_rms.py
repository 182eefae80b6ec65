"""The IMU's window RMS (washenv.sensors): the AC RMS of each axis over a host period."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from _imu import ACCEL_LSB, D2R, DT, GYRO_LSB, QUIET, G, at_rest, rest_zi, rng, run_blocks
from scipy.signal import freqz, lfilter

from washenv.params import ImuParams
from washenv.sensors import Imu, ImuSample


def _vibration(n_rows: int, f_hz: float, amp_dps: float, amp_g: float
               ) -> tuple[np.ndarray, np.ndarray]:
    """A sinusoid on gyro y (deg/s amplitude) and on accel z, on top of its 1 g."""
    t = np.arange(n_rows) * DT
    s = np.sin(2 * np.pi * f_hz * t + 0.3)
    gyro, sf = at_rest(n_rows)
    gyro[:, 1] = amp_dps * D2R * s
    sf[:, 2] += amp_g * G * s
    return gyro, sf


@pytest.mark.parametrize("f_hz", [5.0, 7.5, 10.0, 12.5, 15.0])
def test_window_rms_of_a_sinusoid_is_its_filtered_amplitude(f_hz: float) -> None:
    # 0.4 s windows hold 2, 3, 4, 5 and 6 whole cycles, so the window's AC RMS of a
    # sinusoid in steady state is exactly A |H(f)| / sqrt(2), up to quantisation.
    imu = Imu(replace(QUIET, sample_period=0.4), DT, rng())
    n = imu.block_length
    amp_dps, amp_g = 200.0, 2.0
    samples = run_blocks(imu, *_vibration(n * 4, f_hz, amp_dps, amp_g))
    b, a = imu.filter_ba
    _, h = freqz(b, a, worN=[f_hz], fs=1.0 / DT)
    gain = abs(h[0]) / math.sqrt(2.0)
    for s in samples[1:]:  # the first window holds the DLPF's start-up transient
        assert s.gyro_rms_dps[1] == pytest.approx(amp_dps * gain, rel=2e-3)
        assert s.accel_rms_g[2] == pytest.approx(amp_g * gain, rel=2e-3)
        # The idle axes read constant codes: no AC at all.
        np.testing.assert_array_equal(s.gyro_rms_dps[[0, 2]], 0.0)
        np.testing.assert_array_equal(s.accel_rms_g[:2], 0.0)
        # The mean still reads rest (whole cycles), so the RMS is what carries the amplitude.
        assert abs(s.rate_dps[1]) < 2 * GYRO_LSB
        assert s.accel_g[2] == pytest.approx(1.0, abs=2 * ACCEL_LSB)


def test_window_rms_at_rest_and_reset_sample() -> None:
    imu = Imu(QUIET, DT, rng())
    s0 = imu.reset(rng(1))
    np.testing.assert_array_equal(s0.gyro_rms_dps, np.zeros(3))
    np.testing.assert_array_equal(s0.accel_rms_g, np.zeros(3))
    for s in run_blocks(imu, *at_rest(900)):
        assert np.all(s.gyro_rms_dps < GYRO_LSB) and np.all(s.accel_rms_g < ACCEL_LSB)
        np.testing.assert_array_equal(np.hstack([s.gyro_rms_dps, s.accel_rms_g]), 0.0)
        with pytest.raises(ValueError):  # read-only like the other fields
            s.accel_rms_g[0] = 1.0
    # Positional construction of the existing fields still works; the RMS defaults to 0.
    z = np.zeros(3)
    s = ImuSample(0.0, z, z, z, z)
    np.testing.assert_array_equal(s.gyro_rms_dps, z)
    np.testing.assert_array_equal(s.accel_rms_g, z)


def test_window_rms_of_the_noise_is_the_filtered_noise() -> None:
    # Accel noise at rest spans several LSB after the DLPF. Its window variance is the
    # input variance times the DLPF's impulse-response energy, less the variance of the
    # window mean it is taken about (~ input variance / n, DC gain 1), plus LSB^2 / 12.
    p = replace(QUIET, accel_noise_density=400e-6)
    imu = Imu(p, DT, rng(21))
    n, k = imu.block_length, 200
    samples = run_blocks(imu, *at_rest(n * k))
    rms = np.array([s.accel_rms_g for s in samples])
    b, a = imu.filter_ba
    energy = float(np.sum(lfilter(b, a, np.r_[1.0, np.zeros(999)]) ** 2))
    std_in = 400e-6 * math.sqrt(1.0 / (2 * DT))
    expected = math.sqrt(std_in**2 * (energy - 1.0 / n) + ACCEL_LSB**2 / 12)
    assert expected > 5 * ACCEL_LSB  # sanity: well above the quantisation
    # 200 windows: ~1 % sampling scatter per axis.
    np.testing.assert_allclose(np.sqrt((rms**2).mean(axis=0)), expected, rtol=0.04)
    np.testing.assert_array_equal(np.array([s.gyro_rms_dps for s in samples]), 0.0)


def test_window_rms_sees_the_quantised_codes() -> None:
    # A 0.2 LSB sinusoid rounds to the same code on every row: the filtered input has an
    # AC RMS of 0.14 LSB, but the codes the host mean is taken from have none.
    imu = Imu(QUIET, DT, rng())
    n = imu.block_length
    t = np.arange(n * 3) * DT
    gyro, sf = at_rest(n * 3)
    gyro[:, 0] = 0.2 * GYRO_LSB * D2R * np.sin(2 * np.pi * 10.0 * t)
    sf[:, 0] = 0.2 * ACCEL_LSB * G * np.sin(2 * np.pi * 10.0 * t)
    for s in run_blocks(imu, gyro, sf):
        np.testing.assert_array_equal(s.gyro_rms_dps, 0.0)
        np.testing.assert_array_equal(s.accel_rms_g, 0.0)
        np.testing.assert_array_equal(s.rate_dps, 0.0)
    # One row per sample: the window is a single code, so its AC RMS is 0 whatever the input.
    one = Imu(replace(ImuParams(), sample_period=DT), DT, rng(5))
    r = rng(6)
    for _ in range(50):
        s = one.process(r.uniform(-20, 20, (1, 3)), r.uniform(-100, 100, (1, 3)))
        np.testing.assert_array_equal(np.hstack([s.gyro_rms_dps, s.accel_rms_g]), 0.0)


def test_window_rms_is_the_std_of_the_same_clipped_codes() -> None:
    # Against an independent reference: one long filter, rounding, clipping, then the
    # per-block std of the codes. Gyro x saturates (3000 deg/s against 2000 full scale).
    imu = Imu(QUIET, DT, rng())
    n, k = imu.block_length, 5
    t = np.arange(n * k) * DT
    gyro = np.stack([3000.0 * np.sin(2 * np.pi * 6.0 * t), 40.0 * np.sin(2 * np.pi * 11.0 * t),
                     5.0 * t], 1) * D2R
    sf = np.stack([3.0 * np.sin(2 * np.pi * 9.0 * t), np.zeros_like(t),
                   0.5 * np.sin(2 * np.pi * 13.0 * t)], 1) * G
    sf[:, 2] += G
    samples = run_blocks(imu, gyro, sf)

    b, a = imu.filter_ba
    x = np.hstack([gyro / D2R, sf / G])
    y, _ = lfilter(b, a, x, axis=0, zi=rest_zi(b, a))
    lsb = np.array([GYRO_LSB] * 3 + [ACCEL_LSB] * 3)
    codes = np.clip(np.rint(y / lsb), -2**15, 2**15 - 1)
    assert np.any(codes[:, 0] == 2**15 - 1) and np.any(codes[:, 0] == -2**15)
    blocks = codes.reshape(k, n, 6)
    ref = np.sqrt(np.maximum(0.0, (blocks**2).mean(axis=1) - blocks.mean(axis=1)**2)) * lsb
    got = np.array([np.hstack([s.gyro_rms_dps, s.accel_rms_g]) for s in samples])
    np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-9)
    assert np.all(got[:, 0] <= 2000.0)


def test_window_rms_determinism() -> None:
    n = 300
    gyro, sf = _vibration(n * 4, 10.0, 50.0, 0.5)

    def rms(seed: int) -> np.ndarray:
        imu = Imu(ImuParams(), DT, rng(seed))
        return np.array([np.hstack([s.gyro_rms_dps, s.accel_rms_g])
                         for s in run_blocks(imu, gyro, sf)])

    a, b, c = rms(42), rms(42), rms(43)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
