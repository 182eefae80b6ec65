"""Residual PPO (washenv_agents.ppo.residual): offsets from a base schedule's level, the same map
in training and in the exported policy."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from _support import TINY_PPO, make_env

pytest.importorskip("stable_baselines3")

from washenv.policy import PolicyContext  # noqa: E402
from washenv_agents.damper_schedules import ScheduleLevel  # noqa: E402
from washenv_agents.ppo import FORMAT, FORMAT_RESIDUAL, load_ppo_policy  # noqa: E402
from washenv_agents.ppo.residual import ResidualMap, ResidualSpec, residual_actions  # noqa: E402
from washenv_agents.training.run import train  # noqa: E402
from washenv_agents.training.train_config import TrainConfig  # noqa: E402

BASE = "schedule:4@250,11"
RAMP = {"ramp": {"start_rpm": 200, "end_rpm": 400, "duration": 6.0}}  # crosses 250 rpm


@pytest.mark.parametrize("data, field", [
    ({"base": "fixed:3", "span": 2}, "residual.base"),
    ({"base": "schedule:tuned", "span": 2}, "residual.base"),
    ({"base": "schedule:4@250", "span": 2}, "residual.base = 'schedule:4@250': schedule"),
    ({"base": BASE, "span": 0}, "residual.span"),
    ({"base": BASE, "span": 12}, "residual.span"),
    ({"base": BASE, "span": True}, "residual.span"),
    ({"base": BASE}, "residual: keys"),
    ({"base": BASE, "span": 2, "scale": 1}, "residual: keys"),
    ({"base": BASE, "span": 2, "zero_logit": -1.0}, "residual.zero_logit"),
    ({"base": BASE, "span": 2, "zero_logit": 21}, "residual.zero_logit"),
    ({"base": BASE, "span": 2, "zero_logit": "high"}, "residual.zero_logit"),
    ("schedule:0@300,11", "residual = "),
])
def test_a_bad_residual_is_refused_naming_the_field(data, field):
    with pytest.raises(ValueError, match=field):
        ResidualSpec.from_mapping(data)
    with pytest.raises(ValueError, match=field):
        TrainConfig(name="x", residual=data)


def test_a_residual_with_per_side_dampers_is_refused():
    with pytest.raises(ValueError, match="residual with env.per_side"):
        TrainConfig(name="x", env={"per_side": True}, residual={"base": BASE, "span": 2})


def test_the_zero_offset_is_the_base_schedule_bit_for_bit():
    spec = ResidualSpec(BASE, 3)
    wrapped = residual_actions(make_env(config="rl", profile=RAMP), spec)
    plain = make_env(config="rl", profile=RAMP)
    schedule = ScheduleLevel.from_spec(BASE)
    a, _ = wrapped.reset(seed=5)
    b, _ = plain.reset(seed=5)
    schedule.reset(None, PolicyContext.from_env(plain))
    levels, done = [], False
    while not done:
        np.testing.assert_array_equal(a, b)
        levels.append(int(schedule.act(b, {})))
        a, ra, term, trunc, _ = wrapped.step(spec.span)  # offset 0
        b, rb, term_b, trunc_b, _ = plain.step(levels[-1])
        assert ra == rb and (term, trunc) == (term_b, trunc_b)
        done = term or trunc
    assert {4, 11} <= set(levels)  # the base switched inside the episode
    with pytest.raises(ValueError, match=r"residual action 7: must be an integer in \[0, 6\]"):
        wrapped.reset(seed=5)
        wrapped.step(7)
    wrapped.close()
    plain.close()


def test_offsets_move_the_level_and_clip_at_the_table_ends():
    env = make_env(config="rl", profile=RAMP)
    context = PolicyContext.from_env(env)
    rpm = context.index("drum_rpm")
    mapping = ResidualMap(ResidualSpec(BASE, 3))

    def levels(speed: float) -> list[int]:
        out = []
        for action in range(7):
            mapping.reset(context)  # no speed history: no latency lead
            obs = np.zeros(len(context.observation_names), dtype=np.float32)
            obs[rpm] = speed / 1000.0
            out.append(mapping.env_action(obs, np.int64(action)))
        return out

    assert levels(220.0) == [1, 2, 3, 4, 5, 6, 7]
    assert levels(300.0) == [8, 9, 10, 11, 11, 11, 11]
    env.close()


def test_a_residual_run_exports_a_policy_that_acts_as_in_training(tmp_path: Path):
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from washenv_agents.training.train_envs import make_env_fn

    tiny = TrainConfig.from_yaml(TINY_PPO)
    config = TrainConfig(**{**tiny.__dict__, "residual": {"base": BASE, "span": 2}})
    out = tmp_path / "seed0"
    assert train(config, 0, out, progress=False)["finished"]
    meta = json.loads((out / "final" / "model.json").read_text())
    assert meta["residual"] == {"base": BASE, "span": 2}
    assert meta["action_space"] == {"type": "Discrete", "n": 5}
    policy = load_ppo_policy(out / "final", trust_model=False, name="ppo:final")
    model = PPO.load(str(out / "checkpoint.zip"), device="cpu")
    venv = VecNormalize.load(str(out / "checkpoint_vecnormalize.pkl"),
                             DummyVecEnv([make_env_fn(config.env, 0, 0, config.residual_spec)]))
    env = make_env(**config.env)
    obs, _ = env.reset(seed=1)
    context = PolicyContext.from_env(env)
    policy.reset(1, context)
    mapping = ResidualMap(config.residual_spec)
    mapping.reset(context)
    got, expected, done = [], [], False
    while not done:
        offset, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
        expected.append(mapping.env_action(obs, offset))
        got.append(policy.act(obs, {}))
        obs, _, term, trunc, _ = env.step(got[-1])
        done = term or trunc
    assert got == expected and all(0 <= lv <= 11 for lv in got)
    venv.close()
    env.close()
    # A model.json whose action space does not fit its span is refused, naming both.
    assert meta["format"] == FORMAT_RESIDUAL
    bad = tmp_path / "bad"
    shutil.copytree(out / "final", bad)

    def refused(changes: dict, match: str) -> None:
        (bad / "model.json").write_text(json.dumps({**meta, **changes}))
        with pytest.raises(ValueError, match=match):
            load_ppo_policy(bad, trust_model=False, name="ppo:bad")

    refused({"residual": {"base": BASE, "span": 3}},
            r"residual.span = 3 needs action_space Discrete\(7\)")
    # A reader of format /1 would take the offsets for levels: /1 with a residual, or /2
    # without one, is refused.
    refused({"format": FORMAT}, "a residual export is 'washenv-ppo-weights/2'")
    refused({"residual": None}, "a residual export is 'washenv-ppo-weights/2'")
    # Stripped of its residual, the model's 5 offsets are not the env's 12 levels: it
    # loads as format /1 and is refused when an episode starts.
    (bad / "model.json").write_text(json.dumps({**meta, "format": FORMAT, "residual": None}))
    stripped = load_ppo_policy(bad, trust_model=False, name="ppo:bad")
    with pytest.raises(ValueError, match=r"picks among \[5\] actions, the env's levels are "
                                         r"\[12\]"):
        stripped.reset(0, context)
    # So is the run's SB3 archive, which does not record the residual.
    archive = load_ppo_policy(out / "checkpoint.zip", trust_model=True, name="ppo:zip")
    with pytest.raises(ValueError, match="loads from its export"):
        archive.reset(0, context)
    # A resumed run keeps its base: another base is refused before anything is written.
    other = TrainConfig(**{**config.__dict__, "residual": {"base": "schedule:2@300,11",
                                                           "span": 2}})
    before = (out / "run.json").read_bytes()
    with pytest.raises(ValueError, match=r"the config differs from the run's in \['residual'\]"):
        train(other, 0, out, resume=True, total_timesteps=256, progress=False)
    assert (out / "run.json").read_bytes() == before


def test_the_zero_logit_makes_the_base_the_untrained_policys_choice():
    from stable_baselines3 import PPO

    spec = ResidualSpec(BASE, 3, zero_logit=2.0)
    env = residual_actions(make_env(config="rl", profile=RAMP), spec)
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(300, env.observation_space.shape[0])).astype(np.float32)
    model = PPO("MlpPolicy", env, seed=0, device="cpu", n_steps=64, batch_size=32)
    before, _ = model.predict(obs, deterministic=True)
    spec.favour_zero_offset(model.policy)
    after, _ = model.predict(obs, deterministic=True)
    assert set(before.tolist()) != {3} and set(after.tolist()) == {3}
    import torch

    with torch.no_grad():
        p0 = model.policy.get_distribution(torch.as_tensor(obs)).distribution.probs[:, 3]
    # e^2 / (e^2 + 6) = 0.552 with the head's other logits near zero
    assert 0.50 < float(p0.min()) and float(p0.max()) < 0.60
    env.close()


# ------------------------------------------------------------ around SpinControl's firmware
FIRMWARE = ("firmware:measure_steps=4,settle_steps=1,redistribute_kgm=0.05,attempts=1,"
            "low_kgm=0.08,high_kgm=0.25,max_rpm=1400,mid_rpm=800,low_rpm=93")
SPIN_SHORT = {"budget_s": 9.0}  # 30 decisions: measure, redistribute, measure, speed up


def _spin_env(**kwargs):
    import gymnasium as gym

    import washenv  # noqa: F401

    return gym.make("washenv/SpinControl-v1", max_episode_steps=-1,
                    **{**SPIN_SHORT, **kwargs})


def _spin_load():
    from washenv.loads.wet import WetLoad, WetLump

    return WetLoad(4.0, 1.1, (WetLump(0.4, 0.22, 0.5, 0.0),), 0.55, "one-lump")


@pytest.mark.parametrize("data, field", [
    ({"base": "firmware", "span": 0}, "residual.base"),
    ({"base": "firmware:attempts=x", "span": 0}, "residual.base"),
    ({"base": "firmware:speed=3", "span": 0}, "unknown key"),
    ({"base": FIRMWARE, "span": -1}, r"residual.span = -1: must be an integer in \[0, 11\]"),
])
def test_a_bad_firmware_residual_is_refused_naming_the_field(data, field):
    with pytest.raises(ValueError, match=field):
        ResidualSpec.from_mapping(data)


def test_a_residual_base_must_match_the_env():
    with pytest.raises(ValueError, match="is a base for washenv/SpinControl-v1"):
        TrainConfig(name="x", residual={"base": FIRMWARE, "span": 0})
    with pytest.raises(ValueError, match="is a base for washenv/SpinCycle-v0"):
        TrainConfig(name="x", env_id="washenv/SpinControl-v1",
                    residual={"base": BASE, "span": 2})


def test_choice_zero_is_the_firmware_bit_for_bit_and_other_choices_override_the_drum():
    """Drum choice 0 and offset 0 reproduce the firmware's episode exactly (its
    redistribution included); choice 1 + c sends drum command c instead."""
    from washenv_agents.spin_control.control_baselines import Firmware, FirmwareParams

    spec = ResidualSpec(FIRMWARE, 1)
    assert str(spec.action_space()) == "MultiDiscrete([ 3 17])"
    wrapped = residual_actions(_spin_env(), spec)
    plain = _spin_env()
    firmware = Firmware(FirmwareParams.from_pairs(FIRMWARE.partition(":")[2]))
    a, _ = wrapped.reset(seed=3, options={"load": _spin_load()})
    b, info = plain.reset(seed=3, options={"load": _spin_load()})
    firmware.reset(None, PolicyContext.from_env(plain))
    done = False
    while not done:
        np.testing.assert_array_equal(a, b)
        a, ra, term, _, _ = wrapped.step(np.array([1, 0]))
        b, rb, term_b, _, info = plain.step(firmware.act(b, info))
        assert ra == rb and term == term_b
        done = term
    assert info["episode_summary"]["redistributions"] == 1  # the firmware redistributed
    # Choice 16 (= 1 + redistribute, the last of the 16 drum commands) at the start
    # redistributes whatever the firmware says; offset 2 is the firmware's level + 1.
    wrapped.reset(seed=3, options={"load": _spin_load()})
    at = PolicyContext.from_env(plain).index("redistributing")
    obs, *_ = wrapped.step(np.array([2, 16]))
    assert obs[at] > 0.5
    with pytest.raises(ValueError, match=r"drum choice in \[0, 16\]"):
        wrapped.step(np.array([1, 17]))
    wrapped.close()
    plain.close()


def test_a_firmware_residual_run_exports_a_policy_that_loads_and_acts(tmp_path: Path):
    tiny = TrainConfig.from_yaml(TINY_PPO)
    config = TrainConfig(**{**tiny.__dict__, "name": "fw", "env_id": "washenv/SpinControl-v1",
                            "env": {"load": "spin-train", **SPIN_SHORT},
                            "total_timesteps": 64, "n_envs": 1,
                            "ppo": {**tiny.ppo, "n_steps": 32, "batch_size": 32},
                            "validation_loads": "spin-validation", "validation_episodes": 1,
                            "validation_every": 64, "checkpoint_every": 64,
                            "select_on": "headline",
                            "residual": {"base": FIRMWARE, "span": 0, "zero_logit": 20.0}})
    out = tmp_path / "run"
    assert train(config, 0, out, progress=False)["finished"]
    meta = json.loads((out / "final" / "model.json").read_text())
    assert meta["format"] == FORMAT_RESIDUAL
    assert meta["action_space"] == {"type": "MultiDiscrete", "nvec": [1, 17]}
    # zero_logit 20 keeps the briefly trained policy on the firmware's choices: its
    # episode is the firmware's, step for step.
    from washenv_agents.spin_control.control_baselines import Firmware, FirmwareParams

    policy = load_ppo_policy(out / "final", trust_model=False, name="ppo:fw")
    firmware = Firmware(FirmwareParams.from_pairs(FIRMWARE.partition(":")[2]))
    env = _spin_env()
    for who in (policy, firmware):
        obs, info = env.reset(seed=0, options={"load": _spin_load()})
        who.reset(0, PolicyContext.from_env(env))
        actions, done = [], False
        while not done:
            actions.append(who.act(obs, info).tolist())
            obs, _, done, _, info = env.step(np.array(actions[-1]))
        if who is policy:
            mine = actions
    assert mine == actions
    env.close()
    # The probe reads the unbalance out of this model's hidden layer on other loads: the
    # samples are the steps outside redistributions, the R^2 values finite.
    from washenv_agents.ppo.probe import probe, probe_figure

    r = probe(policy, "spin-validation", "spin-test-id")
    assert r["samples"]["test"] > 12 and all(np.isfinite(r[k]) for k in ("r2_hidden",
                                                                          "r2_observed"))
    assert r["fit_r2_hidden"] <= 1.0 and len(r["test_points"]["true"]) == r["samples"]["test"]
    assert probe_figure([r], tmp_path / "probe.png").stat().st_size > 1000
