"""Physics validation of the plant: each test compares a simulation with an analysis.

The tolerances are the ones the project promises; the measured errors are printed with
``pytest -s`` and quoted in docs/plant.md (Validation).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from washenv.loads import LoadSpec, UnbalanceLump
from washenv.params import MachineParams
from washenv.plant import Plant
from washenv.plant.analysis.displace import displace_tub
from washenv.plant.analysis.energy import mechanical_energy
from washenv.plant.analysis.quasistatic import (
    FourFootMachine,
    tip_over_omega,
    translational_slip_omega,
)
from washenv.plant.linear import plant_modes, tub_coordinates
from washenv.spin_profiles import SpinProfile

RPM = 30.0 / math.pi
SLIP_THRESHOLD = 2e-4  # m of sliding at any foot: onset detected


def _heavy_lump(axial: float) -> LoadSpec:
    return LoadSpec(laundry_mass=0.0,
                    lumps=(UnbalanceLump(mass=1.5, radius=0.24, axial=axial, angle_deg=0.0),))


def _ramp_until(plant: Plant, done) -> float:
    while plant.t < plant.profile.duration:
        plant.advance(0.01)
        if done(plant.truth):
            return plant.profile.rpm_at(plant.t)
    raise AssertionError("the event did not happen during the ramp")


def _locked(mu: float, load: LoadSpec, rpm0: float, rpm1: float, duration: float) -> Plant:
    params = MachineParams.from_preset(
        overrides={"sim.suspension_locked": True, "cabinet.foot_mu": mu})
    return Plant(params, load, SpinProfile(((0.0, rpm0), (duration, rpm1))))


@pytest.mark.slow
def test_slip_onset_translational_matches_quasi_static_formula():
    plant = _locked(0.3, _heavy_lump(0.0), 150.0, 400.0, 25.0)
    sim_rpm = _ramp_until(plant, lambda tr: max(tr.foot_slip) > SLIP_THRESHOLD)
    ref_rpm = translational_slip_omega(0.3, plant.total_mass, 1.5, 0.24) * RPM
    err = sim_rpm / ref_rpm - 1
    print(f"translational slip onset: sim {sim_rpm:.1f} rpm, formula {ref_rpm:.1f} rpm, "
          f"error {100 * err:+.2f} %")
    assert abs(err) < 0.05
    plant.close()


@pytest.mark.slow
def test_slip_onset_off_centre_matches_four_foot_model():
    plant = _locked(0.3, _heavy_lump(1.0), 150.0, 400.0, 25.0)
    sim_rpm = _ramp_until(plant, lambda tr: max(tr.foot_slip) > SLIP_THRESHOLD)
    p = plant.params
    axis_height = plant.body_states()[1].pos[2]
    machine = FourFootMachine(p.cabinet.foot_half_spacing_x, p.cabinet.foot_half_spacing_y, 0.3,
                              plant.total_mass, (0.0, 0.0, p.cabinet.com_height))
    lump_x = p.drum.length / 2
    ref_rpm = machine.slip_omega(1.5, 0.24, lump_x, 0.0, axis_height, n_angles=72) * RPM
    centred = translational_slip_omega(0.3, plant.total_mass, 1.5, 0.24) * RPM
    err = sim_rpm / ref_rpm - 1
    print(f"off-centre slip onset: sim {sim_rpm:.1f} rpm, four-foot model {ref_rpm:.1f} rpm, "
          f"error {100 * err:+.2f} % (centred formula would say {centred:.1f})")
    assert abs(err) < 0.05
    # The yaw moment of a front lump must make the machine walk earlier than a centred one.
    assert ref_rpm < centred * 0.97
    plant.close()


@pytest.mark.slow
def test_first_lift_off_matches_tip_over_formula():
    plant = _locked(2.0, _heavy_lump(0.0), 150.0, 450.0, 30.0)
    sim_rpm = _ramp_until(plant, lambda tr: tr.lift_off_time > 0.0)
    axis_height = plant.body_states()[1].pos[2]
    ref_rpm = tip_over_omega(plant.total_mass, 1.5, 0.24, axis_height,
                             plant.params.cabinet.foot_half_spacing_y) * RPM
    err = sim_rpm / ref_rpm - 1
    print(f"first lift-off: sim {sim_rpm:.1f} rpm, tip-over formula {ref_rpm:.1f} rpm, "
          f"error {100 * err:+.2f} %")
    assert abs(err) < 0.08
    assert max(plant.truth.foot_slip) < SLIP_THRESHOLD  # it tipped, it did not walk
    plant.close()


def _free_plant(**extra) -> Plant:
    overrides = {"sim.cabinet_fixed": True, "damper.mode": "released", **extra}
    return Plant(MachineParams.from_preset(overrides=overrides), LoadSpec(),
                 SpinProfile.constant(0.0, 20.0))


def _zero_crossing_frequency(t: np.ndarray, x: np.ndarray) -> float:
    x = x - x.mean()
    s = np.signbit(x)
    idx = np.nonzero(s[1:] != s[:-1])[0]
    # Linear interpolation of each crossing time.
    tc = t[idx] - x[idx] * (t[idx + 1] - t[idx]) / (x[idx + 1] - x[idx])
    return (len(tc) - 1) / (2 * (tc[-1] - tc[0]))


@pytest.mark.slow
def test_free_vibration_frequencies_match_linear_model():
    plant = _free_plant()
    modes = plant_modes(plant)
    f_lin = modes.frequencies_hz
    print("linear model modes (Hz):",
          ", ".join(f"{f:.3f} ({modes.dominant_dof(j)})" for j, f in enumerate(f_lin)))
    assert np.all((f_lin >= 3.0) & (f_lin <= 8.0))
    cab0, tub0 = plant.body_states()
    errors = []
    for j in range(6):
        plant.reset(np.random.default_rng(0))
        phi = modes.shapes[:, j]
        scale = 1e-3 / max(np.max(np.abs(phi[:3])), 0.3 * np.max(np.abs(phi[3:])))
        displace_tub(plant, phi * scale)
        ts, eta = [], []
        for _ in range(2000):  # 2 s at 1 ms
            plant.advance(plant.dt)
            _, tub = plant.body_states()
            q = tub_coordinates(tub0.pos, tub0.mat, tub.pos, tub.mat)
            ts.append(plant.t)
            eta.append(phi @ (modes.mass @ q))
        f_sim = _zero_crossing_frequency(np.array(ts), np.array(eta))
        errors.append(f_sim / f_lin[j] - 1)
        print(f"mode {j} ({modes.dominant_dof(j)}): sim {f_sim:.3f} Hz, linear {f_lin[j]:.3f} Hz, "
              f"error {100 * errors[-1]:+.2f} %")
    assert max(abs(e) for e in errors) < 0.03
    plant.close()


def _energy_deviation(dt: float) -> tuple[float, float, float]:
    plant = _free_plant(**{"gasket.translational_damping": 0.0,
                           "gasket.rotational_damping": 0.0, "sim.dt": dt})
    f_max = float(plant_modes(plant).frequencies_hz.max())
    e_rest = mechanical_energy(plant)
    displace_tub(plant, [0.004, -0.006, 0.005, 0.01, -0.008, 0.012])
    e0 = mechanical_energy(plant)
    swing = e0 - e_rest
    energies = []
    for _ in range(1000):  # 10 s
        plant.advance(0.01)
        energies.append(mechanical_energy(plant))
    plant.close()
    dev = float(np.max(np.abs(np.array(energies) - e0))) / swing
    drift = abs(float(np.mean(energies[-100:]) - np.mean(energies[:100]))) / swing
    return dev, drift, f_max


@pytest.mark.slow
def test_energy_is_conserved_without_dampers_and_friction():
    """PyBullet's semi-implicit Euler is symplectic: the energy error stays bounded, of
    order omega_max dt, without secular drift, and shrinks in proportion to dt."""
    dt = MachineParams().sim.dt
    dev, drift, f_max = _energy_deviation(dt)
    dev_fine, drift_fine, _ = _energy_deviation(dt / 4)
    bound = 2 * math.pi * f_max * dt
    print(f"energy over 10 s: max deviation {100 * dev:.3f} % (bound omega_max dt = "
          f"{100 * bound:.2f} %), drift {100 * drift:.3f} %; at dt/4: {100 * dev_fine:.3f} %, "
          f"drift {100 * drift_fine:.3f} %")
    assert dev < bound
    assert drift < 0.002 and drift_fine < 0.002
    assert dev_fine < dev / 3  # first order in dt


def _steady_amplitudes(params: MachineParams, load: LoadSpec, rpm: float,
                       settle: float = 4.0, window: float = 2.0) -> tuple[float, float]:
    """Amplitude at the drum frequency of the tub's radial offset and the IMU accel."""
    plant = Plant(params, load, SpinProfile.constant(rpm, settle + window))
    plant.advance(settle)
    n = int(round(window / plant.dt))
    t = np.empty(n)
    off = np.empty((n, 2))
    acc = np.empty((n, 3))
    for i in range(n):
        plant.advance(plant.dt)
        t[i] = plant.t
        off[i] = plant.last_output.tub_offset[1:]
        acc[i] = plant._accel_buf[(plant._buf_i - 1) % len(plant._accel_buf)]
    w = rpm / RPM
    basis = np.stack([np.cos(w * t), np.sin(w * t), np.ones(n)], axis=1)

    def amp(x: np.ndarray) -> float:
        c, *_ = np.linalg.lstsq(basis, x, rcond=None)
        return float(np.hypot(c[0], c[1]))

    tub_amp = 0.5 * (amp(off[:, 0]) + amp(off[:, 1]))
    imu_amp = float(np.linalg.norm([amp(acc[:, k]) for k in range(3)]))
    plant.close()
    return tub_amp, imu_amp


@pytest.mark.slow
def test_steady_900rpm_tub_amplitude_is_mass_ratio_limit():
    params = MachineParams.from_preset(overrides={"damper.mode": "released"})
    load = LoadSpec(laundry_mass=4.0, lumps=(UnbalanceLump(mass=0.8, radius=0.22),))
    tub_amp, _ = _steady_amplitudes(params, load, 900.0)
    m_susp = params.suspended_mass(load.laundry_mass)
    limit = 0.8 * 0.22 / (m_susp + 0.8)
    err = tub_amp / limit - 1
    print(f"900 rpm tub amplitude: sim {1e3 * tub_amp:.3f} mm, mass-ratio limit "
          f"{1e3 * limit:.3f} mm, error {100 * err:+.2f} %")
    assert abs(err) < 0.05


@pytest.mark.slow
def test_default_timestep_agrees_with_quarter_timestep_at_900rpm():
    load = LoadSpec()
    base = MachineParams.from_preset()
    fine = MachineParams.from_preset(overrides={"sim.dt": base.sim.dt / 4})
    tub_a, imu_a = _steady_amplitudes(base, load, 900.0, settle=3.0, window=1.0)
    tub_b, imu_b = _steady_amplitudes(fine, load, 900.0, settle=3.0, window=1.0)
    e_tub, e_imu = tub_a / tub_b - 1, imu_a / imu_b - 1
    print(f"dt {base.sim.dt} vs dt/4 at 900 rpm: tub {1e3 * tub_a:.4f} vs {1e3 * tub_b:.4f} mm "
          f"({100 * e_tub:+.2f} %), IMU {imu_a:.4f} vs {imu_b:.4f} m/s^2 ({100 * e_imu:+.2f} %)")
    assert abs(e_tub) < 0.02
    assert abs(e_imu) < 0.02
