"""Learned policies are summarised over training seeds, paired against the rule."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy import stats

from washenv.evaluation.report.tables import format_results_table
from washenv.evaluation.run.schema import METRIC_COLUMNS
from washenv.evaluation.stats.summary import build_summary
from washenv.metrics import SIGNALS


def _row(policy, load, seed, level):
    row = {**dict.fromkeys(METRIC_COLUMNS, 0.0), "headline": level,
           "policy": policy, "load": load, "seed": seed, "unstable": False,
           "J_omega_paper_rpm": 120.0, "J_omega_measured_rpm": 500.0, "slip_mm": 1.0,
           "drift_mm": 0.5, "yaw_deg": 0.0, "lift_off_s": 0.0, "max_excursion_mm": 3.0}
    for i, s in enumerate(SIGNALS):
        row[f"J_v_{s}"] = level + 0.1 * i
    return row


def test_groups_average_each_seed_then_take_a_t_interval(tmp_path):
    offsets = {0: -0.3, 1: -0.1, 2: -0.2}  # per training seed, on every episode
    rows = []
    for k, off in offsets.items():
        d = tmp_path / f"m{k}"
        d.mkdir()
        (d / "model.json").write_text(json.dumps({"config": {"name": "j_v"}, "seed": k}))
        for e, load in enumerate(("a", "b")):
            rows.append(_row(f"ppo:{d}", load, e, 1.0 + e + off))
    for e, load in enumerate(("a", "b")):
        rows.append(_row("rule", load, e, 1.0 + e))
    summary = build_summary(rows, {})
    g = summary["groups"]["PPO-j_v"]
    assert g["training_seeds"] == [0, 1, 2]
    # J_v summed per episode = 6 level + 1.5; each seed's mean over its two episodes:
    per_seed = [6 * (1.5 + off) + 1.5 for off in offsets.values()]
    got = g["metrics"]["J_v_sum"]
    assert got["per_seed"] == pytest.approx(per_seed)
    half = stats.t.ppf(0.975, 2) * np.std(per_seed, ddof=1) / math.sqrt(3)
    assert got["ci_high"] - got["mean"] == pytest.approx(half)
    diff = g["J_v_sum_minus_rule"]
    assert diff["per_seed"] == pytest.approx([6 * off for off in offsets.values()])
    table = format_results_table(summary)
    assert "PPO-j_v" in table and "3 training seeds" in table and "2 episodes" in table


def test_no_groups_without_exported_models():
    rows = [_row("rule", "a", 0, 1.0), _row("uncontrolled", "a", 0, 1.2)]
    summary = build_summary(rows, {})
    assert "groups" not in summary and format_results_table(summary) is None
    assert summary["policies"]["rule"]["J_v_sum"]["mean"] == pytest.approx(7.5)


def test_ended_early_is_the_percentage_of_terminated_stable_episodes():
    """Slip stops accumulating when an episode ends early, so the summary carries how
    many did: 1 of 4 here; the unstable one counts in neither."""
    rows = [{**_row("rule", load, e, 1.0), "termination": why}
            for e, (load, why) in enumerate([("a", ""), ("b", "walked"), ("c", ""),
                                             ("d", "")])]
    rows.append({**_row("rule", "e", 4, 1.0), "unstable": True, "termination": "unstable"})
    summary = build_summary(rows, {})
    got = summary["policies"]["rule"]["ended_early"]
    assert got["mean"] == pytest.approx(25.0) and got["n_episodes"] == 4


def _export(tmp_path, name: str, config: dict, seed: int) -> str:
    d = tmp_path / name
    d.mkdir()
    (d / "model.json").write_text(json.dumps({"config": config, "seed": seed}))
    return f"ppo:{d}"


def test_models_are_grouped_by_config_budget_and_env_never_by_name_alone(tmp_path):
    """A 2k-step trial and a shipped 153k-step model of one config name were once
    reported together as one group of 2 seeds, with a CI that hid both."""
    shipped = {"name": "headline", "total_timesteps": 153600, "env": {"config": "rl"}}
    trial = {**shipped, "total_timesteps": 2048}
    other_env = {**shipped, "env": {"config": "paper"}}
    specs = [_export(tmp_path, "s0", shipped, 0), _export(tmp_path, "s1", shipped, 1),
             _export(tmp_path, "t0", trial, 0), _export(tmp_path, "e0", other_env, 0)]
    rows = [_row(p, load, e, 1.0 + 0.1 * i + e) for i, p in enumerate(specs)
            for e, load in enumerate(("a", "b"))]
    groups = build_summary(rows, {})["groups"]
    assert len(groups) == 3 and "PPO-headline (2,048 steps)" in groups
    twins = [k for k in groups if k.startswith("PPO-headline (153,600 steps, config ")]
    assert len(twins) == 2  # one budget, two envs: told apart by the config's digest
    by_members = {tuple(g["policies"]): g for g in groups.values()}
    assert by_members[tuple(specs[:2])]["budget_steps"] == 153600
    assert by_members[(specs[2],)]["training_seeds"] == [0]


def test_one_seed_is_reported_without_an_interval(tmp_path):
    spec = _export(tmp_path, "only", {"name": "j_v", "total_timesteps": 100}, 0)
    rows = [_row(spec, load, e, 1.0 + e) for e, load in enumerate(("a", "b"))]
    rows += [_row("rule", "a", 0, 1.0)]
    summary = build_summary(rows, {})
    stat = summary["groups"]["PPO-j_v"]["metrics"]["headline"]
    assert stat["mean"] == pytest.approx(1.5) and stat["ci_low"] is None
    assert summary["policies"]["rule"]["headline"]["ci_low"] is None  # one episode
    from washenv.evaluation.report.markdown import format_ci

    assert format_ci(stat) == "1.50"  # not "1.50 [1.50, 1.50]"
