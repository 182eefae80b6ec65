"""Learning curves on the normalised scale: each learner's validation score against env
steps, the IQM over its training seeds with a 95 % bootstrap band, beside the classical
baselines and the oracle as lines.

The validation score of a run is its deterministic policy's mean headline over the
validation split, at every validation of its budget (``run.json``'s ``validation`` list,
or the ``validation.csv`` shipped beside an export). It
is normalised on the split's means, 100 · (J̄_ref − J) / (J̄_ref − J̄_oracle), with J̄_ref
and J̄_oracle the task's no-control reference and the privileged oracle on the same split
(``docs/results/<validation split>/summary.json``): the runs validate on other seeds
than the harness's evaluation, so their loads are not paired with the oracle's and the
normalisation is of means, not per load (the held-out tables normalise per load).

One CSV per task holds every point (``kind``: learner, baseline or oracle); the figure is
drawn from the CSV alone (:func:`curve_series`), so the committed CSV regenerates it.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

COLUMNS = ("kind", "name", "seed", "timesteps", "headline", "normalised")
N_BOOT = 2000
BOOT_SEED = 2468
#: The figure's lowest normalised score: a baseline below it is named, not drawn.
FLOOR = -150.0


@dataclass(frozen=True)
class Scale:
    """The normalisation of a validation split: its reference's and oracle's means."""

    reference: str
    reference_mean: float
    oracle_mean: float

    def __post_init__(self) -> None:
        if not self.reference_mean - self.oracle_mean > 0.0:
            raise ValueError(f"the reference {self.reference!r} ({self.reference_mean}) does "
                             f"not score above the oracle ({self.oracle_mean}): no scale")

    def normalise(self, headline: float) -> float:
        return 100.0 * (self.reference_mean - headline) / (self.reference_mean
                                                           - self.oracle_mean)


def split_scale(summary_path: Path) -> tuple[Scale, dict[str, float]]:
    """The scale of a validation split from its summary.json, and every baseline's mean
    headline there (the oracle's included)."""
    from washenv.evaluation.run.schema import BASELINES

    summary = json.loads(Path(summary_path).read_text())
    norm = summary.get("normalized")
    policies = summary.get("policies") or {}
    if not isinstance(norm, Mapping) or "oracle" not in policies:
        raise ValueError(f"{summary_path}: no normalised score (the run needs its task's "
                         "reference and the oracle)")
    means = {p: float(policies[p]["headline"]["mean"]) for p in (*BASELINES, "oracle")
             if p in policies}
    return Scale(str(norm["reference"]), float(norm["reference_mean"]), means["oracle"]), means


def validation_curve(source: Path) -> list[dict[str, Any]]:
    """A run's validation points over its whole budget: from ``run.json`` (a run
    directory), or from an export's ``validation.csv`` (the run's curve, shipped beside
    it), not its ``model.json``, whose curve stops at the checkpoint the export was chosen
    at (a curve cut there would end each learner at its earliest-chosen seed)."""
    source = Path(source)
    if (source / "run.json").is_file():
        return [dict(v) for v in json.loads((source / "run.json").read_text())
                .get("validation") or []]
    if (source / "validation.csv").is_file():
        with (source / "validation.csv").open(newline="") as f:
            reader = csv.DictReader(f)
            if not {"timesteps", "headline"} <= set(reader.fieldnames or ()):
                raise ValueError(f"{source / 'validation.csv'}: needs the columns timesteps "
                                 f"and headline (it has {reader.fieldnames})")
            return [{k: int(float(v)) if k == "timesteps" else float(v) for k, v in r.items()}
                    for r in reader]
    if (source / "model.json").is_file():
        return [dict(v) for v in json.loads((source / "model.json").read_text())
                .get("validation") or []]
    raise ValueError(f"{source}: neither run.json nor model.json: not a run or an export")


def curve_rows(learners: Mapping[str, Mapping[int, Path]], scale: Scale,
               baselines: Mapping[str, float]) -> list[dict[str, Any]]:
    """The CSV's rows: every validation point of every learner's seeds, then each baseline
    and the oracle (no seed, no timesteps)."""
    rows: list[dict[str, Any]] = []
    for name, seeds in learners.items():
        for seed, source in sorted(seeds.items()):
            for v in validation_curve(source):
                h = float(v["headline"])
                rows.append({"kind": "learner", "name": name, "seed": int(seed),
                             "timesteps": int(v["timesteps"]), "headline": h,
                             "normalised": scale.normalise(h) if math.isfinite(h) else h})
    for name, mean in baselines.items():
        rows.append({"kind": "oracle" if name == "oracle" else "baseline", "name": name,
                     "seed": "", "timesteps": "", "headline": mean,
                     "normalised": scale.normalise(mean)})
    return rows


def write_csv(rows: Iterable[Mapping[str, Any]], path: Path) -> Path:
    from washenv.io import atomic_write_text, rows_to_csv

    atomic_write_text(Path(path), rows_to_csv(list(rows), COLUMNS))
    return Path(path)


def read_csv(path: Path) -> list[dict[str, Any]]:
    with Path(path).open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or set(rows[0]) != set(COLUMNS):
        raise ValueError(f"{path}: a learning-curve CSV has the columns {list(COLUMNS)}")
    out = []
    for r in rows:
        out.append({"kind": r["kind"], "name": r["name"],
                    "seed": int(r["seed"]) if r["seed"] else None,
                    "timesteps": int(r["timesteps"]) if r["timesteps"] else None,
                    "headline": float(r["headline"]), "normalised": float(r["normalised"])})
    return out


def curve_series(rows: Iterable[Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """learner -> its curve: the validation steps its seeds share, the IQM over seeds of
    the normalised score there and a 95 % percentile bootstrap over seeds (a point where
    a seed failed, inf, is left out); baselines and the oracle -> their level."""
    from washenv.evaluation.stats.estimators import iqm, iqm_rows, stream

    by_learner: dict[str, dict[int, dict[int, float]]] = {}
    levels: dict[str, dict[str, Any]] = {}
    for r in rows:
        if r["kind"] == "learner":
            by_learner.setdefault(r["name"], {}).setdefault(int(r["seed"]), {})[
                int(r["timesteps"])] = float(r["normalised"])
        else:
            levels[r["name"]] = {"kind": r["kind"], "normalised": float(r["normalised"])}
    out: dict[str, dict[str, Any]] = {}
    for name, seeds in by_learner.items():
        steps = sorted(set.intersection(*(set(s) for s in seeds.values())))
        x, y, lo, hi = [], [], [], []
        rng = stream(BOOT_SEED, "curve", name)
        for t in steps:
            values = np.array([s[t] for s in seeds.values()])
            values = values[np.isfinite(values)]
            if values.size == 0:
                continue
            idx = rng.integers(0, values.size, size=(N_BOOT, values.size))
            boot = iqm_rows(values[idx])
            x.append(t)
            y.append(iqm(values))
            lo.append(float(np.quantile(boot, 0.025)))
            hi.append(float(np.quantile(boot, 0.975)))
        out[name] = {"kind": "learner", "timesteps": x, "iqm": y, "ci_low": lo, "ci_high": hi,
                     "n_seeds": len(seeds)}
    return out | levels


def plot_learning_curves(csv_path: Path, title: str, png: Path | None = None) -> Any:
    """The figure of a curve CSV (returned; written to ``png`` when given)."""
    from washenv.evaluation.report.canvas import new_figure, save_figure

    series = curve_series(read_csv(csv_path))
    fig, axes = new_figure((8.5, 5.4), 1, 1)
    ax = axes[0, 0]
    learners = [n for n, s in series.items() if s["kind"] == "learner"]
    for i, name in enumerate(learners):
        s = series[name]
        ax.plot(s["timesteps"], s["iqm"], "o-", color=f"C{i}",
                label=f"{name} (IQM of {s['n_seeds']} seed{'s' * (s['n_seeds'] > 1)})")
        ax.fill_between(s["timesteps"], s["ci_low"], s["ci_high"], color=f"C{i}", alpha=0.2)
    lows = [v for n in learners for v in series[n]["ci_low"]]
    floor = max(FLOOR, min([-10.0, *lows]))
    others = [n for n, s in series.items() if s["kind"] != "learner"]
    off_scale = []
    for j, name in enumerate(others):
        level = series[name]["normalised"]
        if level < floor:  # a walking baseline (SpinControl's full: about -1,800)
            off_scale.append(f"{name} {level:.0f}")
            continue
        style = {"color": "k", "ls": "-"} if name == "oracle" else {
            "color": f"C{len(learners) + j}", "ls": "--"}
        ax.axhline(level, lw=1.2, label=name, **style)
    ax.set_ylim(floor, 105.0)
    if off_scale:
        ax.text(0.01, 0.01, "below the axis: " + ", ".join(off_scale), fontsize=7,
                transform=ax.transAxes)
    # The means over the split, normalised: a baseline's rare failures pull its level
    # down here, where the held-out tables' per-load IQM trims them.
    ax.set(xlabel="env steps", ylabel="normalised mean validation score\n(0 reference, "
           "100 oracle)", title=title)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=4)
    if png is not None:
        save_figure(fig, Path(png))
    return fig


#: task -> (its env id, its validation split, the file stem of its CSV and figure)
TASKS = {"SpinCycle-v0": ("washenv/SpinCycle-v0", "validation", "spin-cycle"),
         "SpinControl-v1": ("washenv/SpinControl-v1", "spin-validation", "spin-control")}


def task_sources(task: str, models: Path, runs: Iterable[Path]) -> dict[str, dict[int, Path]]:
    """config name -> seed -> the export or run directory of each learner of ``task``:
    the shipped exports, then the runs (which replace an export of the same seed)."""
    env_id = TASKS[task][0]
    out: dict[str, dict[int, Path]] = {}

    def add(directory: Path, meta_file: str) -> None:
        meta = json.loads((directory / meta_file).read_text())
        config = meta.get("config") or {}
        if config.get("env_id", "washenv/SpinCycle-v0") != env_id or not meta.get("validation"):
            return
        out.setdefault(str(config["name"]), {})[int(meta["seed"])] = directory

    for d in sorted(Path(models).glob("*/model.json")):
        add(d.parent, "model.json")
    for root in runs:
        for d in sorted(Path(root).glob("*/seed*/run.json")):
            add(d.parent, "run.json")
    return dict(sorted(out.items()))


def write_task_curves(task: str, models: Path, runs: Iterable[Path], results: Path,
                      out: Path) -> tuple[Path, Path]:
    """Write ``out/<task>.csv`` and its figure ``out/<task>.png``."""
    if task not in TASKS:
        raise ValueError(f"task = {task!r}: allowed {list(TASKS)}")
    _, split, stem = TASKS[task]
    summary = Path(results) / split / "summary.json"
    if not summary.is_file():
        raise ValueError(f"{summary}: missing; evaluate the baselines and the oracle on "
                         f"{split} first (it gives the curves their scale)")
    scale, baselines = split_scale(summary)
    learners = task_sources(task, models, runs)
    if not learners:
        raise ValueError(f"{task}: no learner with a validation curve in {models} or the runs")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    csv_path = write_csv(curve_rows(learners, scale, baselines), out / f"{stem}.csv")
    png = out / f"{stem}.png"
    plot_learning_curves(csv_path, f"{task}: the {split} split during training", png)
    return csv_path, png
