"""PPO training: a smoke run that saves, loads and evaluates; interruption and resume."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from _support import TINY_PPO

pytest.importorskip("stable_baselines3")

from washenv.evaluation.harness import evaluate  # noqa: E402
from washenv.evaluation.run.jobs import EvalConfig  # noqa: E402
from washenv_agents.ppo import load_ppo_policy  # noqa: E402
from washenv_agents.training.run import train  # noqa: E402
from washenv_agents.training.train_config import TrainConfig  # noqa: E402

TINY = TINY_PPO


@pytest.fixture(scope="module")
def trained(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("train") / "tiny" / "seed3"
    summary = train(TrainConfig.from_yaml(TINY), 3, out, progress=False)
    assert summary["finished"] and summary["timesteps"] == 128
    return out


def test_smoke_run_writes_every_artefact(trained: Path):
    for name in ("checkpoint.zip", "checkpoint_vecnormalize.pkl", "run.json", "curves.png",
                 "validation.csv", "episodes.csv", "best/policy.pt", "final/model.json"):
        assert (trained / name).is_file(), name
    assert list((trained / "tb").rglob("events.out.tfevents.*"))  # TensorBoard logs
    meta = json.loads((trained / "final" / "model.json").read_text())
    assert meta["seed"] == 3 and meta["timesteps"] == 128
    assert meta["versions"]["torch"] == "2.13.0" and meta["versions"]["stable_baselines3"]
    assert meta["train_wall_s"] > 0 and len(meta["validation"]) == 2  # at 64 and 128 steps
    assert meta["config"]["env"]["reward"] == "j_v_paper"
    assert not list(trained.rglob("*.tmp")) and not list(trained.glob(".*"))
    run = json.loads((trained / "run.json").read_text())
    assert run["timesteps"] == run["total_timesteps"] == run["config"]["total_timesteps"] == 128


def test_exported_policy_acts_like_the_trained_model(trained: Path):
    """Weights-only reload (no unpickling) == the SB3 model and its VecNormalize."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from washenv_agents.training.train_envs import make_env_fn

    config = TrainConfig.from_yaml(TINY)
    model = PPO.load(str(trained / "checkpoint.zip"), device="cpu")
    venv = VecNormalize.load(str(trained / "checkpoint_vecnormalize.pkl"),
                             DummyVecEnv([make_env_fn(config.env, 0, 0)]))
    policy = load_ppo_policy(trained / "final", trust_model=False, name="ppo:final")
    rng = np.random.default_rng(0)
    obs = rng.normal(scale=2.0, size=(200, model.observation_space.shape[0])).astype(np.float32)
    expected, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    got = np.array([policy.act(o, {}) for o in obs])
    np.testing.assert_array_equal(got, expected)
    assert len(set(expected.tolist())) > 1  # the comparison is not between two constants
    venv.close()


def test_harness_evaluates_an_exported_model(trained: Path, tmp_path: Path):
    env = {"profile": {"ramp": {"duration": 1.8}}}
    rows = evaluate(EvalConfig(policies=(f"ppo:{trained / 'best'}", "uncontrolled"),
                               loads="test", episodes=1, env_kwargs=env), tmp_path / "ev")
    assert [r["policy"] for r in rows] == [f"ppo:{trained / 'best'}", "uncontrolled"]
    assert all(not r["unstable"] and r["J_v_alpha_x"] > 0 for r in rows)


def _train_cmd(out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "washenv.cli", "train", "--config", str(TINY), "--seed", "1",
            "--out", str(out), "--quiet", *extra]


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_checkpoints_and_resume_reaches_the_same_total(tmp_path: Path, signum):
    run = tmp_path / "tiny_ppo" / "seed1"
    proc = subprocess.Popen(_train_cmd(tmp_path, "--timesteps", "640"),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not (run / "checkpoint.zip").exists():  # the first checkpoint: it is training
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.2)
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "--resume" in err
    stopped = json.loads((run / "run.json").read_text())
    assert stopped["interrupted"] and 0 < stopped["timesteps"] < 640
    assert stopped["timesteps"] % 64 == 0  # a partial rollout is never counted
    done = subprocess.run(_train_cmd(tmp_path, "--timesteps", "640", "--resume"),
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    final = json.loads((run / "run.json").read_text())
    assert final["finished"] and final["timesteps"] == 640
    # the total given by --timesteps, not the config file's 128
    assert final["total_timesteps"] == final["config"]["total_timesteps"] == 640
    assert final["wall_s"] > stopped["wall_s"]


def test_training_refuses_bad_configs_and_the_test_set(tmp_path: Path):
    with pytest.raises(ValueError, match="known"):
        TrainConfig.from_yaml("no_such_config")
    for field, kwargs in (("env.load", {"env": {"load": "test"}}),
                          ("env.load", {"env": {"load": "test-id"}}),
                          ("validation_loads", {"validation_loads": "test"}),
                          ("validation_loads", {"validation_loads": "test-id"}),
                          ("env.load", {"env": {"load": "configs/loads/test.yaml"}}),
                          ("validation_loads", {"validation_loads": "/x/test-id.yaml"})):
        with pytest.raises(ValueError, match=f"{field} = .*held out, never trained or "
                                             "selected on"):
            TrainConfig(name="x", **kwargs)
    with pytest.raises(ValueError, match="unknown hyperparameters"):
        TrainConfig(name="x", ppo={"learning_rte": 1e-3})
    with pytest.raises(ValueError, match="ppo.learning_rate"):
        TrainConfig(name="x", ppo={"learning_rate": -1e-3})
    with pytest.raises(ValueError, match="ppo.n_steps"):
        TrainConfig(name="x", ppo={"n_steps": 64.5})
    with pytest.raises(ValueError, match="n_envs"):
        TrainConfig(name="x", n_envs=0)
    with pytest.raises(ValueError, match="select_on = 'J_v'"):
        TrainConfig(name="x", select_on="J_v")
    bad = tmp_path / "bad.yaml"
    bad.write_text("total_timesteps: 10\nwarmup: 3\n")
    with pytest.raises(ValueError, match="warmup"):
        TrainConfig.from_yaml(bad)
    with pytest.raises(ValueError, match="--resume"):
        train(TrainConfig.from_yaml(TINY), 0, tmp_path / "empty", resume=True)


def test_a_total_below_one_rollout_is_refused(tmp_path: Path):
    tiny = TrainConfig.from_yaml(TINY)  # n_steps 64 x 1 env
    assert tiny.rollout_steps == 64
    with pytest.raises(ValueError, match=r"--timesteps = 5: .*n_steps \* n_envs = 64 \* 1 = 64"):
        train(tiny, 0, tmp_path / "run", total_timesteps=5, progress=False)
    assert not (tmp_path / "run").exists()
    with pytest.raises(ValueError, match=r"total_timesteps = 100: .* 2048 \* 2 = 4096"):
        TrainConfig(name="x", total_timesteps=100)  # SB3's default n_steps
    assert TrainConfig(name="x", total_timesteps=512, n_envs=2,
                       ppo={"n_steps": 256}).rollout_steps == 512
    done = subprocess.run(_train_cmd(tmp_path, "--timesteps", "5"), capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 2 and "--timesteps = 5" in done.stderr and "64" in done.stderr


def test_run_json_records_the_steps_actually_trained(tmp_path: Path):
    """A total between rollouts ends on the next whole rollout; run.json says so."""
    out = tmp_path / "run"
    summary = train(TrainConfig.from_yaml(TINY), 2, out, total_timesteps=100, progress=False)
    run = json.loads((out / "run.json").read_text())
    assert summary["timesteps"] == run["timesteps"] == 128  # two 64-step rollouts
    assert run["total_timesteps"] == run["config"]["total_timesteps"] == 100
    assert run["finished"]


def test_training_envs_have_no_time_limit_shorter_than_their_episodes():
    from washenv_agents.training.train_envs import make_env

    env = make_env({"config": "rl"})  # 600 steps: above SpinCycle-v0's registered 100
    assert env.spec.max_episode_steps is None
    env.reset(seed=0)
    env.close()


def test_shipped_configs_parse():
    budgets = {"headline": 100_000, "j_v": 100_000, "j_omega": 50_000}  # the shipped floors
    for name, least in budgets.items():
        config = TrainConfig.from_yaml(name)
        assert config.env["load"] == "train" and config.total_timesteps >= least
        assert config.validation_loads == "validation" and config.validation_episodes == 8
    assert os.path.basename(str(TINY)) == "tiny_ppo.yaml"


def test_select_on_headline_keeps_the_lowest_validation_headline(tmp_path: Path):
    """best/ is the checkpoint whose validation headline score is the lowest, whatever the
    return says; validation.csv records the headline beside the return and J_v."""
    import csv
    from dataclasses import replace

    config = replace(TrainConfig.from_yaml(TINY), select_on="headline", total_timesteps=256)
    out = tmp_path / "run"
    train(config, 1, out, progress=False)
    with (out / "validation.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [int(r["timesteps"]) for r in rows] == [64, 128, 192, 256]
    headline = [float(r["headline"]) for r in rows]
    assert all(np.isfinite(headline)) and min(headline) > 0
    best = json.loads((out / "best" / "model.json").read_text())
    assert best["timesteps"] == int(rows[int(np.argmin(headline))]["timesteps"])


def test_resuming_a_run_stopped_in_its_final_validation_finishes_it(tmp_path: Path):
    """Killed after the last checkpoint but before the final validation: --resume has no
    step left to train, validates, exports and finishes (learn() never ran to bind the
    callbacks)."""
    config = TrainConfig.from_yaml(TINY)
    out = tmp_path / "run"
    train(config, 2, out, progress=False)
    validation = out / "validation.csv"
    lines = validation.read_text().splitlines(keepends=True)
    validation.write_text("".join(lines[:-1]))  # the final validation never happened
    summary = train(config, 2, out, resume=True, progress=False)
    assert summary["finished"] and summary["timesteps"] == 128
    assert validation.read_text().splitlines()[-1].startswith("128,")


def test_a_configs_name_labels_a_run_and_changes_none_of_its_numbers(tmp_path: Path):
    """The name only labels (the output folder, the progress bar, the group in reports):
    the same settings under two names train byte-identical weights and validation."""
    from dataclasses import replace

    config = TrainConfig.from_yaml(TINY)
    for name in ("tiny", "another-name"):
        train(replace(config, name=name), 5, tmp_path / name, progress=False)
    a, b = tmp_path / "tiny", tmp_path / "another-name"
    for part in ("best/policy.pt", "final/policy.pt"):
        assert (a / part).read_bytes() == (b / part).read_bytes(), part

    def validation(run: Path) -> list[list[str]]:  # every column but the wall time
        rows = [line.split(",") for line in (run / "validation.csv").read_text().splitlines()]
        assert rows[0][-1] == "wall_s"
        return [r[:-1] for r in rows]

    assert validation(a) == validation(b)
