"""Figures of an evaluation directory, in the manner of the paper's Figures 7-19.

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
* ``iqm.png``, ``probability_of_improvement.png``, ``performance_profile.png``: the
  headline score's rliable aggregates from summary.json (IQM with stratified bootstrap
  CIs, P(X < Y) of each policy or group against each baseline, performance profiles),
  drawn with ``rliable.plot_utils``.

Groups come from ``summary.json`` (``groups``: the ``ppo:DIR`` exports of one training
config); the time-series figures draw a group's seeds in one colour with one legend
entry. :func:`plot_trace` draws one or more traces in a 4-panel figure (``washenv
rollout --plot``).

matplotlib (and rliable) are imported inside the functions, so importing this module
(and ``washenv``) stays light. Figures are built as :class:`matplotlib.figure.Figure`
with an Agg canvas, not through pyplot, so nothing accumulates in pyplot's figure list;
the one exception is rliable's ``plot_interval_estimates``, which makes its own pyplot
figure: it is closed as soon as it is saved.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["BOXPLOT_METRICS", "load_trace", "plot_trace", "short_label", "write_figures"]

AXES = ("x", "y", "z")
UNCONTROLLED = "uncontrolled"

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

#: The paper's figure numbers (controlled, uncontrolled) of each signal.
PAPER_FIGURES: dict[str, tuple[int, int]] = {
    "theta_x": (7, 8), "theta_y": (9, 10), "theta_z": (11, 12),
    "alpha_x": (13, 14), "alpha_y": (15, 16), "alpha_z": (17, 18),
}

_TRACE_KEYS = ("t", "level", "drum_rpm", "theta_deg", "alpha_dps2",
               "omega_walk_paper_rpm", "omega_walk_measured_rpm", "slip_mm")


# --------------------------------------------------------------------------- inputs


def _str0(a: Any) -> str:
    arr = np.asarray(a)
    return str(arr.item() if arr.ndim == 0 else arr.ravel()[0])


def load_trace(path: Path | str) -> dict[str, Any]:
    """Load one trace npz into a dict of arrays plus ``policy``, ``load`` (str) and
    ``seed`` (int or None, from the file name ``<slug>__<load>__<seed>.npz`` or a
    ``seed`` array).

    ``theta_deg`` and ``alpha_dps2`` come back as (n, 3), ``level`` as (n, 2). Missing
    arrays are simply absent from the dict. Raises FileNotFoundError for a missing file.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such trace file")
    out: dict[str, Any] = {"path": path}
    with np.load(path, allow_pickle=False) as z:
        for k in _TRACE_KEYS:
            if k in z.files:
                out[k] = np.asarray(z[k], dtype=float)
        parts = path.stem.split("__")
        out["policy"] = _str0(z["policy"]) if "policy" in z.files else parts[0]
        out["load"] = (_str0(z["load"]) if "load" in z.files
                       else (parts[1] if len(parts) >= 3 else ""))
        seed: int | None = None
        if "seed" in z.files:
            try:
                seed = int(np.asarray(z["seed"]).item())
            except (TypeError, ValueError):
                seed = None
        if seed is None and len(parts) >= 3:
            try:
                seed = int(parts[-1])
            except ValueError:
                seed = None
        out["seed"] = seed
    for k in ("theta_deg", "alpha_dps2", "level"):
        if k in out and out[k].ndim == 1:
            out[k] = out[k].reshape(-1, 1)
    if "t" not in out:
        n = next((len(out[k]) for k in _TRACE_KEYS if k in out), 0)
        out["t"] = np.arange(n, dtype=float)
    return out


def _read_episodes(out_dir: Path) -> list[dict[str, str]]:
    path = out_dir / "episodes.csv"
    if not path.is_file():
        return []
    with path.open(encoding="utf-8", newline="") as fh:
        return list(csv.DictReader(fh))


def _read_summary(out_dir: Path) -> dict[str, Any]:
    path = out_dir / "summary.json"
    if not path.is_file():
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _group_of(summary: Mapping[str, Any]) -> dict[str, str]:
    """policy -> its group label (``PPO-<config>``) for the learned policies in groups."""
    groups = summary.get("groups")
    if not isinstance(groups, Mapping):
        return {}
    return {m: label for label, g in groups.items() if isinstance(g, Mapping)
            for m in g.get("policies", []) if isinstance(m, str)}


def short_label(policy: str, group_of: Mapping[str, str] | None = None) -> str:
    """A policy's label in figures: its group's (``PPO-j_v``), ``ppo:NAME`` for a model
    path in no group, else the spec itself."""
    if group_of and policy in group_of:
        return group_of[policy]
    if policy.startswith("ppo:"):
        return "ppo:" + Path(policy[4:]).name
    return policy


def _ordered_unique(items: Iterable[str]) -> list[str]:
    seen: dict[str, None] = {}
    for i in items:
        seen.setdefault(i, None)
    return list(seen)


def _select_traces(traces: Sequence[dict[str, Any]],
                   episodes: Sequence[dict[str, str]]) -> tuple[str, list[dict[str, Any]]]:
    """The chosen load (the first load of the run with a recorded trace) and, for it,
    one trace per policy (seed 0, else the lowest seed), ``uncontrolled`` first, then
    in the policies' order of episodes.csv (else of the file names)."""
    trace_loads = _ordered_unique(tr["load"] for tr in traces)
    run_loads = _ordered_unique(r.get("load", "") for r in episodes)
    loads = [ld for ld in run_loads if ld in trace_loads] + \
        [ld for ld in trace_loads if ld not in run_loads]
    load = loads[0]
    order = _ordered_unique([r.get("policy", "") for r in episodes] +
                            [tr["policy"] for tr in traces])
    chosen: dict[str, dict[str, Any]] = {}
    for tr in traces:
        if tr["load"] != load:
            continue
        best = chosen.get(tr["policy"])
        key = (tr["seed"] != 0, tr["seed"] if tr["seed"] is not None else math.inf)
        if best is None or key < (best["seed"] != 0,
                                  best["seed"] if best["seed"] is not None else math.inf):
            chosen[tr["policy"]] = tr
    policies = sorted(chosen, key=lambda p: (p != UNCONTROLLED, order.index(p)))
    return load, [chosen[p] for p in policies]


# --------------------------------------------------------------------------- drawing


def new_figure(figsize: tuple[float, float], nrows: int = 1, ncols: int = 1,
               layout: Any = "constrained", **kw: Any) -> tuple[Any, Any]:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout=layout)
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axes


def save_figure(fig: Any, path: Path, **savefig: Any) -> Path:
    """A PNG written atomically: a reader never sees half an image."""
    import io

    from washenv.io import atomic_write_bytes

    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=110, **savefig)
    finally:
        fig.clear()
    atomic_write_bytes(path, buf.getvalue())
    return path


#: The colour cycle without its grey (C7), which is uncontrolled's.
_CYCLE = ("C0", "C1", "C2", "C3", "C4", "C5", "C6", "C8", "C9")


def _color(index: int) -> str:
    return _CYCLE[index % len(_CYCLE)]


def _colors(names: Sequence[str]) -> dict[str, str]:
    """Uncontrolled grey, the others through the cycle in order."""
    out, k = {}, 0
    for n in names:
        if n == UNCONTROLLED:
            out[n] = "0.55"
        else:
            out[n] = _color(k)
            k += 1
    return out


def _style(policy: str, index: int) -> dict[str, Any]:
    """Uncontrolled in grey behind, the others in the colour cycle on top (``index``
    counts the policies other than uncontrolled)."""
    if policy == UNCONTROLLED:
        return {"color": "0.55", "lw": 1.0, "zorder": 1}
    return {"color": _color(index), "lw": 1.0, "zorder": 2, "alpha": 0.9}


def _indexed(traces: Sequence[dict[str, Any]], group_of: Mapping[str, str] | None = None
             ) -> list[tuple[int, dict[str, Any], str | None]]:
    """Triples (colour index, trace, legend label or None): the index counts the controlled
    policy groups, so a learned config's seeds share one colour and one legend entry."""
    out: list[tuple[int, dict[str, Any], str | None]] = []
    index: dict[str, int] = {}
    for tr in traces:
        label = short_label(tr["policy"], group_of)
        first = label not in index
        if first:
            index[label] = len([k for k in index if k != UNCONTROLLED])
        out.append((index[label], tr, label if first else None))
    return out


def _entry_style(policy: str, index: int, grouped: bool) -> dict[str, Any]:
    st = _style(policy, index)
    if grouped:
        st.update(lw=0.8, alpha=0.55)
    return st


def _legend(ax: Any, n: int) -> None:
    """A legend beside the axes when it is long (it would cover the traces), inside else."""
    if n > 6:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="x-small",
                  borderaxespad=0.0)
    else:
        ax.legend(loc="upper right", fontsize="small")


def _signal_figure(sel: Sequence[dict[str, Any]], load: str, key: str, col: int,
                   signal: str, unit: str, path: Path,
                   group_of: Mapping[str, str] | None = None) -> Path | None:
    have = [tr for tr in sel if key in tr and tr[key].shape[-1] > col]
    if not have:
        return None
    fig, axes = new_figure((9.5, 3.8))
    ax = axes[0, 0]
    group_of = group_of or {}
    n = 0
    for i, tr, label in _indexed(have, group_of):
        n += label is not None
        ax.plot(tr["t"][: len(tr[key])], tr[key][:, col], label=label,
                **_entry_style(tr["policy"], i, tr["policy"] in group_of))
    c, u = PAPER_FIGURES[signal]
    seeds = sorted({str(tr["seed"]) for tr in have})
    ax.set_title(f"{signal}, load {load}, seed {', '.join(seeds)} (cf. paper Fig. {c}-{u})")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"{signal} ({unit})")
    ax.grid(True, alpha=0.3)
    _legend(ax, n)
    return save_figure(fig, path)


def _omega_figure(sel: Sequence[dict[str, Any]], load: str, path: Path,
                  group_of: Mapping[str, str] | None = None) -> Path | None:
    keys = (("omega_walk_paper_rpm", "paper-style (eq. 19, commanded forces)"),
            ("omega_walk_measured_rpm", "measured (eq. 19, simulated forces)"))
    if not any(k in tr for tr in sel for k, _ in keys):
        return None
    group_of = group_of or {}
    fig, axes = new_figure((9.5, 5.8), 2, 1, sharex=True)
    for ax, (key, title) in zip(axes[:, 0], keys, strict=True):
        n = 0
        for i, tr, label in _indexed([tr for tr in sel if key in tr], group_of):
            n += label is not None
            ax.plot(tr["t"][: len(tr[key])], tr[key], label=label,
                    **_entry_style(tr["policy"], i, tr["policy"] in group_of))
        ax.set_title(f"omega_walk {title}, load {load} (cf. paper Fig. 19)")
        ax.set_ylabel("omega_walk (rpm)")
        ax.grid(True, alpha=0.3)
        if ax.lines:
            _legend(ax, n)
    axes[-1, 0].set_xlabel("time (s)")
    return save_figure(fig, path)


def _levels_figure(sel: Sequence[dict[str, Any]], load: str, path: Path,
                   group_of: Mapping[str, str] | None = None) -> Path | None:
    """Small multiples: one panel per policy group (a learned config's seeds overlaid,
    one colour each), shared axes."""
    have = [tr for tr in sel if "level" in tr]
    if not have:
        return None
    group_of = group_of or {}
    panels: dict[str, list[dict[str, Any]]] = {}
    for tr in have:
        panels.setdefault(short_label(tr["policy"], group_of), []).append(tr)
    ncols = min(3, len(panels))
    nrows = math.ceil(len(panels) / ncols)
    fig, axes = new_figure((3.4 * ncols + 0.6, 2.3 * nrows + 0.6), nrows, ncols,
                           sharex=True, sharey=True)
    flat = list(axes.ravel())
    for ax, (label, trs) in zip(flat, panels.items(), strict=False):
        for j, tr in enumerate(trs):
            lv, t = tr["level"], tr["t"][: len(tr["level"])]
            name = (f"seed {tr['policy'].rsplit('seed', 1)[-1]}" if len(trs) > 1
                    and "seed" in tr["policy"] else short_label(tr["policy"]))
            color = "0.45" if tr["policy"] == UNCONTROLLED else _color(j)
            ax.step(t, lv[:, 0], where="post", color=color, lw=1.0, label=name)
            if lv.shape[1] > 1 and not np.array_equal(lv[:, 0], lv[:, 1]):
                ax.step(t, lv[:, 1], where="post", color=color, lw=1.0, ls="--",
                        label=f"{name} (right)")
        ax.set_title(label, fontsize="small")
        ax.set_ylim(-0.5, 11.5)
        ax.set_yticks([0, 4, 8, 11])
        ax.tick_params(labelsize="x-small")
        ax.grid(True, alpha=0.3)
        if len(ax.lines) > 1:
            ax.legend(loc="lower right", fontsize="xx-small", ncol=2)
    for ax in flat[len(panels):]:
        ax.set_visible(False)
    fig.supxlabel("time (s)", fontsize="small")
    fig.supylabel("level (Table 1; 0 = largest force)", fontsize="small")
    fig.suptitle(f"damper level, load {load}", fontsize="medium")
    return save_figure(fig, path)


def _boxplots_figure(episodes: Sequence[dict[str, str]], path: Path,
                     group_of: Mapping[str, str] | None = None) -> Path | None:
    """One box per policy group: a learned config's seeds pooled."""
    stable = [r for r in episodes
              if str(r.get("unstable", "")).strip().lower() not in ("true", "1", "yes")]
    if not stable:
        return None
    group_of = group_of or {}
    policies = _ordered_unique(short_label(r.get("policy", ""), group_of) for r in stable)
    panels: list[tuple[str, list[np.ndarray]]] = []
    for metric, title in BOXPLOT_METRICS.items():
        data = []
        for p in policies:
            vals = []
            for r in stable:
                if short_label(r.get("policy", ""), group_of) != p:
                    continue
                try:
                    v = float(r.get(metric) or "nan")
                except ValueError:
                    continue
                if math.isfinite(v):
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
    return save_figure(fig, path)


# --------------------------------------------------------------------------- public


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
    episodes = _read_episodes(out_dir)
    summary = _read_summary(out_dir)
    group_of = _group_of(summary)
    load, sel = _select_traces(traces, episodes)
    fig_dir = out_dir / "figures"
    written: list[Path | None] = []
    for key, kind, unit in (("theta_deg", "theta", "deg"), ("alpha_dps2", "alpha", "deg/s$^2$")):
        for col, axis in enumerate(AXES):
            signal = f"{kind}_{axis}"
            written.append(_signal_figure(sel, load, key, col, signal, unit,
                                          fig_dir / f"{signal}.png", group_of))
    written.append(_omega_figure(sel, load, fig_dir / "omega_walk.png", group_of))
    written.append(_levels_figure(sel, load, fig_dir / "levels.png", group_of))
    written.append(_boxplots_figure(episodes, fig_dir / "boxplots.png", group_of))
    written += write_aggregate_figures(out_dir, summary)
    return [p for p in written if p is not None]


# --------------------------------------------------------------------------- rliable


def _aggregate_entries(summary: Mapping[str, Any]) -> list[tuple[str, float, float, float]]:
    """(label, IQM, low, high) of the headline score: each group (seeds x loads) and each
    policy in no group (its episodes), best (lowest) first."""
    group_of = _group_of(summary)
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


def _iqm_figure(summary: Mapping[str, Any], path: Path) -> Path | None:
    entries = _aggregate_entries(summary)
    if not entries:
        return None
    import matplotlib.pyplot as plt
    from rliable import plot_utils

    names = [e[0] for e in entries]
    points = {e[0]: np.array([e[1]]) for e in entries}
    intervals = {e[0]: np.array([[e[2]], [e[3]]]) for e in entries}
    colors = _colors(names)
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
        return save_figure(fig, path, bbox_inches="tight")
    finally:
        plt.close(fig)


def _poi_pairs(summary: Mapping[str, Any]) -> list[tuple[str, str, Mapping[str, Any]]]:
    """(X, baseline Y, P(X < Y) entry): the groups and the non-baseline policies in no
    group against each baseline; with none of those, the baselines against each other."""
    from washenv.evaluation.summary import BASELINES

    poi = summary.get("probability_of_improvement")
    if not isinstance(poi, Mapping):
        return []
    group_of = _group_of(summary)
    groups = list((summary.get("groups") or {}).keys())
    xs = [x for x in poi if x in groups or (x not in group_of and x not in BASELINES)]
    if not xs:
        xs = [x for x in poi if x in BASELINES]
    return [(x, y, d) for x in xs for y, d in (poi.get(x) or {}).items()
            if isinstance(d, Mapping) and d.get("p") is not None]


def _poi_figure(summary: Mapping[str, Any], path: Path) -> Path | None:
    pairs = _poi_pairs(summary)[:48]
    if not pairs:
        return None
    from rliable import plot_utils

    sep = " vs "
    estimates = {f"{short_label(x)}{sep}{y}": float(d["p"]) for x, y, d in pairs}
    intervals = {f"{short_label(x)}{sep}{y}": [float(d["ci_low"]), float(d["ci_high"])]
                 for x, y, d in pairs}
    xs = _ordered_unique(x for x, _, _ in pairs)
    colors = [_color(xs.index(x)) for x, _, _ in pairs]
    fig, axes = new_figure((7.0, 0.32 * len(pairs) + 1.4), layout=None)
    ax = axes[0, 0]
    plot_utils.plot_probability_of_improvement(
        estimates, intervals, pair_separator=sep, ax=ax, colors=colors,
        xticks=[0.0, 0.25, 0.5, 0.75, 1.0], xlabel="P(X < Y): X's headline lower (better)",
        left_ylabel="X", right_ylabel="baseline Y", ticklabelsize="small",
        labelsize="medium")
    ax.set_xlim(-0.02, 1.02)
    ax.axvline(0.5, color="0.5", lw=0.8, ls=":")
    return save_figure(fig, path, bbox_inches="tight")


def _profile_figure(summary: Mapping[str, Any], path: Path) -> Path | None:
    prof = summary.get("performance_profile")
    if not isinstance(prof, Mapping) or not prof.get("profiles"):
        return None
    from rliable import plot_utils

    tau = np.asarray(prof["tau"], dtype=float)
    names = list(prof["profiles"])
    profiles = {short_label(n): np.asarray(v["fraction"]) for n, v in prof["profiles"].items()}
    cis = {short_label(n): (np.asarray(v["ci_low"]), np.asarray(v["ci_high"]))
           for n, v in prof["profiles"].items()}
    colors = _colors([short_label(n) for n in names])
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
    return save_figure(fig, path)


def write_aggregate_figures(out_dir: Path | str,
                            summary: Mapping[str, Any] | None = None) -> list[Path]:
    """``iqm.png``, ``probability_of_improvement.png`` and ``performance_profile.png``
    from ``out_dir/summary.json`` (those its content allows)."""
    out_dir = Path(out_dir)
    summary = _read_summary(out_dir) if summary is None else summary
    fig_dir = out_dir / "figures"
    written = [_iqm_figure(summary, fig_dir / "iqm.png"),
               _poi_figure(summary, fig_dir / "probability_of_improvement.png"),
               _profile_figure(summary, fig_dir / "performance_profile.png")]
    return [p for p in written if p is not None]


def plot_trace(trace_npz_paths: Path | str | Sequence[Path | str],
               out_png: Path | str) -> Path:
    """Draw one or more traces in a 4-panel figure (theta, alpha, level, omega_walk over
    time) and save it to ``out_png`` (its folder is created). Returns ``out_png``.

    Each trace has its own colour; the axes x, y, z are solid, dashed and dotted; in the
    omega_walk panel paper-style is solid and measured dashed. Raises ValueError when
    no path is given and FileNotFoundError for a missing file.
    """
    if isinstance(trace_npz_paths, str | Path):
        paths = [Path(trace_npz_paths)]
    else:
        paths = [Path(p) for p in trace_npz_paths]
    if not paths:
        raise ValueError("plot_trace: no trace file given")
    traces = [load_trace(p) for p in paths]
    out_png = Path(out_png)
    fig, axes = new_figure((9.0, 10.0), 4, 1, sharex=True)
    ax_th, ax_al, ax_lv, ax_om = axes[:, 0]
    axis_ls = ("-", "--", ":")
    multi = len(traces) > 1
    for i, tr in enumerate(traces):
        color = f"C{i % 10}"
        name = f"{tr['policy']} / {tr['load']} / seed {tr['seed']}" if multi else ""
        t = tr["t"]
        for ax, key in ((ax_th, "theta_deg"), (ax_al, "alpha_dps2")):
            if key not in tr:
                continue
            for c in range(min(3, tr[key].shape[1])):
                label = f"{name} {AXES[c]}".strip()
                ax.plot(t[: len(tr[key])], tr[key][:, c], color=color, ls=axis_ls[c],
                        lw=0.9, label=label)
        if "level" in tr:
            lv = tr["level"]
            ax_lv.step(t[: len(lv)], lv[:, 0], where="post", color=color, lw=1.0,
                       label=f"{name} left".strip())
            if lv.shape[1] > 1 and not np.array_equal(lv[:, 0], lv[:, 1]):
                ax_lv.step(t[: len(lv)], lv[:, 1], where="post", color=color, ls="--",
                           lw=1.0, label=f"{name} right".strip())
        for key, ls, what in (("omega_walk_paper_rpm", "-", "paper-style"),
                              ("omega_walk_measured_rpm", "--", "measured")):
            if key in tr:
                ax_om.plot(t[: len(tr[key])], tr[key], color=color, ls=ls, lw=1.0,
                           label=f"{name} {what}".strip())
        if "drum_rpm" in tr and not multi:
            ax_om.plot(t[: len(tr["drum_rpm"])], tr["drum_rpm"], color="0.4", ls=":",
                       lw=1.0, label="drum speed")
    if not multi:
        tr = traces[0]
        fig.suptitle(f"{tr['policy']}, load {tr['load']}, seed {tr['seed']}")
    ax_th.set_ylabel("theta (deg)")
    ax_al.set_ylabel("alpha (deg/s$^2$)")
    ax_lv.set_ylabel("damper level")
    ax_lv.set_ylim(-0.5, 11.5)
    ax_om.set_ylabel("omega_walk (rpm)")
    ax_om.set_xlabel("time (s)")
    for ax in axes[:, 0]:
        ax.grid(True, alpha=0.3)
        if ax.lines:
            ax.legend(loc="upper right", fontsize="x-small", ncol=2 if multi else 1)
    return save_figure(fig, out_png)
