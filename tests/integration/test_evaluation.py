"""The evaluation harness: fairness, files, resume, errors."""

from __future__ import annotations

import json

import pytest

from washenv.evaluation.harness import evaluate
from washenv.evaluation.run.jobs import EvalConfig, plan_jobs
from washenv.evaluation.run.schema import read_episodes
from washenv.loads import load_set

ENV = {"profile": {"ramp": {"duration": 1.8}}}


def _config(**kw):
    base = dict(policies=("uncontrolled", "fixed:11"), loads="test", episodes=2, seed=5,
                env_kwargs=ENV, workers=1)
    base.update(kw)
    return EvalConfig(**base)


def test_every_policy_sees_the_same_loads_and_seeds():
    jobs = plan_jobs(_config(policies=("uncontrolled", "rule", "random"), episodes=4))
    by_policy = {}
    for j in jobs:
        by_policy.setdefault(j.policy, []).append((j.load["name"], j.seed))
    assert len({tuple(v) for v in by_policy.values()}) == 1
    first = by_policy["uncontrolled"]
    test = load_set("test")
    assert [n for n, _ in first] == [s.name for s in test.loads_for(4, 5)]
    assert [s for _, s in first] == [5, 6, 7, 8]


def test_evaluate_writes_csv_summary_and_resumes(tmp_path):
    out = tmp_path / "run"
    rows = evaluate(_config(), out)
    assert len(rows) == 4
    csv_rows = read_episodes(out / "episodes.csv")
    assert [(r["policy"], r["seed"]) for r in csv_rows] == [
        ("uncontrolled", 5), ("fixed:11", 5), ("uncontrolled", 6), ("fixed:11", 6)]
    summary = json.loads((out / "summary.json").read_text())
    stats = summary["policies"]["uncontrolled"]["J_v_theta_x"]
    assert stats["ci_low"] <= stats["mean"] <= stats["ci_high"] and stats["n_seeds"] == 2
    assert set(summary["improvement_vs_uncontrolled"]["fixed:11"]) >= {"theta_x", "alpha_z"}
    assert not [p for p in out.rglob("*.tmp")]  # nothing half-written left behind
    assert (out / "traces").is_dir()
    with pytest.raises(ValueError, match="--overwrite"):
        evaluate(_config(), out)
    # Resume: drop the last episode, as an interrupted run would have, and continue.
    lines = (out / "episodes.csv").read_text().splitlines(keepends=True)
    (out / "episodes.csv").write_text("".join(lines[:-1]))
    calls = []
    evaluate(_config(), out, resume=True, progress=lambda d, t: calls.append((d, t)))
    assert calls == [(4, 4)]  # exactly one episode was run again
    again = read_episodes(out / "episodes.csv")
    assert [r["J_v_theta_x"] for r in again] == [r["J_v_theta_x"] for r in csv_rows]


def test_bad_input_fails_before_anything_is_written(tmp_path):
    out = tmp_path / "never"
    with pytest.raises(ValueError, match="unknown"):
        evaluate(_config(policies=("dance",)), out)
    with pytest.raises(ValueError, match="does not exist"):
        evaluate(_config(policies=("ppo:models/none.zip",)), out)
    bad = tmp_path / "bad.yaml"
    bad.write_text("kind: fixed\nloads:\n  - {name: x, laundry_mass: -3, lumps: [{mass: 0.5, "
                   "radius: 0.2, axial: 0, angle_deg: 0}]}\n")
    with pytest.raises(ValueError, match="laundry_mass"):
        evaluate(_config(loads=str(bad)), out)
    assert not out.exists()


def test_exploding_physics_is_recorded_as_unstable_not_averaged(tmp_path):
    # 1e7 N m/rad on the tub: beyond explicit stability at 1 ms, blows up in one step.
    env = {**ENV, "overrides": {"gasket.rotational_stiffness": [1e7, 1e7, 1e7]}}
    rows = evaluate(_config(env_kwargs=env, episodes=1), tmp_path / "boom")
    assert rows and all(r["unstable"] and r["termination"] == "unstable" for r in rows)
    assert all(r["J_v_alpha_x"] == "" and r["steps"] == 1 for r in rows)  # one control step
    summary = json.loads((tmp_path / "boom" / "summary.json").read_text())
    assert summary["unstable"] == {"uncontrolled": 1, "fixed:11": 1}
    assert summary["policies"]["uncontrolled"] == {}  # nothing averaged
