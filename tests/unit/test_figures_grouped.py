"""Figures of a run with many learned policies: one panel or box per policy group."""

from __future__ import annotations

import csv
import json
import warnings
from pathlib import Path

import numpy as np
import pytest

from washenv.evaluation.report import canvas, figures
from washenv.evaluation.run.schema import EPISODE_COLUMNS, slug

LOAD = "heavy-1.0kg"
BASELINES = ("uncontrolled", "rule", "schedule:tuned")
CONFIGS = {"combined": 5, "j_omega": 3, "j_v": 5}


def _policies(root: Path) -> dict[str, list[str]]:
    """group label -> member specs, with long model paths as in a real run."""
    deep = root / "some" / "long" / "checkout" / "models"
    return {f"PPO-{c}": [f"ppo:{(deep / f'ppo-{c}-seed{k}').as_posix()}" for k in range(n)]
            for c, n in CONFIGS.items()}


def _make_run(root: Path) -> Path:
    groups = _policies(root)
    specs = [*BASELINES, *[m for ms in groups.values() for m in ms]]
    (root / "traces").mkdir(parents=True)
    t = np.arange(100) * 0.6
    rows = []
    for i, p in enumerate(specs):
        level = np.stack([(np.arange(100) + i) % 12] * 2, axis=1).astype(float)
        theta = np.stack([np.sin(t + i), np.cos(t), 0.1 * t], axis=1)
        np.savez(root / "traces" / f"{slug(p)}__{LOAD}__0.npz", t=t, level=level,
                 drum_rpm=200 + 10 * t, theta_deg=theta, alpha_dps2=theta,
                 omega_walk_paper_rpm=120 + np.sin(t), omega_walk_measured_rpm=125 + np.cos(t),
                 slip_mm=np.cumsum(np.abs(theta[:, 0])), policy=np.array(p),
                 load=np.array(LOAD))
        for seed, load in enumerate((LOAD, "front-0.9")):
            row = dict.fromkeys(EPISODE_COLUMNS, "1.0")
            row.update(policy=p, load=load, seed=seed, unstable="False", termination="",
                       headline=f"{1.0 + 0.1 * i + seed:.3f}")
            rows.append(row)
    with (root / "episodes.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=EPISODE_COLUMNS)
        w.writeheader()
        w.writerows(rows)
    (root / "summary.json").write_text(json.dumps(
        {"policies": {p: {} for p in specs},
         "groups": {label: {"policies": ms, "training_seeds": list(range(len(ms)))}
                    for label, ms in groups.items()}}))
    return root


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    """write_figures on a run of 3 baselines and 13 models in 3 groups; each figure's
    visible axes (title, x tick labels, legend texts) recorded before it is saved."""
    run = _make_run(tmp_path_factory.mktemp("grouped") / "run")
    seen: dict[str, list[dict]] = {}
    original = canvas.save_figure

    def spy(fig, path, **kw):
        seen[Path(path).name] = [
            {"title": ax.get_title(), "ticks": [t.get_text() for t in ax.get_xticklabels()],
             "legend": [t.get_text() for t in ax.get_legend().get_texts()]
             if ax.get_legend() else []}
            for ax in fig.axes if ax.get_visible()]
        return original(fig, path, **kw)

    canvas.save_figure = spy  # every figure module saves through canvas
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # e.g. "constrained_layout not applied ..."
            paths = figures.write_figures(run)
    finally:
        canvas.save_figure = original
    return run, paths, seen


def test_levels_are_small_multiples_one_panel_per_group(drawn):
    _, _, seen = drawn
    titles = [ax["title"] for ax in seen["levels.png"]]
    assert titles == [*BASELINES, "PPO-combined", "PPO-j_omega", "PPO-j_v"]
    combined = seen["levels.png"][3]
    assert combined["legend"] == [f"seed {k}" for k in range(5)]


def test_boxplots_pool_each_group_with_short_labels(drawn):
    _, _, seen = drawn
    panels = seen["boxplots.png"]
    assert panels[0]["title"] == "headline score"
    assert panels[0]["ticks"] == [*BASELINES, "PPO-combined", "PPO-j_omega", "PPO-j_v"]


def test_time_series_have_one_legend_entry_per_group(drawn):
    run, paths, seen = drawn
    assert {p.name for p in paths} >= {"theta_x.png", "levels.png", "boxplots.png"}
    assert seen["theta_x.png"][0]["legend"] == [*BASELINES, "PPO-combined", "PPO-j_omega",
                                               "PPO-j_v"]
    assert not list((run / "figures").glob("*.tmp"))


def test_short_labels():
    groups = {"ppo:models/ppo-j_v-seed0": "PPO-j_v"}
    assert canvas.short_label("ppo:models/ppo-j_v-seed0", groups) == "PPO-j_v"
    assert canvas.short_label("ppo:/a/b/other.zip") == "ppo:other.zip"
    assert canvas.short_label("rule:calibrated", groups) == "rule:calibrated"
