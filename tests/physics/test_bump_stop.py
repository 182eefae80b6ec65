"""The tub-cabinet bump stop: action = reaction, restitution, static law, energy."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb
import pytest

from washenv.loads import LoadSpec, UnbalanceLump
from washenv.params import MachineParams
from washenv.plant import Plant, kernel
from washenv.plant.analysis.displace import displace_tub
from washenv.plant.analysis.energy import mechanical_energy
from washenv.plant.kinematics import BodyState
from washenv.spin_profiles import SpinProfile

# A free tub: no gravity, no springs worth the name, no gasket, dampers released, the
# cabinet welded to the world and a negligible lump, so that only the bump stop acts.
FREE_TUB = {"sim.gravity": 0.0, "sim.cabinet_fixed": True, "damper.mode": "released",
            "damper.element_stiffness": 0.0, "spring.stiffness": 1.0,
            "gasket.translational_stiffness": [0.0, 0.0, 0.0],
            "gasket.rotational_stiffness": [0.0, 0.0, 0.0],
            "gasket.translational_damping": 0.0, "gasket.rotational_damping": 0.0}
TINY_LUMP = LoadSpec(lumps=(UnbalanceLump(mass=0.01, radius=0.01),))
CLEARANCE = MachineParams().tub.clearance


def _free_plant(extra: dict | None = None) -> Plant:
    params = MachineParams.from_preset("realistic", {**FREE_TUB, **(extra or {})})
    plant = Plant(params, TINY_LUMP, SpinProfile.constant(0.0, 5.0))
    plant.reset(np.random.default_rng(0))
    return plant


def _launch(plant: Plant, speed: float, offset: float = CLEARANCE - 0.002) -> None:
    """Put the tub ``offset`` to the left of its design position, moving left."""
    displace_tub(plant, (0.0, offset, 0.0, 0.0, 0.0, 0.0), velocity=(0.0, speed, 0.0))


def _tub_velocity_y(plant: Plant) -> float:
    return plant.body_states()[1].vel[1]


@pytest.mark.parametrize("speed", [0.3, 0.8])
def test_a_strike_rebounds_with_the_documented_restitution(speed: float) -> None:
    plant = _free_plant()
    try:
        _launch(plant, speed)
        v_in = _tub_velocity_y(plant)
        strikes_before = plant.truth.strikes
        for _ in range(400):  # until the tub has left the stop again
            plant.advance(plant.dt)
            if plant.truth.strikes > strikes_before and plant.last_output.bump_force == 0.0:
                break
        v_out = _tub_velocity_y(plant)
        e = plant.params.tub.bump_restitution
        assert plant.truth.strikes == 1
        assert -v_out / v_in == pytest.approx(e, rel=0.10)
        assert plant.truth.summary()["max_penetration_mm"] > 0.0
        impulse = plant.truth.strike_impulse
        mass = plant.suspended_mass
        # The impulse is the momentum change of the whole suspended unit.
        assert impulse == pytest.approx(mass * (v_in - v_out), rel=0.05)
    finally:
        plant.close()


def test_static_penetration_matches_the_force_law() -> None:
    # Built weightless, then given gravity: the springs carry nothing, so the tub sinks
    # onto the stop and rests there under its own weight.
    plant = _free_plant({"gasket.translational_damping": 300.0,
                         "gasket.rotational_damping": 30.0})
    try:
        g = 9.81
        pb.setGravity(0, 0, -g, physicsClientId=plant.client)
        plant.command(0)
        plant.advance(3.0)
        out = plant.last_output
        tub = plant.params.tub
        weight = plant.suspended_mass * g
        depth = (weight / tub.bump_stiffness) ** (1.0 / tub.bump_exponent)
        assert out.bump_force == pytest.approx(weight, rel=0.01)
        assert out.bump_penetration == pytest.approx(depth, rel=0.02)
        assert plant.truth.strikes >= 1  # it fell 25 mm onto the stop and bounced
    finally:
        plant.close()


@pytest.mark.parametrize("restitution", [0.5, 1.0])
def test_a_strike_creates_no_energy(restitution: float) -> None:
    plant = _free_plant({"tub.bump_restitution": restitution})
    try:
        _launch(plant, 0.6)
        before = mechanical_energy(plant)
        for _ in range(300):
            plant.advance(plant.dt)
        after = mechanical_energy(plant)
        assert plant.truth.strikes >= 1
        if restitution == 1.0:
            assert after == pytest.approx(before, rel=0.02)
        else:  # the normal kinetic energy falls to about e^2 of itself
            assert after <= before * (restitution ** 2) * 1.25
    finally:
        plant.close()


@pytest.mark.parametrize("seed", range(4))
def test_the_bump_force_is_action_and_reaction(seed: int) -> None:
    plant = Plant(MachineParams.from_preset(), LoadSpec(), SpinProfile.constant(400.0, 1.0))
    try:
        cab, tub = plant.body_states()
        rng = np.random.default_rng(seed)
        direction = rng.normal(size=2)
        direction /= np.linalg.norm(direction)
        off = (CLEARANCE + 0.004) * direction
        pos = (tub.pos[0], tub.pos[1] + off[0], tub.pos[2] + off[1])
        vel = (float(rng.normal(scale=0.3)), *(0.3 * direction))  # moving into the stop
        moved = BodyState(pos, tub.quat, vel, tub.omega)  # type: ignore[arg-type]
        c = plant.suspension.constants
        with_bump = kernel.new_output()
        kernel.suspension_kernel(c, cab.pos, cab.quat, cab.vel, cab.omega, moved.pos,
                                 moved.quat, moved.vel, moved.omega, 0.0, 0.0,
                                 kernel.new_bump_state(), with_bump)
        assert with_bump[kernel.BUMP_FORCE] > 0.0
        assert with_bump[kernel.BUMP_NEW] == 1.0
        radial = math.hypot(*with_bump[kernel.TUB_OFFSET + 1:kernel.TUB_OFFSET + 3])
        assert with_bump[kernel.BUMP_PENETRATION] == pytest.approx(radial - CLEARANCE,
                                                                   rel=1e-12)
        assert with_bump[kernel.BUMP_PENETRATION] == pytest.approx(0.004, abs=1e-4)
        f_tub = with_bump[kernel.TUB_FORCE:kernel.TUB_FORCE + 3]
        f_cab = with_bump[kernel.CAB_FORCE:kernel.CAB_FORCE + 3]
        np.testing.assert_allclose(f_tub + f_cab, 0.0, atol=1e-8)
        moment = (with_bump[kernel.TUB_TORQUE:kernel.TUB_TORQUE + 3]
                  + with_bump[kernel.CAB_TORQUE:kernel.CAB_TORQUE + 3]
                  + np.cross(moved.pos, f_tub) + np.cross(cab.pos, f_cab))
        np.testing.assert_allclose(moment, 0.0, atol=1e-7)
        # The bump force points back to the design position and never pulls.
        bump_only = f_tub - _without_bump(plant, cab, moved)
        assert np.dot(bump_only[1:], off) < 0.0
    finally:
        plant.close()


def _without_bump(plant: Plant, cab: BodyState, tub: BodyState) -> np.ndarray:
    c = plant.suspension.constants.copy()
    c[kernel.BUMP_K] = 0.0
    out = kernel.new_output()
    kernel.suspension_kernel(c, cab.pos, cab.quat, cab.vel, cab.omega, tub.pos, tub.quat,
                             tub.vel, tub.omega, 0.0, 0.0, kernel.new_bump_state(), out)
    return out[kernel.TUB_FORCE:kernel.TUB_FORCE + 3]


@pytest.mark.parametrize(("key", "value"), [
    ("tub.bump_stiffness", 0.0), ("tub.bump_exponent", 3.0), ("tub.bump_restitution", 0.0),
    ("tub.bump_restitution", 1.5), ("tub.bump_min_approach_speed", -1.0)])
def test_bump_parameters_are_range_checked(key: str, value: float) -> None:
    with pytest.raises(ValueError, match=key):
        MachineParams.from_preset("realistic", {key: value})


def test_the_stop_damping_follows_flores() -> None:
    params = MachineParams.from_preset("realistic", {"tub.bump_restitution": 0.4})
    plant = Plant(params, LoadSpec(), SpinProfile.constant(0.0, 1.0))
    try:
        assert plant.suspension.constants[kernel.BUMP_DAMPING] == pytest.approx(
            8 * 0.6 / (5 * 0.4))
        assert math.isclose(plant.suspension.constants[kernel.BUMP_CLEARANCE], CLEARANCE)
    finally:
        plant.close()
