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
