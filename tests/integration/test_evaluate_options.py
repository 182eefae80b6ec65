"""`washenv evaluate` for models trained elsewhere: env options, per-policy envs, --load."""

from __future__ import annotations

import csv
import json

import pytest

from washenv.cli import build_parser, env_kwargs, main, parse_env_pairs
from washenv.evaluation.harness import evaluate
from washenv.evaluation.jobs import EvalConfig, plan_jobs, policy_env

SHORT = {"ramp": {"duration": 3.0}}
RL = {"control_period": 0.1, "imu_period": 0.1, "history": 3, "window_rms": True}


def test_env_pairs_are_yaml_and_dotted_keys_nest():
    got = parse_env_pairs(["history=3", "window_rms=true", "profile.ramp.duration=3",
                           "overrides.cabinet.foot_mu=0.4", "terminate_on=[walked]",
                           "preset=paper",
                           "overrides.gasket.rotational_stiffness=[1e7, 2E-3, 5]"])
    assert got == {"history": 3, "window_rms": True, "profile": {"ramp": {"duration": 3}},
                   "overrides": {"cabinet.foot_mu": 0.4,
                                 "gasket.rotational_stiffness": [1e7, 2e-3, 5]},
                   "terminate_on": ["walked"], "preset": "paper"}
    for bad in (["history"], ["=3"], ["history=[1"]):
        with pytest.raises(ValueError, match="--env"):
            parse_env_pairs(bad)


def test_env_config_then_pairs_then_flags():
    parse = build_parser().parse_args
    assert env_kwargs(parse(["evaluate"])) == {}  # the env's own defaults
    args = parse(["evaluate", "--env-config", "rl", "--env", "history=4",
                  "--control-period", "0.2", "--profile-duration", "3"])
    assert env_kwargs(args) == {**RL, "history": 4, "control_period": 0.2,
                                 "profile": SHORT}
    with pytest.raises(ValueError, match="nope"):
        env_kwargs(parse(["evaluate", "--env-config", "nope"]))


def test_load_names_run_only_those_loads_with_their_own_seeds():
    config = EvalConfig(policies=("uncontrolled", "fixed:11"), loads="test", seed=5,
                        load_names=("floor-mu-0.30", "heavy-1.0kg"))
    jobs = plan_jobs(config)
    assert [(j.policy, j.load["name"], j.seed) for j in jobs] == [
        ("uncontrolled", "heavy-1.0kg", 5), ("fixed:11", "heavy-1.0kg", 5),
        ("uncontrolled", "floor-mu-0.30", 14), ("fixed:11", "floor-mu-0.30", 14)]
    with pytest.raises(ValueError, match=r"'heavy-9kg'.*load set 'test'.*heavy-1\.4kg"):
        plan_jobs(EvalConfig(policies=("uncontrolled",), load_names=("heavy-9kg",)))


def test_an_export_observes_and_acts_as_its_model_json_records(tmp_path):
    d = tmp_path / "model"
    d.mkdir()
    (d / "model.json").write_text(json.dumps({"env": {
        "config": "rl", "load": "train", "reward": "headline", "terminate_on": ["walked"]}}))
    given = {"control_period": 0.6, "history": 2, "preset": "paper", "profile": SHORT,
             "overrides": {"cabinet.foot_mu": 0.4}}
    # Timing and observation from the model; machine, profile and protocol from the run;
    # training-only arguments (load, reward, terminate_on) dropped.
    assert policy_env(f"ppo:{d}", given) == {"preset": "paper", "profile": SHORT,
                                              "overrides": {"cabinet.foot_mu": 0.4}, **RL}
    assert policy_env(f"ppo:{d}", given, model_env=False) == given
    assert policy_env("rule", {"config": "rl", "history": 5}) == {**RL, "history": 5}


# --------------------------------------------------------------------------- real models

@pytest.fixture(scope="module")
def sb3_model(tmp_path_factory):
    """A plain SB3 PPO trained for 192 steps in the `rl` timing (observation size 40),
    saved as a .zip, and the same weights exported (policy.pt + model.json)."""
    pytest.importorskip("stable_baselines3")
    import gymnasium as gym
    from stable_baselines3 import PPO

    from agents.ppo import export_weights

    root = tmp_path_factory.mktemp("sb3")
    env = gym.make("washenv/SpinCycle-v0", config="rl", profile=SHORT)
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=32, seed=0, device="cpu")
    model.learn(192)
    model.save(root / "plain.zip")
    export_weights(model, root / "export",
                   {"config": {"name": "tiny-rl", "env": {"config": "rl"}}, "seed": 0})
    env.close()
    return root


def test_a_plain_sb3_archive_is_evaluated_in_the_env_given(sb3_model, tmp_path, capsys):
    out = tmp_path / "run"
    argv = ["evaluate", "--policy", f"ppo:{sb3_model / 'plain.zip'}", "--trust-model",
            "--env-config", "rl", "--load", "heavy-1.0kg", "--profile-duration", "3",
            "--workers", "1", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    with (out / "episodes.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["load"], r["steps"], r["unstable"]) for r in rows] == [
        ("heavy-1.0kg", "30", "False")]  # 3 s at 0.1 s per decision
    config = json.loads((out / "config.json").read_text())
    assert config["env"] == {**RL, "profile": SHORT} and config["load_names"] == [
        "heavy-1.0kg"]
    assert "heavy-1.0kg" in capsys.readouterr().out


def test_an_archive_that_does_not_fit_its_env_is_refused(sb3_model, tmp_path, capsys):
    out = tmp_path / "never"
    argv = ["evaluate", "--policy", f"ppo:{sb3_model / 'plain.zip'}", "--trust-model",
            "--load", "heavy-1.0kg", "--quiet", "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "size 40" in err and "size 16" in err and "--env-config" in err
    assert not out.exists()
    with pytest.raises(ValueError, match="trust-model"):  # still refused without the flag
        plan_jobs(EvalConfig(policies=(f"ppo:{sb3_model / 'plain.zip'}",),
                             env_kwargs={"config": "rl"}))


def test_policies_of_different_timings_each_run_in_their_own_env(sb3_model, tmp_path):
    spec = f"ppo:{sb3_model / 'export'}"
    config = EvalConfig(policies=("rule", spec), load_names=("heavy-1.0kg",),
                        env_kwargs={"profile": SHORT})
    jobs = plan_jobs(config)
    assert [j.env for j in jobs] == [{"profile": SHORT}, {"profile": SHORT, **RL}]
    rows = evaluate(config, tmp_path / "mixed")
    assert [(r["policy"], r["steps"]) for r in rows] == [("rule", 5), (spec, 30)]
    saved = json.loads((tmp_path / "mixed" / "config.json").read_text())
    assert saved["policy_env"] == {spec: {"profile": SHORT, **RL}}
    summary = json.loads((tmp_path / "mixed" / "summary.json").read_text())
    assert summary["groups"]["PPO-tiny-rl"]["policies"] == [spec]
    from washenv.evaluation.report import render_report

    text = render_report(tmp_path / "mixed")
    assert "- loads run: heavy-1.0kg" in text
    assert f"- env of {spec} (from its model.json): " in text and "window_rms=True" in text
    with pytest.raises(ValueError, match="size 40.*size 16"):  # --model-env given
        plan_jobs(EvalConfig(policies=(spec,), env_kwargs={"profile": SHORT},
                             model_env=False))
