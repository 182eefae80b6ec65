"""The drive's torque: read from Bullet's state record in the compiled loop, and the
sensor firmware estimates the unbalance from."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb
import pytest

from washenv.loads import LoadSpec, UnbalanceLump
from washenv.params import MachineParams
from washenv.plant import Plant
from washenv.spin_profiles import SpinProfile

LUMP = UnbalanceLump(mass=0.9, radius=0.21)
PLATEAU = SpinProfile.constant(93.0, 30.0)


@pytest.mark.parametrize("loop", ["compiled", "python"])
def test_the_drive_buffer_holds_the_motor_torque_and_drum_angle(loop, monkeypatch):
    """Every physics row: the torque PyBullet's velocity motor applied and the drum
    angle, as getJointState reports them (the compiled loop reads them from the state
    record, 8 x qdot's offset past q)."""
    plant = Plant(MachineParams(), LoadSpec(lumps=(LUMP,)), SpinProfile.ramp(93, 400, 5.0),
                  step_loop=loop)
    plant.reset(np.random.default_rng(3))
    for _ in range(30):
        plant.advance(0.001)
        angle, _, _, torque = pb.getJointState(plant.ids.tub, plant.ids.drum_joint,
                                               physicsClientId=plant.client)
        assert tuple(plant._drive_buf[plant._buf_i - 1]) == (torque, angle)
    plant.close()


def test_the_ripple_rms_of_one_lump_at_the_plateau_is_m_g_r_over_root_2():
    plant = Plant(MachineParams(), LoadSpec(lumps=(LUMP,)), PLATEAU)
    plant.attach_drive_sensor()
    plant.reset(np.random.default_rng(0))
    plant.advance(3.0)  # past the start's transient
    before = len(plant.drive_samples)
    state = plant.advance(6.0)
    # Fed like the IMU's: the advance's new samples, in order, in its state.
    assert state.drive_samples == plant.drive_samples[before:] and len(state.drive_samples) >= 20
    ripple = np.array([s.ripple_rms_nm for s in plant.drive_samples[-20:]])
    windows = [s.window_s for s in plant.drive_samples[-20:]]
    plant.close()
    expected = LUMP.mass * 9.81 * LUMP.radius / math.sqrt(2)  # 1.311 N m
    assert windows == pytest.approx([60 / 93] * 20, abs=2e-3)  # one revolution each
    assert ripple.mean() == pytest.approx(expected, rel=0.05)
    assert ripple.std() < 0.02 * expected  # whole revolutions: no phase dependence


def test_the_drive_sensor_leaves_the_episode_as_it_was():
    runs = []
    for attach in (False, True):
        plant = Plant(MachineParams(), LoadSpec(lumps=(LUMP,)), SpinProfile.ramp(93, 600, 4))
        if attach:
            plant.attach_drive_sensor()
        plant.reset(np.random.default_rng(5))
        plant.advance(4.0)
        runs.append((plant.truth.summary(), [s.theta_deg.tolist() for s in
                                              plant.imu_samples]))
        plant.close()
    assert runs[0] == runs[1]


def test_the_sensor_quantises_adds_noise_and_is_seeded():
    from washenv.params import DriveSensorParams
    from washenv.sensors import DriveSensor

    rows = np.zeros((100, 2))
    rows[:, 0] = 1.2345
    rows[:, 1] = np.linspace(0, 1, 100)
    quiet = DriveSensor(DriveSensorParams(noise_std_nm=0.0), 40.0, 1e-3, 100)
    s = quiet.push(rows)
    assert s is not None and s.ripple_rms_nm == 0.0
    assert s.period_mean_nm == pytest.approx(round(1.2345 / quiet.lsb) * quiet.lsb)
    samples = []
    for seed in (1, 1, 2):
        noisy = DriveSensor(DriveSensorParams(noise_std_nm=0.2), 40.0, 1e-3, 100)
        noisy.reset(np.random.default_rng(seed))
        samples.append(noisy.push(rows))
    assert samples[0] == samples[1] != samples[2]
    assert samples[0].ripple_rms_nm == pytest.approx(0.2, rel=0.25)
    with pytest.raises(ValueError, match="fit"):
        quiet.push(np.zeros((101, 2)))


def test_a_drum_synchronous_error_adds_to_a_lump_by_the_lumps_angle():
    """The error is fixed on the drum: with a lump's ripple in phase it adds, in
    antiphase it cancels, a quarter turn apart they add in quadrature. That is why the
    ripple alone cannot tell it from unbalance."""
    from washenv.params import DriveSensorParams
    from washenv.sensors import DriveSensor

    n = 1000  # one whole revolution in the host period
    angle = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    lump, error = 1.5, 0.5
    params = DriveSensorParams(noise_std_nm=0.0, adc_bits=24, sync_error_nm=error)

    def ripple(phase: float) -> float:
        sensor = DriveSensor(params, 40.0, 1e-3, n)
        rows = np.column_stack([lump * np.sin(angle + phase), angle])
        sample = sensor.push(rows)
        assert sample is not None
        return sample.ripple_rms_nm

    assert ripple(0.0) == pytest.approx((lump + error) / math.sqrt(2), rel=1e-4)
    assert ripple(math.pi) == pytest.approx((lump - error) / math.sqrt(2), rel=1e-4)
    assert ripple(math.pi / 2) == pytest.approx(math.hypot(lump, error) / math.sqrt(2),
                                                rel=1e-4)
    with pytest.raises(ValueError, match="drive_sensor.sync_error_nm"):
        DriveSensorParams(sync_error_nm=-0.1)
