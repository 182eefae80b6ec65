"""The learning curves: each committed CSV is what the committed exports and validation
results give, its figure draws exactly the CSV's series, and the scale puts the
reference at 0 and the oracle at 100."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from washenv_agents.training.learning_curves import (  # noqa: E402
    TASKS,
    Scale,
    curve_rows,
    curve_series,
    plot_learning_curves,
    read_csv,
    split_scale,
    task_sources,
    validation_curve,
    write_csv,
)

ROOT = Path(__file__).resolve().parents[2]
CURVES = ROOT / "docs" / "results" / "learning-curves"
COMMITTED = [t for t, (_, _, stem) in TASKS.items() if t == "SpinCycle-v0"
             or (CURVES / f"{stem}.csv").is_file()]


@pytest.mark.parametrize("task", COMMITTED)
def test_a_committed_curve_csv_is_what_the_committed_exports_give(task: str):
    _, split, stem = TASKS[task]
    scale, baselines = split_scale(ROOT / "docs" / "results" / split / "summary.json")
    rows = curve_rows(task_sources(task, ROOT / "models", []), scale, baselines)
    committed = read_csv(CURVES / f"{stem}.csv")
    learners = [r for r in committed if r["kind"] == "learner"]
    expected = [r for r in rows if r["kind"] == "learner"]
    # a study in progress may add runs that are not shipped yet: every shipped point is there
    assert {(r["name"], r["seed"]) for r in expected} <= {(r["name"], r["seed"])
                                                         for r in learners}
    by_key = {(r["name"], r["seed"], r["timesteps"]): r for r in learners}
    for r in expected:
        c = by_key[(r["name"], r["seed"], r["timesteps"])]
        assert c["headline"] == pytest.approx(r["headline"], rel=1e-12)
        assert c["normalised"] == pytest.approx(r["normalised"], rel=1e-9, abs=1e-9)
    levels = {r["name"]: r["normalised"] for r in committed if r["kind"] != "learner"}
    assert levels["oracle"] == pytest.approx(100.0)
    if scale.reference in levels:
        assert levels[scale.reference] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("task", COMMITTED)
def test_an_exports_curve_covers_its_runs_whole_budget(task: str):
    # not only the steps up to the checkpoint the export was chosen at: a seed chosen
    # early would otherwise end its learner's curve there
    for seeds in task_sources(task, ROOT / "models", []).values():
        for export in seeds.values():
            meta = json.loads((export / "model.json").read_text())
            curve = validation_curve(export)
            assert curve[-1]["timesteps"] == meta["run"]["timesteps"] >= meta["timesteps"]
            assert [v["timesteps"] for v in curve[:len(meta["validation"])]] == [
                v["timesteps"] for v in meta["validation"]]


def test_an_exports_validation_csv_without_its_columns_is_refused_by_name(tmp_path: Path):
    (tmp_path / "validation.csv").write_text("steps,score\n10,1.0\n")
    with pytest.raises(ValueError, match="validation.csv: needs the columns timesteps and "
                                         "headline"):
        validation_curve(tmp_path)


@pytest.mark.parametrize("task", COMMITTED)
def test_a_committed_figure_draws_its_csvs_series(task: str):
    stem = TASKS[task][2]
    csv_path = CURVES / f"{stem}.csv"
    assert (CURVES / f"{stem}.png").is_file()
    series = curve_series(read_csv(csv_path))
    fig = plot_learning_curves(csv_path, task)
    ax = fig.axes[0]
    drawn = {line.get_label(): line for line in ax.get_lines()}
    for name, s in series.items():
        if s["kind"] == "learner":
            line = next(v for k, v in drawn.items() if k.startswith(f"{name} (IQM"))
            np.testing.assert_array_equal(line.get_xdata(), s["timesteps"])
            np.testing.assert_array_equal(line.get_ydata(), s["iqm"])
        elif name in drawn:
            assert drawn[name].get_ydata()[0] == s["normalised"]


@pytest.mark.parametrize("task", COMMITTED)
def test_a_committed_figure_is_its_csv_redrawn(task: str, tmp_path: Path):
    """The committed PNG is the figure its CSV draws now (pixel for pixel, up to a
    renderer's antialiasing): a CSV committed without its figure, or the reverse, fails."""
    import matplotlib.image as mpimg

    _, split, stem = TASKS[task]
    png = tmp_path / f"{stem}.png"
    plot_learning_curves(CURVES / f"{stem}.csv", f"{task}: the {split} split during training",
                         png)
    new, committed = mpimg.imread(png), mpimg.imread(CURVES / f"{stem}.png")
    assert new.shape == committed.shape
    # One seed's point moved by 0.5 on the scale changes about 450 pixels by more than 0.1
    differing = int((np.abs(new - committed).max(axis=2) > 0.1).sum())
    assert differing <= 20, f"{differing} pixels differ from the CSV's figure"


def test_the_curve_is_the_iqm_over_seeds_with_a_bootstrap_band(tmp_path: Path):
    scale = Scale("uncontrolled", 10.0, 5.0)
    runs = {}
    for seed, finals in enumerate((6.0, 7.0, 8.0)):
        d = tmp_path / f"seed{seed}"
        d.mkdir()
        validation = [{"timesteps": 100, "headline": 10.0},
                      {"timesteps": 200, "headline": finals}]
        (d / "run.json").write_text(json.dumps({"validation": validation}))
        runs[seed] = d
    rows = curve_rows({"x": runs}, scale, {"uncontrolled": 10.0, "oracle": 5.0})
    path = write_csv(rows, tmp_path / "c.csv")
    s = curve_series(read_csv(path))
    assert s["x"]["timesteps"] == [100, 200]
    assert s["x"]["iqm"] == pytest.approx([0.0, 60.0])  # 80, 60, 40: the middle three
    assert s["x"]["ci_low"][1] <= 60.0 <= s["x"]["ci_high"][1]
    assert s["x"]["ci_low"][0] == s["x"]["ci_high"][0] == pytest.approx(0.0)
    assert s["oracle"]["normalised"] == pytest.approx(100.0)
    assert s["uncontrolled"]["normalised"] == pytest.approx(0.0)
    with pytest.raises(ValueError, match="does not score above the oracle"):
        Scale("uncontrolled", 5.0, 5.0)
