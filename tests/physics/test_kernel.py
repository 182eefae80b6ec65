"""The compiled per-step kernel: agrees with its interpreted source and obeys mechanics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from washenv.loads import LoadSpec
from washenv.params import MachineParams
from washenv.plant import Plant, kernel
from washenv.plant.kinematics import BodyState, cross
from washenv.plant.suspension import Suspension
from washenv.spin_profiles import SpinProfile


@pytest.fixture(scope="module")
def plant() -> Plant:
    return Plant(MachineParams.from_preset(), LoadSpec(), SpinProfile.constant(400.0, 1.0))


@pytest.fixture(scope="module")
def susp(plant: Plant) -> Suspension:
    return plant.suspension


@pytest.fixture(scope="module")
def rest(plant: Plant) -> tuple[BodyState, BodyState]:
    return plant.body_states()


def _random_state(rng: np.random.Generator, around: BodyState) -> BodyState:
    """A pose near ``around`` (a few mm, a few degrees) with random velocities."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    angle = rng.uniform(0.0, 0.05)
    s = math.sin(angle / 2)
    x, y, z, w = around.quat
    a, b, c, d = axis[0] * s, axis[1] * s, axis[2] * s, math.cos(angle / 2)
    quat = (d * x + a * w + b * z - c * y, d * y - a * z + b * w + c * x,
            d * z + a * y - b * x + c * w, d * w - a * x - b * y - c * z)
    pos = tuple(np.asarray(around.pos) + rng.normal(scale=0.01, size=3))
    return BodyState(pos, quat, tuple(rng.normal(scale=0.1, size=3)),  # type: ignore[arg-type]
                     tuple(rng.normal(scale=0.5, size=3)))


@pytest.mark.parametrize("seed", range(5))
def test_compiled_kernel_matches_interpreted(seed: int, susp, rest) -> None:
    rng = np.random.default_rng(seed)
    cab, tub = (_random_state(rng, body) for body in rest)
    args = (susp.constants, cab.pos, cab.quat, cab.vel, cab.omega, tub.pos, tub.quat, tub.vel,
            tub.omega, 80.0, 120.0)
    compiled, interpreted = kernel.new_output(), kernel.new_output()
    args = (*args, kernel.new_bump_state())
    kernel.suspension_kernel(*args, compiled)
    kernel.suspension_kernel.py_func(*args, interpreted)
    np.testing.assert_allclose(compiled, interpreted, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_suspension_wrench_is_internal(seed: int, susp, rest) -> None:
    """Action equals reaction: the suspension exerts no net force or moment on the pair."""
    rng = np.random.default_rng(seed)
    cab, tub = (_random_state(rng, body) for body in rest)
    out = susp.compute(cab, tub, 100.0, 60.0)
    net_force = np.add(out.tub_force, out.cab_force)
    # Moments about the world origin: each body's torque about its COM plus r x F.
    net_moment = (np.add(out.tub_torque, cross(tub.pos, out.tub_force))
                  + np.add(out.cab_torque, cross(cab.pos, out.cab_force)))
    scale = max(abs(v) for v in out.tub_force)
    assert scale > 10.0  # the state is loaded, so the check is not vacuous
    np.testing.assert_allclose(net_force, 0.0, atol=1e-9 * scale)
    np.testing.assert_allclose(net_moment, 0.0, atol=1e-9 * scale)


def test_rotation_vector_of_a_known_tilt(susp, rest) -> None:
    """The gasket's rotation vector is the tub's tilt relative to the cabinet."""
    zero = (0.0, 0.0, 0.0)
    cab_rest, tub_rest = rest
    level = (0.0, 0.0, 0.0, 1.0)
    cab = BodyState(cab_rest.pos, level, zero, zero)
    a = 0.03
    tub = BodyState(tub_rest.pos, (0.0, math.sin(a / 2), 0.0, math.cos(a / 2)), zero, zero)
    out = susp.compute(cab, tub, 0.0, 0.0)
    np.testing.assert_allclose(out.tub_rotation, (0.0, a, 0.0), atol=1e-12)


def test_damper_friction_saturates_at_the_level_force(susp, rest) -> None:
    cab_rest, tub_rest = rest
    zero = (0.0, 0.0, 0.0)
    cab = BodyState(cab_rest.pos, cab_rest.quat, zero, zero)
    fast = BodyState(tub_rest.pos, tub_rest.quat, (0.0, 0.0, 1.0), zero)
    out = susp.compute(cab, fast, 150.0, 90.0)
    # 1 m/s is 50 v0: tanh is 1 to double precision, and the sign opposes the motion.
    assert out.damper_friction[0] == pytest.approx(-150.0 * math.copysign(1, out.damper_angle[0]))
    assert abs(out.damper_friction[1]) == pytest.approx(90.0)
