"""rliable's aggregates of the headline score (a cost): IQM with stratified bootstrap CIs,
P(X < Y), performance profiles, their summary.json keys, figures and report tables."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from scipy import stats as scipy_stats

from washenv.evaluation.run.schema import METRIC_COLUMNS
from washenv.evaluation.stats import estimators as stats
from washenv.evaluation.stats.summary import build_summary
from washenv.metrics import SIGNALS

LOADS = ("a", "b", "c", "d")


def test_import_washenv_imports_neither_rliable_nor_torch():
    code = ("import sys, washenv, washenv.cli, washenv.evaluation.stats.summary, "
            "washenv.evaluation.stats.estimators, washenv.evaluation.report.figures, "
            "washenv.evaluation.report.document; "
            "bad = [m for m in ('rliable', 'torch', 'arch', 'pandas') if m in sys.modules]; "
            "print(bad); sys.exit(1 if bad else 0)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr


def test_iqm_interval_is_rliables_and_reproducible():
    from rliable import library, metrics

    x = np.random.default_rng(0).normal(size=(5, 4))
    iqm, lo, hi = stats.iqm_interval(x, n_boot=300, rng=3)
    assert iqm == pytest.approx(scipy_stats.trim_mean(x, 0.25, axis=None))
    assert lo < iqm < hi
    assert stats.iqm_interval(x, n_boot=300, rng=3) == (iqm, lo, hi)
    state = np.random.get_state()
    np.random.seed(int(np.random.default_rng(3).integers(0, 2**31 - 1)))
    _, ci = library.get_interval_estimates(
        {"x": x}, lambda s: np.array([metrics.aggregate_iqm(s)]), reps=300)
    assert (lo, hi) == (ci["x"][0, 0], ci["x"][1, 0])
    np.random.set_state(state)
    one = stats.iqm_interval(x[:1], rng=0)  # one run: nothing to resample
    assert one[0] == one[1] == one[2]


def test_probability_of_lower_is_rliables_improvement_on_negated_costs():
    from rliable import metrics

    rng = np.random.default_rng(1)
    for shape_x, shape_y in (((5, 6), (1, 6)), ((3, 4), (3, 4)), ((1, 6), (1, 6))):
        x = rng.integers(0, 3, size=shape_x).astype(float)  # ties on purpose
        y = rng.integers(0, 3, size=shape_y).astype(float)
        assert stats._probability_greater(-x, -y) == pytest.approx(
            metrics.probability_of_improvement(-x, -y))
    better = rng.normal(size=(5, 6))
    worse = better.mean(axis=0, keepdims=True) + 10.0
    got = stats.probability_of_lower(better, worse, n_boot=200, rng=0)
    assert got["p"] == 1.0 and got["n_runs_x"] == 5 and got["n_tasks"] == 6
    assert stats.probability_of_lower(worse, better, n_boot=200, rng=0)["p"] == 0.0
    single = stats.probability_of_lower(np.array([[1.0, 3.0]]), np.array([[2.0, 2.0]]))
    assert single == {"p": 0.5, "ci_low": 0.5, "ci_high": 0.5, "n_tasks": 2,
                      "n_runs_x": 1, "n_runs_y": 1}
    with pytest.raises(ValueError, match="same tasks"):
        stats.probability_of_lower(np.ones((2, 3)), np.ones((1, 2)))


def test_performance_profiles_count_costs_below_tau():
    scores = {"low": np.array([[1.0], [2.0], [3.0], [4.0]]), "high": np.array([[10.0]] * 4)}
    prof = stats.performance_profiles(scores, [0.5, 2.5, 5.0, 20.0], n_boot=50, rng=0)
    assert prof["low"]["fraction"] == [0.0, 0.5, 1.0, 1.0]
    assert prof["high"]["fraction"] == [0.0, 0.0, 0.0, 1.0]


def _row(policy, load, seed, headline):
    row = {**dict.fromkeys(METRIC_COLUMNS, 1.0), "policy": policy, "load": load,
           "seed": seed, "unstable": False, "termination": "", "headline": headline}
    for s in SIGNALS:
        row[f"J_v_{s}"] = headline
    return row


def _rows(tmp_path, n_seeds=3):
    """rule and uncontrolled on four loads, and a PPO group whose seeds beat the rule on
    every load."""
    rows = []
    for e, load in enumerate(LOADS):
        rows.append(_row("uncontrolled", load, e, 2.0 + e))
        rows.append(_row("rule", load, e, 1.5 + e))
    for k in range(n_seeds):
        d = tmp_path / f"ppo-j_v-seed{k}"
        d.mkdir(exist_ok=True)
        (d / "model.json").write_text(json.dumps({"config": {"name": "j_v"}, "seed": k}))
        for e, load in enumerate(LOADS):
            rows.append(_row(f"ppo:{d}", load, e, 1.0 + e + 0.05 * k))
    return rows


def test_summary_holds_rliable_aggregates(tmp_path):
    summary = build_summary(_rows(tmp_path), {})
    rule = summary["policies"]["rule"]["headline"]
    assert rule["iqm_ci_low"] <= rule["iqm"] <= rule["iqm_ci_high"]  # loads as runs
    g = summary["groups"]["PPO-j_v"]
    assert g["headline_iqm"]["n_runs"] == 3 and g["headline_iqm"]["n_tasks"] == 4
    poi = summary["probability_of_improvement"]
    assert poi["PPO-j_v"]["rule"]["p"] == 1.0 and poi["PPO-j_v"]["rule"]["n_runs_x"] == 3
    assert poi["rule"]["uncontrolled"]["p"] == 1.0  # the rule is lower on every load
    assert poi["uncontrolled"]["rule"]["p"] == 0.0
    assert "rule" not in poi["rule"]
    assert "P(X < Y)" in summary["statistics"]["probability_of_improvement"]
    prof = summary["performance_profile"]
    assert set(prof["profiles"]) == {"uncontrolled", "rule", "PPO-j_v"}  # seeds pooled
    assert len(prof["tau"]) == len(prof["profiles"]["rule"]["fraction"])
    # Table 4 per group: each seed's improvement, then a t-interval over seeds.
    imp = g["improvement_vs_uncontrolled"]["theta_x"]
    assert len(imp["per_seed"]) == 3 and imp["mean"] > 0


def test_report_groups_seeds_and_writes_per_seed_detail_and_rliable_figures(tmp_path):
    from washenv.evaluation.report.document import write_report
    from washenv.evaluation.report.figures import write_aggregate_figures
    from washenv.evaluation.report.tables import format_table

    summary = build_summary(_rows(tmp_path, n_seeds=4), {"loads": "test"})
    out = tmp_path / "run"
    out.mkdir()
    (out / "summary.json").write_text(json.dumps(summary))
    paths = write_aggregate_figures(out)
    assert [p.name for p in paths] == ["iqm.png", "probability_of_improvement.png",
                                       "performance_profile.png"]
    assert all(p.read_bytes()[:4] == b"\x89PNG" for p in paths)
    import matplotlib.pyplot as plt

    assert plt.get_fignums() == []  # rliable's pyplot figure was closed
    text = write_report(out).read_text()
    header = format_table(summary).splitlines()[0]
    cells = [c.strip() for c in header.strip("|").split("|")]
    assert cells == ["signal (unit)", "uncontrolled", "rule", "PPO-j_v (4 seeds)",
                     "paper controlled", "paper uncontrolled"]
    assert "| PPO-j_v (4 seeds)" in text and "P(< rule)" in text
    assert "](figures/iqm.png)" in text and "](per_seed.md)" in text
    per_seed = (out / "per_seed.md").read_text()
    assert per_seed.count("ppo-j_v-seed") >= 4 * 3  # every seed in its own column or row
    assert "seed3" in format_table(summary, grouped=False)


def test_a_policys_intervals_do_not_change_when_another_policy_joins_the_run(tmp_path):
    """Every interval draws from its own stream (estimators.stream): the README's CI of a
    row must not move because a policy was added to its evaluation."""
    rows = _rows(tmp_path)
    base = build_summary(rows, {})
    # the newcomer's rows first: with one shared stream it would shift every later draw
    more = build_summary([_row("fixed:best", ld, e, 1.2 + e + 0.3 * (e % 2))
                          for e, ld in enumerate(LOADS)] + rows, {})
    assert "fixed:best" in more["policies"]
    for p in ("rule", "uncontrolled"):
        assert more["policies"][p] == base["policies"][p]
    assert more["paired_headline"]["rule"]["uncontrolled"] == \
        base["paired_headline"]["rule"]["uncontrolled"]
    for label, group in base["groups"].items():
        after = more["groups"][label]
        assert after["headline_iqm"] == group["headline_iqm"]
        assert after["metrics"] == group["metrics"]
        assert all(after["headline_minus"][b] == d for b, d in group["headline_minus"].items())
    poi_before, poi_after = base["probability_of_improvement"], more["probability_of_improvement"]
    assert all(poi_after[x][b] == v for x, by in poi_before.items() for b, v in by.items())
    assert more["improvement_vs_uncontrolled"]["rule"] == \
        base["improvement_vs_uncontrolled"]["rule"]
