"""Figures of an evaluation directory from its episodes.csv and summary.json: the
dispatcher that writes them all, the per-metric boxplots and rliable's aggregates.

Figures of an evaluation directory, in the manner of the paper's Figures 7-19.

:func:`write_figures` reads ``DIR/traces/*.npz`` (and ``DIR/episodes.csv``) and writes
PNGs to ``DIR/figures/``:

* ``theta_<axis>.png``, ``alpha_<axis>.png`` (axis x, y, z): each policy's trace against
  ``uncontrolled`` over time, for one load (the first recorded one) and seed 0, like the
  paper's Figures 7-18 (which show controlled and uncontrolled in separate figures);
* ``omega_walk.png``: omega_walk over time per policy, paper-style and measured (two
  panels), like Figure 19;
* ``levels.png``: the damper level over time, small multiples: one panel per policy
  group (a baseline, or the seeds of one learned config overlaid);
* ``boxplots.png``: each metric of episodes.csv across stable episodes, one box per
  policy group (a learned config's seeds pooled), with short labels;
* ``adaptation.png``: each learned group's level against drum speed on four loads spread
  over the set's unbalance, beside the tuned schedule (does the policy adapt?);
* ``spin_decisions.png`` (SpinControl): each policy's top speed and redistributions
  against the load's true unbalance, the oracle's beside them;
* ``iqm.png``, ``probability_of_improvement.png``, ``performance_profile.png``: the
  headline score's rliable aggregates from summary.json (IQM with stratified bootstrap
  CIs, P(X < Y) of each policy or group against each baseline, performance profiles),
  drawn with ``rliable.plot_utils``.

Groups come from ``summary.json`` (``groups``: the ``ppo:DIR`` exports of one training
config); the time-series figures draw a group's seeds in one colour with one legend
entry. The figures themselves are drawn in :mod:`~washenv.evaluation.report.trace_figures`,
:mod:`~washenv.evaluation.report.figures` and :mod:`~washenv.evaluation.report.figures`;
matplotlib (and rliable) are imported only when one is drawn, so importing this module
(and ``washenv``) stays light.

The figure drawn from episodes.csv: each metric across the stable episodes, one box
per policy group (``boxplots.png``).

The headline score's rliable aggregates from summary.json, drawn with
``rliable.plot_utils``: ``iqm.png`` (IQM with stratified bootstrap CIs),
``probability_of_improvement.png`` (P(X < Y) of each policy or group against each
baseline) and ``performance_profile.png``.

rliable is imported inside the functions. Its ``plot_interval_estimates`` makes its own
pyplot figure (the one figure here not built on an Agg canvas): it is closed as soon as
it is saved.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from washenv.evaluation.report import canvas
from washenv.evaluation.report.canvas import (
    cycle_color,
    groups_by_policy,
    new_figure,
    ordered_unique,
    policy_colors,
    short_label,
)
from washenv.evaluation.report.decision_figures import (
    adaptation_figure,
    load_unbalance,
    spin_decisions_figure,
)
from washenv.evaluation.report.trace_figures import (
    AXES,
    levels_figure,
    load_trace,
    omega_figure,
    select_traces,
    signal_figure,
)
from washenv.evaluation.run.schema import BASELINES, finite_number, is_unstable, read_episodes


def write_figures(out_dir: Path | str) -> list[Path]:
    """Write the evaluation figures of ``out_dir`` to ``out_dir/figures/``.

    Returns the paths written (see the module docstring for the list). Returns [] and
    writes nothing when ``out_dir/traces/`` holds no ``*.npz``.
    """
    out_dir = Path(out_dir)
    trace_paths = sorted((out_dir / "traces").glob("*.npz"))
    if not trace_paths:
        return []
    traces = [load_trace(p) for p in trace_paths]
    episodes = read_episodes(out_dir / "episodes.csv", parse=False)
    summary = read_summary(out_dir)
    group_of = groups_by_policy(summary)
    load, sel = select_traces(traces, episodes)
    fig_dir = out_dir / "figures"
    written: list[Path | None] = []
    for key, kind, unit in (("theta_deg", "theta", "deg"), ("alpha_dps2", "alpha", "deg/s$^2$")):
        for col, axis in enumerate(AXES):
            signal = f"{kind}_{axis}"
            written.append(signal_figure(sel, load, key, col, signal, unit,
                                         fig_dir / f"{signal}.png", group_of))
    written.append(omega_figure(sel, load, fig_dir / "omega_walk.png", group_of))
    written.append(levels_figure(sel, load, fig_dir / "levels.png", group_of))
    written.append(boxplots_figure(episodes, fig_dir / "boxplots.png", group_of))
    written.append(adaptation_figure(traces, load_unbalance(out_dir), group_of,
                                     fig_dir / "adaptation.png", title=out_dir.name))
    written.append(spin_decisions_figure(episodes, fig_dir / "spin_decisions.png", group_of,
                                         (summary.get("oracle") or {}).get("choices")))
    written += write_aggregate_figures(out_dir, summary)
    return [p for p in written if p is not None]


#: episodes.csv columns drawn in boxplots.png -> panel title.
BOXPLOT_METRICS: dict[str, str] = {
    "headline": "headline score",
    "floor_force_rms_n": "floor force RMS (N)",
    "strike_impulse_ns": "strike impulse (N s)",
    "imu_acc_rms_ms2": "IMU accel RMS (m/s$^2$)",
    "J_v_theta_x": "J_v theta_x (deg)",
    "J_v_theta_y": "J_v theta_y (deg)",
    "J_v_theta_z": "J_v theta_z (deg)",
    "J_v_alpha_x": "J_v alpha_x (deg/s$^2$)",
    "J_v_alpha_y": "J_v alpha_y (deg/s$^2$)",
    "J_v_alpha_z": "J_v alpha_z (deg/s$^2$)",
    "J_omega_paper_rpm": "J_omega paper-style (rpm)",
    "J_omega_measured_rpm": "J_omega measured (rpm)",
    "slip_mm": "slip (mm)",
    "drift_mm": "drift (mm)",
    "lift_off_s": "lift-off (s)",
    "max_excursion_mm": "max excursion (mm)",
}


def boxplots_figure(episodes: Sequence[dict[str, str]], path: Path,
                    group_of: Mapping[str, str] | None = None) -> Path | None:
    """One box per policy group: a learned config's seeds pooled."""
    stable = [r for r in episodes if not is_unstable(r)]
    if not stable:
        return None
    group_of = group_of or {}
    policies = ordered_unique(short_label(r.get("policy", ""), group_of) for r in stable)
    panels: list[tuple[str, list[np.ndarray]]] = []
    for metric, title in BOXPLOT_METRICS.items():
        data = []
        for p in policies:
            vals = []
            for r in stable:
                if short_label(r.get("policy", ""), group_of) != p:
                    continue
                if (v := finite_number(r.get(metric))) is not None:
                    vals.append(v)
            data.append(np.asarray(vals, dtype=float))
        if any(d.size for d in data):
            panels.append((title, data))
    if not panels:
        return None
    ncols = min(4, len(panels))
    nrows = math.ceil(len(panels) / ncols)
    width = max(2.6, 0.38 * len(policies) + 1.2)
    label_room = 0.09 * max(len(p) for p in policies)  # rotated tick labels (inches)
    fig, axes = new_figure((width * ncols, (2.4 + label_room) * nrows + 0.4), nrows, ncols)
    flat = list(axes.ravel())
    positions = np.arange(1, len(policies) + 1)
    for ax, (title, data) in zip(flat, panels, strict=False):
        keep = [i for i, d in enumerate(data) if d.size]
        ax.boxplot([data[i] for i in keep], positions=positions[keep], widths=0.6,
                   showfliers=True)
        ax.set_xticks(positions, policies, rotation=40, ha="right", fontsize="x-small")
        ax.set_xlim(0.4, len(policies) + 0.6)
        ax.set_title(title, fontsize="small")
        ax.tick_params(axis="y", labelsize="x-small")
        ax.grid(True, axis="y", alpha=0.3)
    for ax in flat[len(panels):]:
        ax.set_visible(False)
    fig.suptitle(f"per-episode metrics, stable episodes ({len(stable)} of {len(episodes)})",
                 fontsize="medium")
    return canvas.save_figure(fig, path)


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
