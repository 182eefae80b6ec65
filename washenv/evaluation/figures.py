"""Figures of an evaluation directory, in the manner of the paper's Figures 7-19.

:func:`write_figures` reads ``DIR/traces/*.npz`` (and ``DIR/episodes.csv``) and writes
PNGs to ``DIR/figures/``:

* ``theta_<axis>.png``, ``alpha_<axis>.png`` (axis x, y, z): each policy's trace against
  ``uncontrolled`` over time, for one load (the first recorded one) and seed 0, like the
  paper's Figures 7-18 (which show controlled and uncontrolled in separate figures);
* ``omega_walk.png``: omega_walk over time per policy, paper-style and measured (two
  panels), like Figure 19;
* ``levels.png``: the damper level over time per policy;
* ``boxplots.png``: each metric of episodes.csv across stable episodes, one box per
  policy.

:func:`plot_trace` draws one or more traces in a 4-panel figure (``washenv rollout
--plot``).

matplotlib is imported inside the functions, so importing this module (and
``washenv``) stays light. Figures are built as :class:`matplotlib.figure.Figure` with
an Agg canvas, never through pyplot: nothing is registered in pyplot's global figure
list (so nothing accumulates over calls) and the user's pyplot backend is left alone.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["BOXPLOT_METRICS", "load_trace", "plot_trace", "write_figures"]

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
                **kw: Any) -> tuple[Any, Any]:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axes


def save_figure(fig: Any, path: Path) -> Path:
    """A PNG written atomically: a reader never sees half an image."""
    import io

    from washenv.io import atomic_write_bytes

    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=110)
    finally:
        fig.clear()
    atomic_write_bytes(path, buf.getvalue())
    return path


def _style(policy: str, index: int) -> dict[str, Any]:
    """Uncontrolled in grey behind, the others in the colour cycle on top (``index``
    counts the policies other than uncontrolled)."""
    if policy == UNCONTROLLED:
        return {"color": "0.55", "lw": 1.0, "zorder": 1}
    return {"color": f"C{index % 10}", "lw": 1.0, "zorder": 2, "alpha": 0.9}


def _indexed(traces: Sequence[dict[str, Any]]) -> list[tuple[int, dict[str, Any]]]:
    """Pairs (colour index, trace), the index counting only controlled policies."""
    out, k = [], 0
    for tr in traces:
        out.append((k, tr))
        if tr["policy"] != UNCONTROLLED:
            k += 1
    return out


def _signal_figure(sel: Sequence[dict[str, Any]], load: str, key: str, col: int,
                   signal: str, unit: str, path: Path) -> Path | None:
    have = [tr for tr in sel if key in tr and tr[key].shape[-1] > col]
    if not have:
        return None
    fig, axes = new_figure((8.0, 3.6))
    ax = axes[0, 0]
    for i, tr in _indexed(have):
        ax.plot(tr["t"][: len(tr[key])], tr[key][:, col], label=tr["policy"],
                **_style(tr["policy"], i))
    c, u = PAPER_FIGURES[signal]
    seeds = sorted({str(tr["seed"]) for tr in have})
    ax.set_title(f"{signal}, load {load}, seed {', '.join(seeds)} (cf. paper Fig. {c}-{u})")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"{signal} ({unit})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize="small")
    return save_figure(fig, path)


def _omega_figure(sel: Sequence[dict[str, Any]], load: str, path: Path) -> Path | None:
    keys = (("omega_walk_paper_rpm", "paper-style (eq. 19, commanded forces)"),
            ("omega_walk_measured_rpm", "measured (eq. 19, simulated forces)"))
    if not any(k in tr for tr in sel for k, _ in keys):
        return None
    fig, axes = new_figure((8.0, 5.6), 2, 1, sharex=True)
    for ax, (key, label) in zip(axes[:, 0], keys, strict=True):
        for i, tr in _indexed(sel):
            if key in tr:
                ax.plot(tr["t"][: len(tr[key])], tr[key], label=tr["policy"],
                        **_style(tr["policy"], i))
        ax.set_title(f"omega_walk {label}, load {load} (cf. paper Fig. 19)")
        ax.set_ylabel("omega_walk (rpm)")
        ax.grid(True, alpha=0.3)
        if ax.lines:
            ax.legend(loc="upper right", fontsize="small")
    axes[-1, 0].set_xlabel("time (s)")
    return save_figure(fig, path)


def _levels_figure(sel: Sequence[dict[str, Any]], load: str, path: Path) -> Path | None:
    have = [tr for tr in sel if "level" in tr]
    if not have:
        return None
    fig, axes = new_figure((8.0, 3.6))
    ax = axes[0, 0]
    for i, tr in _indexed(have):
        lv, t = tr["level"], tr["t"][: len(tr["level"])]
        st = _style(tr["policy"], i)
        ax.step(t, lv[:, 0], where="post", label=tr["policy"], **st)
        if lv.shape[1] > 1 and not np.array_equal(lv[:, 0], lv[:, 1]):
            ax.step(t, lv[:, 1], where="post", ls="--", label=f"{tr['policy']} (right)",
                    **st)
    ax.set_title(f"damper level (Table 1), load {load}")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("level (Table 1; 0 = largest force)")
    ax.set_ylim(-0.5, 11.5)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize="small")
    return save_figure(fig, path)


def _boxplots_figure(episodes: Sequence[dict[str, str]], path: Path) -> Path | None:
    stable = [r for r in episodes
              if str(r.get("unstable", "")).strip().lower() not in ("true", "1", "yes")]
    if not stable:
        return None
    policies = _ordered_unique(r.get("policy", "") for r in stable)
    panels: list[tuple[str, list[np.ndarray]]] = []
    for metric, title in BOXPLOT_METRICS.items():
        data = []
        for p in policies:
            vals = []
            for r in stable:
                if r.get("policy") != p:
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
    width = max(2.4, 0.45 * len(policies) + 1.2)
    fig, axes = new_figure((width * ncols, 2.9 * nrows), nrows, ncols)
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
    load, sel = _select_traces(traces, episodes)
    fig_dir = out_dir / "figures"
    written: list[Path | None] = []
    for key, kind, unit in (("theta_deg", "theta", "deg"), ("alpha_dps2", "alpha", "deg/s$^2$")):
        for col, axis in enumerate(AXES):
            signal = f"{kind}_{axis}"
            written.append(_signal_figure(sel, load, key, col, signal, unit,
                                          fig_dir / f"{signal}.png"))
    written.append(_omega_figure(sel, load, fig_dir / "omega_walk.png"))
    written.append(_levels_figure(sel, load, fig_dir / "levels.png"))
    written.append(_boxplots_figure(episodes, fig_dir / "boxplots.png"))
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
