"""Ground-truth metrics against hand computations, and the whole-profile protocol."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from _support import make_env

import washenv  # noqa: F401  (registers the env)
from washenv.evaluation.stats.summary import charge_catastrophes
from washenv.loads import LoadSpec, UnbalanceLump, load_set
from washenv.params import MachineParams
from washenv.plant import Plant, kernel
from washenv.plant.kinematics import BodyState
from washenv.plant.truth import GroundTruth
from washenv.spin_profiles import SpinProfile

DT = 1e-3
N = 1000  # one second: five whole periods at 5 Hz
W = 680.0  # static weight (N)
OMEGA = 2 * math.pi * 5.0
REST = BodyState((0.0, 0.0, 0.4), (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


def _geometry() -> np.ndarray:
    g = np.zeros(kernel.N_GEOMETRY)
    g[kernel.IMU_LOCAL:kernel.IMU_LOCAL + 3] = (0.27, 0.0, 0.4)
    feet = [(sx * 0.24, sy * 0.26, -0.4) for sx in (1, -1) for sy in (1, -1)]
    g[kernel.FEET_LOCAL:kernel.FEET_LOCAL + 12] = np.ravel(feet)
    g[kernel.STATIC_WEIGHT] = W
    return g


def _run(step_inputs) -> GroundTruth:
    """Feed the post-step kernel N synthetic steps: step_inputs(i, t) gives
    (cq, cv, cw, contact, forces)."""
    truth = GroundTruth(REST)
    geometry = _geometry()
    gyro, accel = np.zeros((N, 3)), np.zeros((N, 3))
    for i in range(N):
        t = (i + 1) * DT
        cq, cv, cw, contact, forces = step_inputs(i, t)
        kernel.post_step_kernel(geometry, REST.pos, cq, cv, cw, (0.0, 0.0, 0.0), contact,
                                forces, truth.acc, gyro, accel, i, DT, 9.81)
    return truth


def test_translational_metrics_match_hand_computations() -> None:
    amp_v, amp_f, amp_h, amp_e, peak = 0.02, 150.0, 90.0, 0.01, 800.0

    def inputs(i: int, t: float):
        cv = (0.0, amp_v * math.sin(OMEGA * t), 0.0)
        unloaded_rear_right = 500 <= i < 600  # 0.1 s of lift-off
        normals = [W / 4] * 3 + [0.0 if unloaded_rear_right else W / 4]
        contact = (*normals, amp_h * math.cos(OMEGA * t), 0.0, W + amp_f * math.sin(OMEGA * t))
        forces = np.zeros(kernel.N_OUTPUTS)
        forces[kernel.TUB_OFFSET + 1] = amp_e * math.sin(OMEGA * t)
        # Two strikes of 10 steps each, a triangle peaking at `peak`.
        for start in (200, 700):
            if start <= i < start + 10:
                forces[kernel.BUMP_FORCE] = peak * (1 - abs(i - start - 5) / 5)
                forces[kernel.BUMP_NEW] = 1.0 if i == start else 0.0
                forces[kernel.BUMP_PENETRATION] = 1e-3 * forces[kernel.BUMP_FORCE] / peak
        return REST.quat, cv, (0.0, 0.0, 0.0), contact, forces

    s = _run(inputs).summary()
    root2 = math.sqrt(2)
    assert s["floor_force_v_rms_n"] == pytest.approx(amp_f / root2, rel=1e-3)
    assert s["floor_force_h_rms_n"] == pytest.approx(amp_h / root2, rel=1e-3)
    assert s["floor_force_rms_n"] == pytest.approx(math.hypot(amp_f, amp_h) / root2, rel=1e-3)
    assert s["floor_force_v_peak_n"] == pytest.approx(amp_f, rel=1e-3)
    assert s["floor_force_h_peak_n"] == pytest.approx(amp_h, rel=1e-6)
    # d/dt of amp_v sin(wt) is amp_v w cos(wt); a backward difference loses (w dt)^2 / 24.
    assert s["imu_acc_rms_ms2"] == pytest.approx(amp_v * OMEGA / root2, rel=2e-3)
    assert s["imu_rate_rms_dps"] == 0.0
    assert s["max_excursion_mm"] == pytest.approx(1e3 * amp_e, rel=1e-3)
    assert s["rms_excursion_mm"] == pytest.approx(1e3 * amp_e / root2, rel=1e-3)
    assert s["strikes"] == 2
    assert s["strike_peak_force_n"] == pytest.approx(peak)
    assert s["strike_impulse_ns"] == pytest.approx(2 * peak * 5 * DT)  # two triangles
    assert s["max_penetration_mm"] == pytest.approx(1.0)
    # Each foot slides |v| while loaded: 4 s of |sin| average 2/pi, less the unloaded
    # foot's 0.1 s (half a period's worth of |sin| at 5 Hz: 2/pi of it too).
    path = amp_v * 2 / math.pi
    assert s["slip_mm"] == pytest.approx(1e3 * (4 * path - 0.1 * path) / 4, rel=2e-3)
    assert s["lift_off_s"] == pytest.approx(0.1)


def test_rotational_metrics_match_hand_computations() -> None:
    tilt = math.radians(10.0)
    rate = math.radians(4.0)
    quat = (math.sin(tilt / 2), 0.0, 0.0, math.cos(tilt / 2))

    def inputs(i: int, t: float):
        contact = (W / 4,) * 4 + (0.0, 0.0, W)
        return (quat, (0.0, 0.0, 0.0), (0.0, 0.0, rate), contact, np.zeros(kernel.N_OUTPUTS))

    truth = _run(inputs)
    s = truth.summary()
    assert s["imu_rate_rms_dps"] == pytest.approx(4.0, rel=1e-9)
    assert s["max_tilt_deg"] == pytest.approx(10.0, rel=1e-9)
    assert s["floor_force_rms_n"] == 0.0
    assert s["strikes"] == 0


def test_locked_machine_floor_force_is_the_unbalance_force() -> None:
    # A rigid machine with one lump m at radius r spinning at w: the vertical dynamic
    # floor force is m r w^2 sin(w t), RMS m r w^2 / sqrt(2) over whole revolutions.
    rpm, m, r = 250.0, 0.5, 0.22
    params = MachineParams.from_preset("realistic", {"sim.suspension_locked": True,
                                                     "cabinet.foot_mu": 2.0})
    load = LoadSpec(lumps=(UnbalanceLump(m, r),))
    plant = Plant(params, load, SpinProfile.constant(rpm, 8.0))
    try:
        plant.reset(np.random.default_rng(0))
        plant.advance(2.0)  # past the start transient
        a0 = plant.truth.acc.copy()
        plant.advance(4.8)  # 20 whole revolutions
        a1 = plant.truth.acc
        n = a1[kernel.STEPS] - a0[kernel.STEPS]
        v_rms = math.sqrt((a1[kernel.SUM_FLOOR_V2] - a0[kernel.SUM_FLOOR_V2]) / n)
        w = rpm * math.pi / 30
        assert v_rms == pytest.approx(m * r * w * w / math.sqrt(2), rel=0.03)
    finally:
        plant.close()


# --------------------------------------------------------------------------- protocol

HEAVY = next(ld for ld in load_set("test").loads if ld.name == "heavy-1.4kg")


def _episode(level: int, **kw):
    env = make_env(**kw)
    env.reset(seed=0, options={"load": HEAVY})
    ret, steps = 0.0, 0
    while True:
        _, r, term, trunc, info = env.step(level)
        ret, steps = ret + r, steps + 1
        if term or trunc:
            env.close()
            return ret, steps, term, info


def test_episodes_run_the_whole_profile_through_strikes_by_default() -> None:
    ret, steps, term, info = _episode(11)
    assert term and steps == 100 and info["termination"] == []  # the profile's end
    assert info["episode_summary"]["strikes"] > 0  # it struck, and went on
    assert info["episode_summary"]["max_penetration_mm"] < 5.0


@pytest.mark.parametrize("reward", ["j_v", "headline"])
def test_striking_early_never_beats_the_stiffest_level(reward: str) -> None:
    soft, soft_steps, soft_term, soft_info = _episode(11, reward=reward,
                                                      terminate_on=["tub_strike"])
    stiff, stiff_steps, _, _ = _episode(0, reward=reward, terminate_on=["tub_strike"])
    assert soft_term and soft_steps < stiff_steps
    assert soft_info["episode_summary"]["charged_steps"] == 100 - soft_steps
    assert soft < stiff


@pytest.mark.parametrize("bad", [["walk"], "tub_strike", [3], ["tub_strike", "x"]])
def test_unknown_termination_names_raise(bad) -> None:
    with pytest.raises(ValueError, match="terminate_on"):
        gym.make("washenv/SpinCycle-v0", terminate_on=bad)


def test_a_catastrophe_is_charged_the_worst_headline_on_its_load() -> None:
    def row(policy, load, headline, termination=""):
        return {"policy": policy, "load": load, "seed": 0, "headline": headline,
                "termination": termination, "unstable": False}

    rows = [row("a", "L1", 2.0), row("b", "L1", 5.0), row("c", "L1", 0.5, "tipped"),
            row("c", "L2", 1.0)]
    charged = {(r["policy"], r["load"]): r["headline"] for r in charge_catastrophes(rows)}
    assert charged[("c", "L1")] == 5.0
    assert charged[("a", "L1")] == 2.0 and charged[("c", "L2")] == 1.0
