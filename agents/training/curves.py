"""Training curves of a run directory as a PNG: episode returns and validation."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _read(path: Path) -> dict[str, np.ndarray]:
    """A training CSV as columns."""
    from washenv.io import read_float_csv

    rows = read_float_csv(path)
    return {k: np.array([r[k] for r in rows]) for k in rows[0]} if rows else {}


def plot_curves(run: Path) -> Path:
    """Write ``run/curves.png`` from ``episodes.csv`` and ``validation.csv``."""
    from washenv.evaluation.report.canvas import new_figure, save_figure

    run = Path(run)
    episodes, validation = _read(run / "episodes.csv"), _read(run / "validation.csv")
    fig, axes = new_figure((10, 3.6), 1, 2)
    ax = axes[0, 0]
    if episodes:
        ax.plot(episodes["timesteps"], episodes["return"], ".", alpha=0.35, label="episode")
        k = max(1, len(episodes["return"]) // 10)
        smooth = np.convolve(episodes["return"], np.ones(k) / k, mode="valid")
        ax.plot(episodes["timesteps"][k - 1:], smooth, "-", label=f"mean of {k}")
        ax.legend()
    ax.set(xlabel="timesteps", ylabel="training episode return", title=run.parent.name)
    ax = axes[0, 1]
    if validation:
        ax.plot(validation["timesteps"], validation["return"], "o-", label="return")
        ax.set(ylabel="validation return")
        twin = ax.twinx()
        twin.plot(validation["timesteps"], validation["j_v_sum"], "s--", color="C3",
                  label="J_v summed")
        twin.set_ylabel("validation J_v summed (lower is better)")
        if "headline" in validation and np.isfinite(validation["headline"]).any():
            third = ax.twinx()
            third.spines["right"].set_position(("axes", 1.18))
            third.plot(validation["timesteps"], validation["headline"], "^:", color="C2",
                       label="headline")
            third.set_ylabel("validation headline score (lower is better)")
    ax.set(xlabel="timesteps", title="validation split (deterministic policy)")
    return save_figure(fig, run / "curves.png")
