"""The figure drawn from episodes.csv: each metric across the stable episodes, one box
per policy group (``boxplots.png``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from washenv.evaluation import canvas
from washenv.evaluation.canvas import new_figure, ordered_unique, short_label
from washenv.evaluation.schema import finite_number, is_unstable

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
