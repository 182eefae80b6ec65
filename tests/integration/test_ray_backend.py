"""The Ray backend against a real local Ray instance: same seeds, same results."""

from __future__ import annotations

import pytest
from _support import TINY_PPO

from washenv.evaluation.harness import evaluate
from washenv.evaluation.run.jobs import EvalConfig

ray = pytest.importorskip("ray")

ENV = {"profile": {"ramp": {"duration": 1.8}}}
POLICIES = ("uncontrolled", "resonance", "random")


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def _rows(tmp_path, name, **kw):
    config = EvalConfig(policies=POLICIES, loads="test", episodes=3, seed=11, env_kwargs=ENV,
                        workers=2, **kw)
    rows = evaluate(config, tmp_path / name)
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]


def test_ray_backend_matches_process_backend(tmp_path, local_ray):
    on_ray = _rows(tmp_path, "ray", backend="ray")
    in_processes = _rows(tmp_path, "proc", backend="process")
    assert len(on_ray) == len(POLICIES) * 3
    assert on_ray == in_processes  # bitwise: every metric of every episode
    assert (tmp_path / "ray" / "summary.json").exists()


def test_unknown_backend_is_refused():
    with pytest.raises(ValueError, match="backend"):
        EvalConfig(policies=("uncontrolled",), backend="dask")


def test_training_sweep_runs_seeds_as_ray_tasks(tmp_path, local_ray):
    pytest.importorskip("stable_baselines3")

    from washenv_agents.training.run import run_dir, train
    from washenv_agents.training.sweep import train_sweep_on_ray
    from washenv_agents.training.train_config import TrainConfig

    config = TrainConfig.from_yaml(TINY_PPO)
    summaries = train_sweep_on_ray(config, [1, 2], tmp_path / "ray", ray_address=None)
    assert [s["seed"] for s in summaries] == [1, 2]
    assert all(s["finished"] and s["timesteps"] == 128 for s in summaries)
    # The same seed trained here, outside Ray, learns exactly the same policy.
    local = train(config, 1, tmp_path / "local", progress=False)
    def curve(summary):
        return [{k: v for k, v in row.items() if k != "wall_s"} for row in summary["validation"]]

    assert curve(local) == curve(summaries[0])
    on_ray = run_dir(tmp_path / "ray", config, 1) / "final" / "policy.pt"
    assert on_ray.read_bytes() == (tmp_path / "local" / "final" / "policy.pt").read_bytes()


def test_a_ray_task_whose_worker_is_killed_is_retried(tmp_path, local_ray):
    import json
    import time

    import _faults
    from _faults import KillWorker

    local_ray.cloudpickle.register_pickle_by_value(_faults)  # Ray workers lack tests/
    env = {"profile": {"ramp": {"duration": 3.0}}}
    config = EvalConfig(policies=("uncontrolled", "fixed:11"), loads="test", episodes=2,
                        seed=0, env_kwargs=env, workers=2, backend="ray")
    t0 = time.perf_counter()
    plain = evaluate(config, tmp_path / "plain")
    t1 = time.perf_counter()
    kill = KillWorker("uncontrolled", 1, tmp_path / "kills")
    killed = evaluate(config, tmp_path / "killed", episode_fn=kill)
    t2 = time.perf_counter()
    assert len(kill.kills()) == 1  # a Ray worker process really died
    def strip(rows):
        return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]

    assert strip(killed) == strip(plain)
    retries = json.loads((tmp_path / "killed" / "summary.json").read_text())["retries"]
    assert retries["count"] == 1 and retries["episodes"] == [
        {"policy": "uncontrolled", "load": "heavy-1.4kg", "seed": 1, "retries": 1}]
    print(f"\nray: undisturbed {t1 - t0:.1f} s, one worker killed {t2 - t1:.1f} s")
