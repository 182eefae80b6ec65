"""The headline score's rliable aggregates from summary.json, drawn with
``rliable.plot_utils``: ``iqm.png`` (IQM with stratified bootstrap CIs),
``probability_of_improvement.png`` (P(X < Y) of each policy or group against each
baseline) and ``performance_profile.png``.

rliable is imported inside the functions. Its ``plot_interval_estimates`` makes its own
pyplot figure (the one figure here not built on an Agg canvas): it is closed as soon as
it is saved.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from washenv.evaluation import canvas
from washenv.evaluation.canvas import (
    cycle_color,
    groups_by_policy,
    new_figure,
    ordered_unique,
    policy_colors,
    short_label,
)
from washenv.evaluation.schema import BASELINES


def read_summary(out_dir: Path) -> dict[str, Any]:
    """``out_dir/summary.json``, or {} when it is absent or unreadable (no figures)."""
    path = out_dir / "summary.json"
    if not path.is_file():
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _aggregate_entries(summary: Mapping[str, Any]) -> list[tuple[str, float, float, float]]:
    """(label, IQM, low, high) of the headline score: each group (seeds x loads) and each
    policy in no group (its episodes), best (lowest) first."""
    group_of = groups_by_policy(summary)
    out = []
    for label, g in (summary.get("groups") or {}).items():
        h = g.get("headline_iqm") if isinstance(g, Mapping) else None
        if isinstance(h, Mapping) and h.get("iqm") is not None:
            out.append((label, float(h["iqm"]), float(h["iqm_ci_low"]),
                        float(h["iqm_ci_high"])))
    for p, stats in (summary.get("policies") or {}).items():
        h = stats.get("headline") if isinstance(stats, Mapping) else None
        if p in group_of or not isinstance(h, Mapping) or h.get("iqm_ci_low") is None:
            continue
        out.append((short_label(p), float(h["iqm"]), float(h["iqm_ci_low"]),
                    float(h["iqm_ci_high"])))
    return sorted(out, key=lambda e: e[1])


def iqm_figure(summary: Mapping[str, Any], path: Path) -> Path | None:
    entries = _aggregate_entries(summary)
    if not entries:
        return None
    import matplotlib.pyplot as plt
    from rliable import plot_utils

    names = [e[0] for e in entries]
    points = {e[0]: np.array([e[1]]) for e in entries}
    intervals = {e[0]: np.array([[e[2]], [e[3]]]) for e in entries}
    colors = policy_colors(names)
    fig, axes = plot_utils.plot_interval_estimates(
        points, intervals, ["headline IQM (lower is better)"], algorithms=names[::-1],
        colors=colors, subfigure_width=5.0, row_height=0.42, xlabel_y_coordinate=-0.02,
        xlabel="headline score")
    try:
        ax = axes if not isinstance(axes, np.ndarray) else axes.ravel()[0]
        ax.tick_params(labelsize="medium")
        for label in ax.get_yticklabels():
            label.set_fontsize("medium")
        ax.title.set_fontsize("large")
        for text in fig.texts:  # rliable's x label, xx-large
            text.set_fontsize("medium")
        return canvas.save_figure(fig, path, bbox_inches="tight")
    finally:
        plt.close(fig)


def _poi_pairs(summary: Mapping[str, Any]) -> list[tuple[str, str, Mapping[str, Any]]]:
    """(X, baseline Y, P(X < Y) entry): the groups and the non-baseline policies in no
    group against each baseline; with none of those, the baselines against each other."""
    poi = summary.get("probability_of_improvement")
    if not isinstance(poi, Mapping):
        return []
    group_of = groups_by_policy(summary)
    groups = list((summary.get("groups") or {}).keys())
    xs = [x for x in poi if x in groups or (x not in group_of and x not in BASELINES)]
    if not xs:
        xs = [x for x in poi if x in BASELINES]
    return [(x, y, d) for x in xs for y, d in (poi.get(x) or {}).items()
            if isinstance(d, Mapping) and d.get("p") is not None]


def poi_figure(summary: Mapping[str, Any], path: Path) -> Path | None:
    pairs = _poi_pairs(summary)[:48]
    if not pairs:
        return None
    from rliable import plot_utils

    sep = " vs "
    estimates = {f"{short_label(x)}{sep}{y}": float(d["p"]) for x, y, d in pairs}
    intervals = {f"{short_label(x)}{sep}{y}": [float(d["ci_low"]), float(d["ci_high"])]
                 for x, y, d in pairs}
    xs = ordered_unique(x for x, _, _ in pairs)
    colors = [cycle_color(xs.index(x)) for x, _, _ in pairs]
    fig, axes = new_figure((7.0, 0.32 * len(pairs) + 1.4), layout=None)
    ax = axes[0, 0]
    plot_utils.plot_probability_of_improvement(
        estimates, intervals, pair_separator=sep, ax=ax, colors=colors,
        xticks=[0.0, 0.25, 0.5, 0.75, 1.0], xlabel="P(X < Y): X's headline lower (better)",
        left_ylabel="X", right_ylabel="baseline Y", ticklabelsize="small",
        labelsize="medium")
    ax.set_xlim(-0.02, 1.02)
    ax.axvline(0.5, color="0.5", lw=0.8, ls=":")
    return canvas.save_figure(fig, path, bbox_inches="tight")


def profile_figure(summary: Mapping[str, Any], path: Path) -> Path | None:
    prof = summary.get("performance_profile")
    if not isinstance(prof, Mapping) or not prof.get("profiles"):
        return None
    from rliable import plot_utils

    tau = np.asarray(prof["tau"], dtype=float)
    names = list(prof["profiles"])
    profiles = {short_label(n): np.asarray(v["fraction"]) for n, v in prof["profiles"].items()}
    cis = {short_label(n): (np.asarray(v["ci_low"]), np.asarray(v["ci_high"]))
           for n, v in prof["profiles"].items()}
    colors = policy_colors([short_label(n) for n in names])
    fig, axes = new_figure((8.0, 4.4))
    ax = axes[0, 0]
    plot_utils.plot_performance_profiles(
        profiles, tau, performance_profile_cis=cis, ax=ax, colors=colors, alpha=0.07,
        xlabel=r"headline score threshold $\tau$",
        ylabel=r"fraction of runs x loads with headline $< \tau$",
        labelsize="medium", ticklabelsize="small")
    if prof.get("tau_scale") == "log":
        ax.set_xscale("log")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="x-small",
              borderaxespad=0.0)
    return canvas.save_figure(fig, path)


def write_aggregate_figures(out_dir: Path | str,
                            summary: Mapping[str, Any] | None = None) -> list[Path]:
    """``iqm.png``, ``probability_of_improvement.png`` and ``performance_profile.png``
    from ``out_dir/summary.json`` (those its content allows)."""
    out_dir = Path(out_dir)
    summary = read_summary(out_dir) if summary is None else summary
    fig_dir = out_dir / "figures"
    written = [iqm_figure(summary, fig_dir / "iqm.png"),
               poi_figure(summary, fig_dir / "probability_of_improvement.png"),
               profile_figure(summary, fig_dir / "performance_profile.png")]
    return [p for p in written if p is not None]
