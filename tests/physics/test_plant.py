"""The plant's mechanics of use: reset, determinism, actuator, damper bank, instability,
ground truth."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from washenv.loads import LoadSpec, UnbalanceLump
from washenv.params import ActuatorParams, MachineParams
from washenv.plant import Plant, PlantUnstable
from washenv.plant.damper_drive import DamperBank, StepMotor
from washenv.spin_profiles import SpinProfile

TRAJECTORY_SCRIPT = """
import sys, numpy as np
from washenv.params import MachineParams
from washenv.loads import LoadSpec
from washenv.spin_profiles import SpinProfile
from washenv.plant import Plant
plant = Plant(MachineParams.from_preset(), LoadSpec(), SpinProfile.ramp(duration=10.0))
plant.reset(np.random.default_rng(int(sys.argv[1])))
rows = []
for k in range(10):
    plant.command(k % 12)
    st = plant.advance(0.1)
    cab, tub = plant.body_states()
    rows.append(list(cab.pos) + list(tub.pos) + list(st.suspension.damper_force)
                + list(plant.imu_samples[-1].theta_deg) + list(plant.imu_samples[-1].accel_g))
sys.stdout.write(np.array(rows).tobytes().hex())
"""


def _trajectory(seed: int) -> str:
    out = subprocess.run([sys.executable, "-c", TRAJECTORY_SCRIPT, str(seed)], check=True,
                         capture_output=True, text=True)
    return out.stdout


def test_same_seed_gives_bitwise_same_trajectory_across_processes():
    a, b = _trajectory(3), _trajectory(3)
    assert a == b and len(a) > 1000
    assert _trajectory(4) != a


def test_reset_restores_state_instead_of_rebuilding():
    plant = Plant(MachineParams.from_preset(), LoadSpec(), SpinProfile.ramp(duration=5.0))
    bodies = (plant.ids.cabinet, plant.ids.tub)

    def run(seed: int) -> np.ndarray:
        plant.reset(np.random.default_rng(seed))
        rows = []
        for _ in range(5):
            plant.advance(0.1)
            cab, tub = plant.body_states()
            rows.append(cab.pos + tub.pos + tub.vel)
        return np.array(rows)

    first = run(7)
    run(8)
    again = run(7)
    assert np.array_equal(first, again)
    assert (plant.ids.cabinet, plant.ids.tub) == bodies  # same bodies: nothing rebuilt
    assert plant.t == pytest.approx(0.5)
    plant.close()


def test_actuator_steps_one_level_per_pulse_after_latency():
    motor = StepMotor(ActuatorParams(step_rate_hz=10.0, latency_s=0.3))
    motor.command(0.0, 4)
    assert motor.update(0.29) == (0, 0)
    assert motor.update(0.30) == (1, 1)  # first pulse at once when the latency is over
    assert motor.update(0.45) == (2, 2)
    assert motor.update(0.61) == (4, 4)
    assert motor.pulses == 4
    motor.command(1.0, 2)
    assert motor.update(1.3) == (3, 3) and motor.update(1.41) == (2, 2)


def test_actuator_per_side_and_bad_levels():
    motor = StepMotor(ActuatorParams(step_rate_hz=100.0, latency_s=0.0, per_side=True))
    motor.command(0.0, 3, 1)
    assert motor.update(1.0) == (3, 1)
    shared = StepMotor(ActuatorParams())
    with pytest.raises(ValueError, match="per_side"):
        shared.command(0.0, 3, 1)
    for bad in (12, -1, 2.5, True, "3"):
        with pytest.raises(ValueError, match=r"\[0, 11\]"):
            shared.command(0.0, bad)


def test_damper_force_is_bounded_by_the_level():
    plant = Plant(MachineParams.from_preset(), LoadSpec(), SpinProfile.constant(600, 3.0))
    plant.command(11)
    for _ in range(20):
        st = plant.advance(0.1)
        friction = st.suspension.damper_friction
        if plant.levels == (11, 11):
            assert abs(friction[0]) <= 16.0 + 1e-9 and abs(friction[1]) <= 11.0 + 1e-9
    assert plant.levels == (11, 11)
    assert plant.truth.max_damper_force[0] > 16.0  # sliding at level 0 reached ~120 N
    plant.close()


def test_absurd_stiffness_is_reported_as_unstable():
    # 1e7 N m/rad on a ~1.3 kg m^2 tub: omega dt = 2.8 > 2, beyond explicit stability.
    params = MachineParams.from_preset(
        overrides={"gasket.rotational_stiffness": [1.0e7, 1.0e7, 1.0e7]})
    plant = Plant.__new__(Plant)
    with pytest.raises(PlantUnstable, match="max_body_speed"):
        Plant.__init__(plant, params, LoadSpec(), SpinProfile.constant(900, 5.0))
        plant.advance(5.0)


def test_ground_truth_walks_with_a_big_unbalance_on_slippery_feet():
    load = LoadSpec(laundry_mass=1.0, lumps=(UnbalanceLump(mass=1.5, radius=0.24, axial=1.0),),
                    foot_mu=0.15)
    plant = Plant(MachineParams.from_preset(), load, SpinProfile.constant(900, 4.0))
    plant.advance(4.0)
    s = plant.truth.summary()
    assert s["slip_mm"] > 1.0 and s["max_excursion_mm"] > 3.0
    assert all(n >= 0 for n in plant.truth.foot_normal)
    quiet = Plant(MachineParams.from_preset(), LoadSpec(lumps=(UnbalanceLump(mass=0.1),)),
                  SpinProfile.constant(400, 2.0))
    quiet.advance(2.0)
    assert quiet.truth.summary()["slip_mm"] < 0.05
    assert quiet.truth.summary()["lift_off_s"] == 0.0
    plant.close()
    quiet.close()


def test_lump_outside_the_drum_is_refused():
    with pytest.raises(ValueError, match="lump.radius"):
        Plant(MachineParams.from_preset(), LoadSpec(lumps=(UnbalanceLump(radius=0.3),)),
              SpinProfile.ramp())


def test_the_damper_bank_knows_when_the_dampers_have_no_force() -> None:
    def bank(**overrides: object) -> DamperBank:
        p = MachineParams.from_preset(overrides=overrides)
        return DamperBank(p.damper, p.sim)

    active = bank()
    assert active.applied((0, 11)) == active.commanded((0, 11)) == (120.0, 11.0)
    assert all(isinstance(f, float) for f in active.applied((3, 4)))
    released = bank(**{"damper.mode": "released"})
    assert released.applied((0, 0)) == released.commanded((0, 0)) == (0.0, 0.0)
    # A welded tub exerts no damper force, but its levels still command Table 1's (the
    # paper's walking index reads those).
    locked = bank(**{"sim.suspension_locked": True})
    assert locked.applied((0, 0)) == (0.0, 0.0) and locked.commanded((0, 0)) == (120.0, 112.0)
