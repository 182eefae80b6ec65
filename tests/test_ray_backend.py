"""The Ray backend against a real local Ray instance: same seeds, same results."""

from __future__ import annotations

import pytest

from washenv.evaluation.harness import EvalConfig, evaluate

ray = pytest.importorskip("ray")

ENV = {"profile": {"ramp": {"duration": 1.8}}, "control_period": 0.6}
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
    from pathlib import Path

    from agents.train import TrainConfig, run_dir, train, train_sweep_on_ray

    config = TrainConfig.from_yaml(Path(__file__).parent / "data" / "tiny_ppo.yaml")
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
