"""washenv/SpinCycle-v0: registration, spaces, API checks, determinism, errors, metrics."""

from __future__ import annotations

import math
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from _support import SHORT_RAMP as SHORT
from _support import make_short_env as make

from washenv import metrics
from washenv.envs.spin_cycle_v0 import SpinCycleEnv
from washenv.loads import LoadSpec, UnbalanceLump


def test_module_id_form_registers_without_prior_import():
    code = ("import gymnasium as gym, sys; env = gym.make('washenv:washenv/SpinCycle-v0'); "
            "print(env.action_space, 'torch' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True).stdout
    assert "Discrete(12)" in out and out.strip().endswith("False")


def test_import_washenv_imports_neither_torch_nor_pybullet():
    code = "import sys, washenv; print('torch' in sys.modules, 'pybullet' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True).stdout
    assert out.split() == ["False", "False"]


def test_gymnasium_env_checker_passes_without_warnings():
    from gymnasium.utils.env_checker import check_env

    env = SpinCycleEnv(profile=SHORT)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)
    env.close()


def test_sb3_env_checker_passes_without_warnings():
    from stable_baselines3.common.env_checker import check_env

    env = SpinCycleEnv(profile=SHORT, control_period=0.3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, warn=True)
    env.close()


def _rollout(env, seed: int, n: int = 5):
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    out = [obs]
    rewards = []
    for _ in range(n):
        obs, r, term, trunc, _ = env.step(env.action_space.sample())
        out.append(obs)
        rewards.append(r)
        if term or trunc:
            break
    return np.array(out), np.array(rewards)


def test_determinism_rollout():
    """In the style of Gymnasium's test_env_determinism_rollout."""
    env_1, env_2 = make(), make()
    o1, r1 = _rollout(env_1, 42)
    o2, r2 = _rollout(env_2, 42)
    assert np.array_equal(o1, o2) and np.array_equal(r1, r2)
    o3, _ = _rollout(env_1, 43)
    assert not np.array_equal(o1, o3)
    env_1.close()
    env_2.close()


def test_spaces_names_and_info():
    env = make(history=3, raw_imu=True)
    obs, info = env.reset(seed=0)
    names = env.unwrapped.observation_names
    assert len(names) == obs.shape[0] == 3 * 12 + 4
    assert names[-4:] == ["drum_rpm", "level_left", "level_right", "phase"]
    assert "theta_x" in names and "alpha_z[t-2]" in names
    obs, r, term, trunc, info = env.step(5)
    for key in ("level", "drum_rpm", "J", "G", "omega_walk_paper_rpm", "omega_walk_measured_rpm",
                "damper_force_n", "slip_mm", "lift_off_s", "excursion_mm", "reward_terms"):
        assert key in info
    assert obs.dtype == np.float32 and env.observation_space.contains(obs)
    assert info["J"] == pytest.approx(metrics.vibration_j(info["theta_deg"], info["alpha_dps2"]))
    cfg = env.unwrapped.resolved_config()
    assert cfg["params"]["spring"]["stiffness"] == env.unwrapped.params.spring.stiffness
    env.close()


def test_terminated_at_profile_end_with_episode_summary():
    """The profile's end is the end of the task (Gymnasium: a terminal state of the MDP
    is ``terminated``), so SB3 does not bootstrap a value past it."""
    env = make(control_period=0.6)
    env.reset(seed=1)
    steps = 0
    while True:
        _, _, term, trunc, info = env.step(0)
        steps += 1
        if term or trunc:
            break
    assert term and not trunc and steps == 5 and info["termination"] == []
    ep = info["episode_summary"]
    assert ep["n_samples"] == 10
    for k in metrics.SIGNALS:
        assert math.isfinite(ep[f"J_v_{k}"])
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)
    env.close()


def test_walking_machine_terminates():
    load = LoadSpec(laundry_mass=0.5, lumps=(UnbalanceLump(mass=2.5, radius=0.24, axial=1.0),),
                    foot_mu=0.1)
    env = make(load=load, profile={"constant": {"rpm": 900, "duration": 20.0}}, max_walk=0.005,
               terminate_on=["walked", "lift_off", "tub_strike"])
    env.reset(seed=0)
    for _ in range(40):
        _, _, term, trunc, info = env.step(11)
        if term or trunc:
            break
    assert term and set(info["termination"]) & {"walked", "lift_off", "tub_strike"}
    assert "episode_summary" in info
    env.close()


def test_unstable_simulation_is_reported_not_returned_as_numbers():
    # 1e7 N m/rad on the tub's ~1.3 kg m^2: omega dt = 2.8, past explicit stability.
    env = make(overrides={"gasket.rotational_stiffness": [1e7, 1e7, 1e7]})
    obs0, _ = env.reset(seed=0)
    obs, r, term, trunc, info = env.step(0)  # detected within this one control step
    assert term and not trunc and info["unstable"]
    # Blowing up is charged like any early end: the whole episode at the failure cost.
    from washenv.rewards import FAILURE_COST

    steps = env.unwrapped.episode_steps  # this step and every one after it
    assert info["episode_summary"]["charged_steps"] == steps
    assert r == -steps * FAILURE_COST["j_v"]
    assert "max_body_speed" in info["unstable_reason"]
    assert np.all(np.isfinite(obs)) and info["episode_summary"]["unstable"]
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)
    env.close()


def test_bad_input_is_refused_clearly():
    with pytest.raises(TypeError, match="unknown env argument.*allowed"):
        SpinCycleEnv(colour="blue")
    with pytest.raises(ValueError, match="reward"):
        SpinCycleEnv(reward="happiness")
    with pytest.raises(ValueError, match="control_period"):
        SpinCycleEnv(control_period=0.00025)
    with pytest.raises(ValueError, match="render_mode"):
        SpinCycleEnv(render_mode="ascii")
    with pytest.raises(ValueError, match="cabinet.mass"):
        SpinCycleEnv(overrides={"cabinet.mass": -3})
    env = make()
    with pytest.raises(RuntimeError, match="reset"):
        env.unwrapped.step(0)
    env.reset(seed=0)
    for bad in (12, -1, 2.5, np.float32(3), "3", [1, 2]):
        with pytest.raises(ValueError, match="action"):
            env.unwrapped.step(bad)
    env.close()
    side = make(per_side=True)
    assert side.action_space == gym.spaces.MultiDiscrete([12, 12])
    side.reset(seed=0)
    _, _, _, _, info = side.step(np.array([11, 0]))
    with pytest.raises(ValueError, match="action"):
        side.unwrapped.step(np.array([1.0, 2.0]))
    side.close()


def test_paper_style_omega_walk_equals_eq19_by_hand():
    env = make(preset="paper")
    env.reset(seed=0)
    _, _, _, _, info = env.step(0)
    t = info["t"]
    p3 = 0.1 * math.sin(5 * t)
    s, c = math.sin(math.radians(55)), math.cos(math.radians(55))
    a = -(120 + 112) * s - 2 * 250 * p3 * s
    b = -(120 + 112) * c - 2 * 250 * p3 * c
    num = 5 * (67 * 9.81 * 0.2 + 10 * 9.81 * 0.34 + a * 0.34) - b * 0.34
    w = math.sqrt(num / (10 * 0.2 * 0.34 * math.sqrt(26)))
    assert info["level"] == (0, 0)
    assert info["omega_walk_paper_rpm"] == pytest.approx(w * 30 / math.pi, rel=1e-9)
    assert 113 < info["omega_walk_paper_rpm"] < 127  # about 120 rpm at level 0
    env.close()


# ---- wrappers that keep their own episode statistics in info["episode"]

def _last_info(env, action=0):
    env.reset(seed=0)
    while True:
        _, _, term, trunc, info = env.step(action)
        if term or trunc:
            return info


def _assert_both_records(info, steps: int):
    assert set(info["episode"]) >= {"r", "l", "t"} and int(np.asarray(info["episode"]["l"])) \
        == steps
    summary = info["episode_summary"]
    assert summary["n_samples"] == 2 * steps and not summary["unstable"]
    assert "J_v_theta_x" in summary and "headline" in summary


def test_record_episode_statistics_keeps_the_env_summary():
    from gymnasium.wrappers import RecordEpisodeStatistics

    env = RecordEpisodeStatistics(make())
    info = _last_info(env)
    _assert_both_records(info, 5)
    env.close()


def test_vector_record_episode_statistics_keeps_the_env_summary():
    from gymnasium.wrappers.vector import RecordEpisodeStatistics

    vec = RecordEpisodeStatistics(gym.vector.SyncVectorEnv([make, make]))
    vec.reset(seed=[0, 1])
    for _ in range(5):
        _, _, term, trunc, info = vec.step(np.array([0, 11]))
    assert np.all(term | trunc)
    assert np.array_equal(info["_episode"], [True, True])
    assert np.array_equal(info["episode"]["l"], [5, 5])
    assert np.array_equal(info["_episode_summary"], [True, True])
    assert np.array_equal(info["episode_summary"]["n_samples"], [10, 10])
    vec.close()


def test_sb3_monitor_keeps_the_env_summary():
    from stable_baselines3.common.monitor import Monitor

    env = Monitor(make())
    info = _last_info(env, 3)
    _assert_both_records(info, 5)
    assert env.get_episode_lengths() == [5]
    env.close()


# ---- registration and the TimeLimit

def test_both_ids_register_a_time_limit_as_long_as_their_episodes():
    import washenv

    for env_id, steps, period in ((washenv.ENV_ID, 100, 0.6), (washenv.RL_ENV_ID, 600, 0.1)):
        assert gym.spec(env_id).max_episode_steps == steps
        env = gym.make(env_id)
        assert env.spec.max_episode_steps == steps
        assert env.unwrapped.config.control_period == period
        assert env.unwrapped.episode_steps == steps  # the whole 60 s ramp
        env.reset(seed=0)
        env.close()
    assert gym.make(washenv.RL_ENV_ID, history=1).unwrapped.config.history == 1


def test_the_registered_time_limit_shorter_than_the_episode_is_refused_at_reset():
    env = gym.make("washenv/SpinCycle-v0", config="rl")  # 600 steps under a 100-step limit
    with pytest.raises(ValueError, match=r"max_episode_steps = 100 .* 600 control steps"
                                         r".*max_episode_steps=600.*-1"):
        env.reset(seed=0)
    env.close()
    long = {"ramp": {"duration": 90.0}}  # 150 steps at 0.6 s
    with pytest.raises(ValueError, match="max_episode_steps = 100 .* 150"):
        make(profile=long).reset(seed=0)
    for limit in (150, -1):  # long enough, or no TimeLimit at all
        env = make(profile=long, max_episode_steps=limit)
        env.reset(seed=0)
        env.close()
    # a spec carrying a limit, on an env made directly
    env = SpinCycleEnv(profile=long)
    env.spec = gym.spec("washenv/SpinCycle-v0")
    with pytest.raises(ValueError, match="max_episode_steps = 100"):
        env.reset(seed=0)
    env.close()


def test_an_explicit_shorter_time_limit_truncates_the_episode():
    """A TimeLimit asked for explicitly cuts the episode short: truncated, not
    terminated (the task did not end)."""
    env = make(max_episode_steps=3)  # the short ramp has 5 steps at 0.6 s
    env.reset(seed=0)
    flags = []
    for _ in range(3):
        _, _, term, trunc, info = env.step(0)
        flags.append((term, trunc))
    assert flags == [(False, False), (False, False), (False, True)]
    assert "episode_summary" not in info  # the env did not end it: no summary
    env.close()


def test_async_vector_env_and_subproc_vec_env():
    vec = gym.vector.AsyncVectorEnv([lambda: make() for _ in range(2)])
    obs, _ = vec.reset(seed=[0, 1])
    obs, rew, term, trunc, _ = vec.step(np.array([0, 11]))
    assert obs.shape == (2, 16) and np.all(np.isfinite(rew))
    vec.close()
    from stable_baselines3.common.vec_env import SubprocVecEnv

    sb = SubprocVecEnv([lambda: SpinCycleEnv(profile=SHORT) for _ in range(2)])
    sb.seed(0)
    obs = sb.reset()
    obs, rew, done, infos = sb.step(np.array([3, 4]))
    assert obs.shape == (2, 16) and len(infos) == 2
    sb.close()


def test_reset_option_fixes_the_load_and_rewards_are_selectable():
    env = make(reward={"j_v": 1.0, "walk": 2.0})
    load = LoadSpec(lumps=(UnbalanceLump(mass=0.9),), name="heavy")
    env.reset(seed=0, options={"load": load})
    _, r, _, _, info = env.step(0)
    terms = info["reward_terms"]
    assert r == pytest.approx(terms["j_v"] + 2 * terms["walk"])
    assert info["load"] == "heavy"
    env.close()


def test_rl_config_sets_a_fast_loop():
    env = make(config="rl")
    cfg = env.unwrapped.config
    assert (cfg.control_period, cfg.imu_period, cfg.history) == (0.1, 0.1, 3)
    env.reset(seed=0)
    _, _, _, _, info = env.step(0)
    assert info["t"] == pytest.approx(0.1)
    env.close()
    assert make(config="rl", history=1).unwrapped.config.history == 1  # kwargs win
    with pytest.raises(ValueError, match="known configs"):
        make(config="fastest")


def test_g_is_over_one_sampling_period_even_with_history_one():
    env = make(history=1)
    env.reset(seed=0)
    for _ in range(2):
        _, _, _, _, info = env.step(0)
    samples = env.unwrapped.plant.imu_samples
    j = [metrics.vibration_j(s.theta_deg, s.alpha_dps2) for s in samples[-2:]]
    assert info["G"] == pytest.approx((j[1] - j[0]) / 0.3)
    assert env.observation_space.shape == (10,)
    env.close()


def test_j_v_paper_reward_averages_to_the_episode_j_v_sum():
    """The reward term's episode mean is minus eq. 23 summed over the six signals."""
    env = make(reward="j_v_paper", profile={"ramp": {"duration": 3.0}})
    env.reset(seed=3)
    rewards = []
    while True:
        _, r, term, trunc, info = env.step(4)
        rewards.append(r)
        if term or trunc:
            break
    ep = info["episode_summary"]
    j_v_sum = sum(v for k, v in ep.items() if k.startswith("J_v_"))
    assert len(rewards) == 5 and j_v_sum > 0
    assert np.mean(rewards) == pytest.approx(-j_v_sum, rel=1e-9)
    env.close()
