"""Figures drawn from an evaluation's traces, and the trace files read back.

Figures drawn from traces: each signal over time against ``uncontrolled`` (the paper's
Figures 7-18), omega_walk (Figure 19), the damper levels, and :func:`plot_trace`'s
figure of what the score measures in one or more traces (``washenv rollout --plot``).

A group of learned policies (the seeds of one training config) is drawn in one colour
with one legend entry.

The trace files of an evaluation directory read back, and the traces its figures show
(one per policy, of one load).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from washenv.evaluation.report import canvas
from washenv.evaluation.report.canvas import (
    UNCONTROLLED,
    cycle_color,
    new_figure,
    ordered_unique,
    short_label,
)
from washenv.evaluation.run.schema import TRACE_KEYS, parse_trace_stem

AXES = ("x", "y", "z")

#: The paper's figure numbers (controlled, uncontrolled) of each signal.
PAPER_FIGURES: dict[str, tuple[int, int]] = {
    "theta_x": (7, 8), "theta_y": (9, 10), "theta_z": (11, 12),
    "alpha_x": (13, 14), "alpha_y": (15, 16), "alpha_z": (17, 18),
}


def _style(policy: str, index: int) -> dict[str, Any]:
    """Uncontrolled in grey behind, the others in the colour cycle on top (``index``
    counts the policies other than uncontrolled)."""
    if policy == UNCONTROLLED:
        return {"color": "0.55", "lw": 1.0, "zorder": 1}
    return {"color": cycle_color(index), "lw": 1.0, "zorder": 2, "alpha": 0.9}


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


def signal_figure(sel: Sequence[dict[str, Any]], load: str, key: str, col: int,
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
    return canvas.save_figure(fig, path)


def omega_figure(sel: Sequence[dict[str, Any]], load: str, path: Path,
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
    return canvas.save_figure(fig, path)


def levels_figure(sel: Sequence[dict[str, Any]], load: str, path: Path,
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
            color = "0.45" if tr["policy"] == UNCONTROLLED else cycle_color(j)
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
    return canvas.save_figure(fig, path)


def plot_trace(trace_npz_paths: Path | str | Sequence[Path | str],
               out_png: Path | str) -> Path:
    """Draw one or more traces in a 5-panel figure of what the headline score measures,
    beside what the policy did, over time: the damper levels and the drum speed; the
    dynamic floor force (RMS over each control step); the feet's slip and the cabinet's
    drift; the tub's excursion against the bump stop's clearance, with each strike
    marked; omega_walk (paper-style and measured). Saves it to ``out_png`` (its folder
    is created) and returns it.

    Each trace has its own colour. Raises ValueError when no path is given and
    FileNotFoundError for a missing file; a trace written before a key existed simply
    lacks that curve.
    """
    if isinstance(trace_npz_paths, str | Path):
        paths = [Path(trace_npz_paths)]
    else:
        paths = [Path(p) for p in trace_npz_paths]
    if not paths:
        raise ValueError("plot_trace: no trace file given")
    traces = [load_trace(p) for p in paths]
    out_png = Path(out_png)
    fig, axes = new_figure((9.0, 12.0), 5, 1, sharex=True)
    ax_lv, ax_fl, ax_sl, ax_ex, ax_om = axes[:, 0]
    ax_rpm = ax_lv.twinx()
    multi = len(traces) > 1
    for i, tr in enumerate(traces):
        color = f"C{i % 10}"
        name = f"{tr['policy']} / {tr['load']} / seed {tr['seed']}" if multi else ""
        t = tr["t"]

        def curve(ax: Any, key: str, label: str, ls: str = "-", tr: dict = tr,
                  color: str = color, name: str = name) -> None:
            if key in tr:
                ax.plot(tr["t"][: len(tr[key])], tr[key], color=color, lw=1.0, ls=ls,
                        label=f"{name} {label}".strip())

        if "level" in tr:
            lv = tr["level"]
            ax_lv.step(t[: len(lv)], lv[:, 0], where="post", color=color, lw=1.0,
                       label=f"{name} level".strip())
            if lv.shape[1] > 1 and not np.array_equal(lv[:, 0], lv[:, 1]):
                ax_lv.step(t[: len(lv)], lv[:, 1], where="post", color=color, ls="--",
                           lw=1.0, label=f"{name} right".strip())
        curve(ax_rpm, "drum_rpm", "drum speed", ls=":")
        curve(ax_fl, "floor_force_rms_step_n", "floor force RMS")
        curve(ax_sl, "slip_mm", "slip")
        curve(ax_sl, "drift_mm", "drift", ls="--")
        curve(ax_ex, "excursion_mm", "excursion")
        curve(ax_ex, "max_excursion_mm", "max so far", ls="--")
        if "strikes" in tr:
            hits = np.flatnonzero(np.diff(np.concatenate([[0.0], tr["strikes"]])) > 0)
            for k, j in enumerate(hits):
                ax_ex.axvline(t[j], color=color, lw=0.6, alpha=0.6,
                              label=(f"{name} strike ({len(hits)})".strip() if k == 0
                                     else None))
        curve(ax_om, "omega_walk_paper_rpm", "paper-style")
        curve(ax_om, "omega_walk_measured_rpm", "measured", ls="--")
    if not multi:
        tr = traces[0]
        fig.suptitle(f"{tr['policy']}, load {tr['load']}, seed {tr['seed']}")
    ax_lv.set_ylabel("damper level")
    ax_lv.set_ylim(-0.5, 11.5)
    ax_rpm.set_ylabel("drum speed (rpm)")
    ax_fl.set_ylabel("floor force (N)")
    ax_sl.set_ylabel("slip, drift (mm)")
    ax_ex.set_ylabel("tub excursion (mm)")
    ax_om.set_ylabel("omega_walk (rpm)")
    ax_om.set_xlabel("time (s)")
    for ax in axes[:, 0]:
        ax.grid(True, alpha=0.3)
    for ax in (*axes[:, 0], ax_rpm):
        if ax.lines:
            ax.legend(loc="upper left" if ax is ax_rpm else "upper right",
                      fontsize="x-small", ncol=2 if multi else 1)
    return canvas.save_figure(fig, out_png)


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
        for k in TRACE_KEYS:
            if k in z.files:
                out[k] = np.asarray(z[k], dtype=float)
        name_policy, name_load, name_seed = parse_trace_stem(path.stem)
        out["policy"] = _str0(z["policy"]) if "policy" in z.files else name_policy
        out["load"] = _str0(z["load"]) if "load" in z.files else name_load
        seed: int | None = None
        if "seed" in z.files:
            try:
                seed = int(np.asarray(z["seed"]).item())
            except (TypeError, ValueError):
                seed = None
        out["seed"] = name_seed if seed is None else seed
    for k in ("theta_deg", "alpha_dps2", "level"):
        if k in out and out[k].ndim == 1:
            out[k] = out[k].reshape(-1, 1)
    if "t" not in out:
        n = next((len(out[k]) for k in TRACE_KEYS if k in out), 0)
        out["t"] = np.arange(n, dtype=float)
    return out


def select_traces(traces: Sequence[dict[str, Any]],
                  episodes: Sequence[dict[str, str]]) -> tuple[str, list[dict[str, Any]]]:
    """The chosen load (the first load of the run with a recorded trace) and, for it,
    one trace per policy (seed 0, else the lowest seed), ``uncontrolled`` first, then
    in the policies' order of episodes.csv (else of the file names)."""
    trace_loads = ordered_unique(tr["load"] for tr in traces)
    run_loads = ordered_unique(r.get("load", "") for r in episodes)
    loads = [ld for ld in run_loads if ld in trace_loads] + \
        [ld for ld in trace_loads if ld not in run_loads]
    load = loads[0]
    order = ordered_unique([r.get("policy", "") for r in episodes] +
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
