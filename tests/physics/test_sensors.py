"""Tests of the block-based MPU-6050-like IMU (washenv.sensors)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from _imu import ACCEL_LSB, D2R, DT, GYRO_LSB, QUIET, G, at_rest, rest_zi, rng, run_blocks
from scipy.signal import butter, freqz, lfilter

from washenv.params import ImuParams
from washenv.sensors import Imu


def test_block_length_and_time() -> None:
    assert Imu(ImuParams(), DT, rng()).block_length == 300
    assert Imu(ImuParams(), 2e-3, rng()).block_length == 150
    one = Imu(replace(ImuParams(), sample_period=DT), DT, rng())
    assert one.block_length == 1
    imu = Imu(QUIET, DT, rng())
    g, f = at_rest(900)
    samples = run_blocks(imu, g, f)
    assert [s.t for s in samples] == pytest.approx([0.3, 0.6, 0.9], abs=1e-12)
    with pytest.raises(ValueError, match="sample_period"):
        Imu(ImuParams(sample_period=1e-3), 2e-3, rng())
    with pytest.raises(ValueError, match="dlpf_hz"):
        Imu(ImuParams(dlpf_hz=500.0), DT, rng())  # at the physics Nyquist frequency


def test_reset_sample_is_rest_and_filter_starts_at_rest() -> None:
    imu = Imu(QUIET, DT, rng())
    s0 = imu.reset(rng(1))
    assert s0.t == 0.0
    for a in (s0.theta_deg, s0.alpha_dps2, s0.rate_dps):
        np.testing.assert_array_equal(a, np.zeros(3))
    np.testing.assert_array_equal(s0.accel_g, [0.0, 0.0, 1.0])
    # No 0 -> 1 g start-up step in the first block: the DLPF starts in its rest state.
    s1 = imu.process(*at_rest(300))
    np.testing.assert_array_equal(s1.accel_g, [0.0, 0.0, 1.0])
    np.testing.assert_array_equal(s1.rate_dps, np.zeros(3))
    with pytest.raises(ValueError):  # samples are read-only
        s1.rate_dps[0] = 1.0


def test_constant_rate_reads_and_integrates() -> None:
    imu = Imu(QUIET, DT, rng())
    T = imu.period
    true = np.array([10.0, -10.0, 3.0])
    k = 6
    gyro = np.tile(true * D2R, (300 * k, 1))
    _, sf = at_rest(300 * k)
    samples = run_blocks(imu, gyro, sf)
    # The first block holds the DLPF's step response (group delay ~5 ms of 300 ms).
    assert np.all(np.abs(samples[0].rate_dps - true) < 0.05 * np.abs(true))
    np.testing.assert_allclose(samples[0].alpha_dps2, samples[0].rate_dps / T)
    theta_prev = np.zeros(3)
    for i, s in enumerate(samples):
        np.testing.assert_allclose(s.theta_deg - theta_prev, s.rate_dps * T, atol=1e-12)
        theta_prev = s.theta_deg
        if i >= 1:
            assert np.all(np.abs(s.rate_dps - true) <= GYRO_LSB)
            np.testing.assert_allclose(s.theta_deg - samples[i - 1].theta_deg, true * T,
                                       atol=GYRO_LSB * T)
        if i >= 2:
            np.testing.assert_array_equal(s.alpha_dps2, np.zeros(3))
    np.testing.assert_allclose(samples[-1].theta_deg, true * k * T, atol=0.1)
    np.testing.assert_array_equal(samples[-1].accel_g, [0.0, 0.0, 1.0])


def test_alpha_is_backward_difference_of_rate() -> None:
    imu = Imu(ImuParams(), DT, rng(3))
    t = np.arange(3000) * DT
    gyro = np.stack([np.sin(2 * np.pi * 0.4 * t), 0.5 * t, np.zeros_like(t)], axis=1)
    _, sf = at_rest(3000)
    samples = run_blocks(imu, gyro, sf)
    rates = np.array([s.rate_dps for s in samples])
    alphas = np.array([s.alpha_dps2 for s in samples])
    prev = np.vstack([np.zeros(3), rates[:-1]])
    np.testing.assert_allclose(alphas, (rates - prev) / 0.3, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_saturation(sign: float) -> None:
    imu = Imu(QUIET, DT, rng())
    gyro = np.full((600, 3), sign * 3000.0 * D2R)
    sf = np.full((600, 3), sign * 20.0 * G)
    s = run_blocks(imu, gyro, sf)[-1]
    np.testing.assert_allclose(s.rate_dps, sign * 2000.0, atol=GYRO_LSB)
    np.testing.assert_allclose(s.accel_g, sign * 16.0, atol=ACCEL_LSB)
    assert np.all(np.abs(s.rate_dps) <= 2000.0)
    assert np.all(np.abs(s.accel_g) <= 16.0)


def test_quantization_on_single_row_blocks() -> None:
    p = replace(ImuParams(), sample_period=DT)  # one row per sample: no averaging
    imu = Imu(p, DT, rng(5))
    r = rng(6)
    for _ in range(200):
        s = imu.process(r.uniform(-20, 20, (1, 3)), r.uniform(-100, 100, (1, 3)))
        codes_g = s.rate_dps / GYRO_LSB
        codes_a = s.accel_g / ACCEL_LSB
        np.testing.assert_allclose(codes_g, np.rint(codes_g), atol=1e-9)
        np.testing.assert_allclose(codes_a, np.rint(codes_a), atol=1e-9)


def _sine_gain(f_hz: float, amp_dps: float, duration: float) -> float:
    """Measured amplitude ratio of the gyro x channel for a sinusoidal true rate."""
    p = replace(QUIET, sample_period=DT)
    imu = Imu(p, DT, rng())
    n = round(duration / DT)
    t = np.arange(n) * DT
    w = amp_dps * D2R * np.sin(2 * np.pi * f_hz * t)
    out = np.empty(n)
    rest = np.array([[0.0, 0.0, G]])
    for i in range(n):
        out[i] = imu.process(np.array([[w[i], 0.0, 0.0]]), rest).rate_dps[0]
    # Least squares fit of the steady state (after 0.5 s) over whole periods.
    keep = t >= 0.5
    basis = np.stack([np.sin(2 * np.pi * f_hz * t[keep]), np.cos(2 * np.pi * f_hz * t[keep])], 1)
    coef, *_ = np.linalg.lstsq(basis, out[keep], rcond=None)
    return float(np.hypot(*coef)) / amp_dps


def _butterworth2_gain(f_hz: float, fc_hz: float, fs_hz: float) -> float:
    # Bilinear-transform Butterworth, prewarped:
    # |H| = 1 / sqrt(1 + (tan(pi f / fs) / tan(pi fc / fs))^4)
    ratio = math.tan(math.pi * f_hz / fs_hz) / math.tan(math.pi * fc_hz / fs_hz)
    return 1.0 / math.sqrt(1.0 + ratio**4)


def test_dlpf_attenuates_200hz_and_passes_2hz() -> None:
    fc = ImuParams().dlpf_hz
    g200 = _sine_gain(200.0, 500.0, 1.0)
    expected = _butterworth2_gain(200.0, fc, 1.0 / DT)
    assert 0.02 < expected < 0.05  # sanity of the formula itself
    assert g200 == pytest.approx(expected, rel=0.03)
    b, a = butter(2, fc, fs=1.0 / DT)
    _, h = freqz(b, a, worN=[200.0], fs=1.0 / DT)
    assert g200 == pytest.approx(abs(h[0]), rel=0.03)
    g2 = _sine_gain(2.0, 100.0, 1.5)
    assert g2 > 0.98
    assert g2 < 1.01


@pytest.mark.parametrize("pattern", ["every_row", "half_block"])
def test_decimation_is_the_block_mean(pattern: str) -> None:
    imu = Imu(QUIET, DT, rng())
    hi, lo = 100.0, -20.0
    n = imu.block_length
    if pattern == "every_row":
        block = np.where(np.arange(n) % 2 == 0, hi, lo)
    else:  # slow enough to pass the DLPF: only the host mean can average it
        block = np.where(np.arange(n) < n // 2, hi, lo)
    rate = np.tile(block, 4)
    gyro = np.zeros((4 * n, 3))
    gyro[:, 0] = rate * D2R
    _, sf = at_rest(4 * n)
    samples = run_blocks(imu, gyro, sf)
    for s in samples[1:]:  # periodic steady state: DC gain 1, so the mean is kept
        assert s.rate_dps[0] == pytest.approx((hi + lo) / 2, abs=2 * GYRO_LSB)


def test_filter_state_continuity_against_one_long_filter() -> None:
    imu = Imu(QUIET, DT, rng())
    n, k = imu.block_length, 5
    r = rng(11)
    # A smooth random record (well inside the ranges).
    t = np.arange(n * k) * DT
    gyro = np.stack([np.sin(2 * np.pi * f * t + ph) for f, ph in
                     zip(r.uniform(0.5, 30, 3), r.uniform(0, 6, 3), strict=True)], 1) * 3.0
    sf = np.stack([np.sin(2 * np.pi * f * t) for f in r.uniform(1, 20, 3)], 1) * 5.0
    sf[:, 2] += G
    samples = run_blocks(imu, gyro, sf)

    b, a = butter(2, ImuParams().dlpf_hz, fs=1.0 / DT)
    x = np.hstack([gyro / D2R, sf / G])
    y, _ = lfilter(b, a, x, axis=0, zi=rest_zi(b, a))
    lsb = np.array([GYRO_LSB] * 3 + [ACCEL_LSB] * 3)
    codes = np.clip(np.rint(y / lsb), -2**15, 2**15 - 1)
    ref = codes.reshape(k, n, 6).mean(axis=1) * lsb
    got = np.array([np.hstack([s.rate_dps, s.accel_g]) for s in samples])
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9)

    # The same record read at half the period: pairs of samples average to one sample.
    half = Imu(replace(QUIET, sample_period=0.15), DT, rng())
    hs = run_blocks(half, gyro, sf)
    h_rate = np.array([s.rate_dps for s in hs]).reshape(k, 2, 3).mean(axis=1)
    np.testing.assert_allclose(h_rate, [s.rate_dps for s in samples], atol=1e-9)
    np.testing.assert_allclose(hs[-1].theta_deg, samples[-1].theta_deg, atol=1e-9)
    assert hs[-1].t == pytest.approx(samples[-1].t)


def _record(imu: Imu, blocks: int = 4) -> np.ndarray:
    n = imu.block_length
    t = np.arange(n * blocks) * DT
    gyro = np.stack([np.sin(3 * t), np.cos(2 * t), 0.1 * t], 1)
    _, sf = at_rest(n * blocks)
    return np.array([np.hstack([s.theta_deg, s.alpha_dps2, s.rate_dps, s.accel_g])
                     for s in run_blocks(imu, gyro, sf)])


def test_determinism_and_no_global_rng() -> None:
    np.random.seed(123)
    a = Imu(ImuParams(), DT, rng(42))
    b = Imu(ImuParams(), DT, rng(42))
    c = Imu(ImuParams(), DT, rng(43))
    ra, rb, rc = _record(a), _record(b), _record(c)
    np.testing.assert_array_equal(ra, rb)
    assert not np.array_equal(ra, rc)
    np.testing.assert_array_equal(a.gyro_bias_dps, b.gyro_bias_dps)
    assert np.all(a.gyro_bias_dps != c.gyro_bias_dps)
    assert np.all(a.accel_bias_g != c.accel_bias_g)
    # A seeded reset replays the episode (biases and noise) bit for bit.
    a.reset(rng(7))
    first = _record(a)
    a.reset(rng(7))
    np.testing.assert_array_equal(_record(a), first)
    after = np.random.random()
    np.random.seed(123)
    assert after == np.random.random()  # the global RNG was not touched


def test_gyro_bias_drifts_theta_linearly() -> None:
    p = replace(QUIET, gyro_bias_std_dps=5.0, accel_bias_std_g=0.2)
    imu = Imu(p, DT, rng(9))
    bias = imu.gyro_bias_dps
    assert np.all(np.abs(bias) > 0.1)  # this seed draws a visible bias on each axis
    T, k = imu.period, 20
    samples = run_blocks(imu, *at_rest(300 * k))
    for i, s in enumerate(samples, start=1):
        assert np.all(np.abs(s.rate_dps - bias) <= GYRO_LSB / 2 + 1e-12)
        np.testing.assert_allclose(s.theta_deg, bias * i * T, atol=i * T * GYRO_LSB / 2 + 1e-9)
    np.testing.assert_allclose(samples[-1].accel_g, np.array([0, 0, 1.0]) + imu.accel_bias_g,
                               atol=ACCEL_LSB / 2 + 1e-12)


def test_noise_of_the_host_mean_is_the_density_over_the_host_band() -> None:
    # White noise at density d over the physics Nyquist band, low-passed (DC gain 1) and
    # averaged over n rows, leaves d * sqrt(1 / (2 T)) on the host sample. Accel channels:
    # their pre-averaging noise spans several LSB, so quantisation is dithered away.
    p = replace(QUIET, accel_noise_density=400e-6)
    imu = Imu(p, DT, rng(21))
    samples = run_blocks(imu, *at_rest(300 * 400))
    acc = np.array([s.accel_g for s in samples])
    expected = 400e-6 * math.sqrt(1.0 / (2 * imu.period))
    np.testing.assert_allclose(acc.std(axis=0), expected, rtol=0.15)
    np.testing.assert_allclose(acc.mean(axis=0), [0, 0, 1.0], atol=4 * expected / 20)


def test_bad_input_raises_naming_the_argument() -> None:
    imu = Imu(ImuParams(), DT, rng())
    g, f = at_rest(300)
    with pytest.raises(ValueError, match="gyro_rad_s"):
        imu.process(np.zeros((300, 2)), f)
    with pytest.raises(ValueError, match="gyro_rad_s"):
        imu.process(np.zeros(3), f)
    with pytest.raises(ValueError, match="gyro_rad_s"):
        imu.process(np.zeros((0, 3)), np.zeros((0, 3)))
    with pytest.raises(ValueError, match="specific_force"):
        imu.process(g, f[:299])
    bad = g.copy()
    bad[17, 1] = np.nan
    with pytest.raises(ValueError, match="gyro_rad_s"):
        imu.process(bad, f)
    bad = f.copy()
    bad[3, 0] = np.inf
    with pytest.raises(ValueError, match="specific_force"):
        imu.process(g, bad)
    bad = g.copy()
    bad[-1, 2] = -np.inf  # the last row too: the check must see the whole block
    with pytest.raises(ValueError, match="gyro_rad_s"):
        imu.process(bad, f)
    with pytest.raises(ValueError, match="overflow"), np.errstate(over="ignore"):
        imu.process(np.full((300, 3), 1e306), f)
    # A rejected block leaves the state alone: the next good block reads rest.
    s = imu.process(g, f)
    assert s.t == pytest.approx(0.3)
    assert np.all(np.isfinite(s.theta_deg)) and np.all(np.abs(s.accel_g[:2]) < 0.1)
    with pytest.raises(ValueError, match="rng"):
        imu.reset(np.random.RandomState(0))  # type: ignore[arg-type]
