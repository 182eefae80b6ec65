"""The evaluation report: ``DIR/report.md`` from the harness's ``summary.json``.

:func:`write_report` reads ``DIR/summary.json`` (and ``DIR/episodes.csv`` for the
unstable count and termination reasons when the summary lacks them) and writes
``DIR/report.md`` atomically (a temporary file in ``DIR``, then :func:`os.replace`):

* the configuration (loads, episodes, seeds);
* the paper's **Table 3** layout: J_v (eq. 23) per signal, one column per policy as
  ``mean [ci_low, ci_high]``, beside the paper's controlled and uncontrolled columns;
* the paper's **Table 4** layout: the improvement of J_v over ``uncontrolled`` (%);
* **J_omega** (eq. 22), paper-style and measured, beside the printed 1080.2 rpm;
* the **ground truth** the paper could not measure (slip, drift, yaw, lift-off, tub
  excursion);
* the unstable episodes per policy (excluded from every statistic, never averaged);
* links to ``DIR/figures/*.png`` when they exist.

Learned policies of one training config (``summary["groups"]``) are one column or row
in every table of report.md, their interval a Student-t 95 % interval over the training
seeds; the same tables with one column or row per policy (per model seed) go to
``DIR/per_seed.md``.

:func:`format_table` gives the Table 3 layout alone (the CLI prints it). Pure standard
library; no numpy, no matplotlib.
"""

from __future__ import annotations

import csv
import json
import math
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from washenv.metrics import PAPER_J_OMEGA_RPM, PAPER_TABLE3, PAPER_TABLE4, SIGNALS

__all__ = [
    "GROUND_TRUTH_METRICS",
    "format_ci",
    "format_probability_table",
    "format_results_table",
    "format_table",
    "load_summary",
    "read_episodes",
    "write_report",
]

#: Units of the six J_v signals (the paper's IMU pipeline: deg and deg/s^2).
SIGNAL_UNITS: dict[str, str] = {
    "theta_x": "deg", "theta_y": "deg", "theta_z": "deg",
    "alpha_x": "deg/s^2", "alpha_y": "deg/s^2", "alpha_z": "deg/s^2",
}

#: Ground-truth columns of episodes.csv -> their label in the report.
GROUND_TRUTH_METRICS: dict[str, str] = {
    "headline": "headline score",
    "floor_force_rms_n": "floor force RMS (N)",
    "floor_force_v_peak_n": "vertical peak (N)",
    "imu_acc_rms_ms2": "IMU accel RMS (m/s^2)",
    "imu_rate_rms_dps": "IMU rate RMS (deg/s)",
    "max_excursion_mm": "max excursion (mm)",
    "rms_excursion_mm": "RMS excursion (mm)",
    "strikes": "strikes",
    "strike_impulse_ns": "strike impulse (N s)",
    "max_penetration_mm": "max penetration (mm)",
    "slip_mm": "slip (mm)",
    "drift_mm": "drift (mm)",
    "lift_off_s": "lift-off (s)",
}

J_OMEGA_METRICS: dict[str, str] = {
    "J_omega_paper_rpm": "J_omega paper-style (rpm)",
    "J_omega_measured_rpm": "J_omega measured (rpm)",
}

#: Figures written by :mod:`washenv.evaluation.figures`, in the order the report shows them.
FIGURE_CAPTIONS: dict[str, str] = {
    "theta_x.png": "theta_x over time (cf. paper Fig. 7-8)",
    "theta_y.png": "theta_y over time (cf. paper Fig. 9-10)",
    "theta_z.png": "theta_z over time (cf. paper Fig. 11-12)",
    "alpha_x.png": "alpha_x over time (cf. paper Fig. 13-14)",
    "alpha_y.png": "alpha_y over time (cf. paper Fig. 15-16)",
    "alpha_z.png": "alpha_z over time (cf. paper Fig. 17-18)",
    "omega_walk.png": "omega_walk over time, paper-style and measured (cf. paper Fig. 19)",
    "levels.png": "damper level over time, one panel per policy group",
    "boxplots.png": "per-episode metrics across episodes, one box per policy group",
    "iqm.png": "headline score IQM with 95 % stratified bootstrap CIs (rliable; lower is "
               "better)",
    "probability_of_improvement.png": "P(X < Y): probability that X scores a lower (better) "
                                      "headline than baseline Y on the same load (rliable)",
    "performance_profile.png": "headline score profiles: fraction of runs x loads below each "
                               "threshold (rliable; higher and further left is better)",
}

_NA = "n/a"


# --------------------------------------------------------------------------- inputs


def load_summary(out_dir: Path | str) -> dict[str, Any]:
    """Read and check ``out_dir/summary.json``.

    Raises FileNotFoundError (naming the path) when it does not exist, and ValueError
    (naming the path) when it is not JSON or lacks a ``policies`` mapping.
    """
    path = Path(out_dir) / "summary.json"
    if not path.is_file():
        raise FileNotFoundError(
            f"{path}: no summary.json here; run the evaluation harness "
            "(washenv evaluate) with this output directory first")
    try:
        with path.open(encoding="utf-8") as fh:
            summary = json.load(fh)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(summary, dict) or not isinstance(summary.get("policies"), dict):
        raise ValueError(f"{path}: expected a JSON object with a 'policies' mapping "
                         "(policy -> metric -> statistics)")
    return summary


def read_episodes(out_dir: Path | str) -> list[dict[str, str]]:
    """The rows of ``out_dir/episodes.csv`` as dicts of strings; [] when it is absent.

    ValueError naming the file and line for a row with more or fewer fields than the
    header (a truncated or damaged file); the file is only read.
    """
    path = Path(out_dir) / "episodes.csv"
    if not path.is_file():
        return []
    with path.open(encoding="utf-8", newline="") as fh:
        reader = csv.DictReader(fh)
        rows = []
        for row in reader:
            if None in row or any(v is None for v in row.values()):
                raise ValueError(f"{path}: line {reader.line_num}: the number of fields "
                                 f"differs from the header's {len(reader.fieldnames or ())} "
                                 "(a truncated or damaged row)")
            rows.append(row)
        return rows


def _is_unstable(row: Mapping[str, str]) -> bool:
    return str(row.get("unstable", "")).strip().lower() in ("true", "1", "yes")


# --------------------------------------------------------------------------- formatting


def _num(x: Any) -> float | None:
    """A finite float, or None for missing / non-numeric / NaN / inf."""
    if x is None or isinstance(x, bool):
        return None
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _decimals(v: float, default: int = 2) -> int:
    """``default`` decimals, more for small magnitudes (3 significant digits), fewer
    for large ones (one decimal from 100 up)."""
    a = abs(v)
    if a == 0.0:
        return default
    if a >= 100.0:
        return min(default, 1)
    if a < 10.0 ** (-(default - 1)):
        return min(8, -math.floor(math.log10(a)) + 2)
    return default


def format_ci(stat: Mapping[str, Any] | None, decimals: int = 2) -> str:
    """``mean [ci_low, ci_high]`` of a statistics dict, e.g. ``0.31 [0.25, 0.40]``.

    All three numbers share the number of decimals the mean's magnitude calls for.
    Returns ``n/a`` when the mean is missing (e.g. every episode was unstable), and the
    mean alone when the interval is missing.
    """
    if not isinstance(stat, Mapping):
        return _NA
    mean = _num(stat.get("mean"))
    if mean is None:
        return _NA
    d = _decimals(mean, decimals)
    lo, hi = _num(stat.get("ci_low")), _num(stat.get("ci_high"))
    if lo is None or hi is None:
        return f"{mean:.{d}f}"
    return f"{mean:.{d}f} [{lo:.{d}f}, {hi:.{d}f}]"


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _md_table(headers: Sequence[str], rows: Iterable[Sequence[str]],
              align: Sequence[str] | None = None) -> str:
    """A markdown table padded to aligned columns (readable as plain text too).

    ``align`` holds ``"l"`` or ``"r"`` per column (default: first left, rest right).
    """
    body = [[_cell(c) for c in r] for r in rows]
    head = [_cell(h) for h in headers]
    ncol = len(head)
    if align is None:
        align = ["l"] + ["r"] * (ncol - 1)
    widths = [max([len(head[i]), 3] + [len(r[i]) for r in body]) for i in range(ncol)]

    def line(cells: Sequence[str]) -> str:
        out = []
        for i, c in enumerate(cells):
            out.append(c.ljust(widths[i]) if align[i] == "l" else c.rjust(widths[i]))
        return "| " + " | ".join(out) + " |"

    sep = []
    for i in range(ncol):
        dash = "-" * widths[i]
        sep.append(":" + dash[1:] if align[i] == "l" else dash[:-1] + ":")
    lines = [line(head), "| " + " | ".join(sep) + " |"]
    lines += [line(r) for r in body]
    return "\n".join(lines)


def _policies(summary: Mapping[str, Any]) -> list[str]:
    return list(summary.get("policies", {}).keys())


def _groups(summary: Mapping[str, Any]) -> dict[str, Mapping[str, Any]]:
    groups = summary.get("groups")
    if not isinstance(groups, Mapping):
        return {}
    return {k: g for k, g in groups.items()
            if isinstance(g, Mapping) and isinstance(g.get("policies"), list)}


def _entries(summary: Mapping[str, Any], grouped: bool = True) -> list[tuple[str, list[str]]]:
    """(label, member policies): with ``grouped``, each group of learned policies as one
    entry at its first member's place, every other policy as itself; else every policy."""
    pols = _policies(summary)
    if not grouped:
        return [(p, [p]) for p in pols]
    group_of = {m: label for label, g in _groups(summary).items() for m in g["policies"]}
    out: list[tuple[str, list[str]]] = []
    seen: set[str] = set()
    for p in pols:
        label = group_of.get(p)
        if label is None:
            out.append((p, [p]))
        elif label not in seen:
            seen.add(label)
            out.append((label, [m for m in _groups(summary)[label]["policies"] if m in pols]))
    return out


def _entry_label(summary: Mapping[str, Any], label: str) -> str:
    g = _groups(summary).get(label)
    if g is None:
        return label
    return f"{label} ({len(g.get('training_seeds') or g['policies'])} seeds)"


def _entry_stat(summary: Mapping[str, Any], label: str, metric: str
                ) -> Mapping[str, Any] | None:
    """A group's statistic over its training seeds, or a policy's own."""
    g = _groups(summary).get(label)
    if g is not None:
        s = (g.get("metrics") or {}).get(metric)
        return s if isinstance(s, Mapping) else None
    return _stat(summary, label, metric)


def _stat(summary: Mapping[str, Any], policy: str, metric: str) -> Mapping[str, Any] | None:
    stats = summary.get("policies", {}).get(policy)
    if not isinstance(stats, Mapping):
        return None
    s = stats.get(metric)
    return s if isinstance(s, Mapping) else None


def _signal_label(sig: str) -> str:
    return f"{sig} ({SIGNAL_UNITS[sig]})"


# --------------------------------------------------------------------------- tables


def format_table(summary: Mapping[str, Any], grouped: bool = True) -> str:
    """The paper's Table 3 layout: J_v per signal (rows), each policy's
    ``mean [95 % CI]`` (columns), then the paper's controlled and uncontrolled values.
    With ``grouped``, the learned policies of one training config are one column (their
    mean over training seeds, Student-t 95 % CI).

    A plain markdown table, aligned so it also reads in a terminal.
    """
    entries = [label for label, _ in _entries(summary, grouped)]
    headers = ["signal (unit)", *[_entry_label(summary, e) for e in entries],
               "paper controlled", "paper uncontrolled"]
    rows = []
    for sig in SIGNALS:
        cells = [_signal_label(sig)]
        cells += [format_ci(_entry_stat(summary, e, f"J_v_{sig}")) for e in entries]
        controlled, uncontrolled = PAPER_TABLE3[sig]
        cells += [f"{controlled:.2f}", f"{uncontrolled:.2f}"]
        rows.append(cells)
    return _md_table(headers, rows)


def format_improvement_table(summary: Mapping[str, Any], grouped: bool = True) -> str | None:
    """The paper's Table 4 layout: improvement of J_v over ``uncontrolled`` (%) per
    signal, each policy's ``mean [95 % CI]``, beside the paper's column (with
    ``grouped``, a group's mean of its seeds' improvements, Student-t 95 % CI).

    None when the summary has no ``improvement_vs_uncontrolled`` (uncontrolled was not
    evaluated).
    """
    imp = summary.get("improvement_vs_uncontrolled")
    if not isinstance(imp, Mapping) or not imp:
        return None
    groups = _groups(summary)
    entries = [label for label, _ in _entries(summary, grouped)
               if label != "uncontrolled" and (label in imp or label in groups)]
    entries += [p for p in imp if p != "uncontrolled" and p not in _policies(summary)
                and p not in entries]
    headers = ["signal", *[f"{_entry_label(summary, e)} (%)" for e in entries], "paper (%)"]
    rows = []
    for sig in SIGNALS:
        cells = [sig]
        for e in entries:
            by_sig = (groups[e].get("improvement_vs_uncontrolled") if e in groups
                      else imp.get(e))
            cells.append(format_ci(by_sig.get(sig) if isinstance(by_sig, Mapping) else None))
        cells.append(f"{PAPER_TABLE4[sig]:.2f}")
        rows.append(cells)
    return _md_table(headers, rows)


def format_j_omega_table(summary: Mapping[str, Any], grouped: bool = True) -> str:
    """J_omega (eq. 22) per policy (or group), paper-style and measured, with the paper's
    value."""
    headers = ["policy", *J_OMEGA_METRICS.values(), "paper (controlled, printed)"]
    rows = []
    for e, _ in _entries(summary, grouped):
        rows.append([_entry_label(summary, e),
                     *[format_ci(_entry_stat(summary, e, m)) for m in J_OMEGA_METRICS], ""])
    rows.append(["paper", "", "", f"{PAPER_J_OMEGA_RPM:.1f}"])
    return _md_table(headers, rows)


def _by_headline(summary: Mapping[str, Any], policies: Sequence[str]) -> list[str]:
    """Policies (or group labels) sorted by their mean headline score, best (lowest)
    first."""
    def key(p: str) -> float:
        v = _num((_entry_stat(summary, p, "headline") or {}).get("mean"))
        return math.inf if v is None else v
    return sorted(policies, key=key)


def format_ground_truth_table(summary: Mapping[str, Any], grouped: bool = True) -> str:
    """The simulator's ground truth per policy (or group), ``mean [95 % CI]``, sorted by
    the headline score (best first)."""
    metrics = list(GROUND_TRUTH_METRICS)
    listed = summary.get("metrics")
    if isinstance(listed, list) and listed:
        present = [m for m in metrics if m in listed]
        metrics = present or metrics
    headers = ["policy", *[GROUND_TRUTH_METRICS[m] for m in metrics]]
    entries = [e for e, _ in _entries(summary, grouped)]
    rows = [[_entry_label(summary, e), *[format_ci(_entry_stat(summary, e, m)) for m in metrics]]
            for e in _by_headline(summary, entries)]
    return _md_table(headers, rows)


def format_headline_table(summary: Mapping[str, Any], grouped: bool = True) -> str | None:
    """The verdict: the headline score per policy (sorted, best first) with its mean and
    IQM over loads (95 % bootstrap CIs), the worst load, and the paired difference from
    each baseline (negative: better than that baseline). Learned policies of one
    training config are one row: the mean over training seeds, each seed averaged over
    the same episodes, with Student-t 95 % intervals over the seeds."""
    paired = summary.get("paired_headline") or {}
    pols = [p for p in _policies(summary) if _stat(summary, p, "headline")]
    if not pols:
        return None
    bases = [b for b in ("rule", "rule:calibrated", "fixed:best", "schedule:tuned",
                         "resonance", "uncontrolled") if b in summary.get("policies", {})]
    headers = ["policy", "headline mean [95 % CI]", "IQM [95 % CI]", "worst load",
               *[f"- {b}" for b in bases]]
    groups = _groups(summary) if grouped else {}
    members = {m for g in groups.values() for m in g.get("policies", [])}
    rows = []
    for label, g in groups.items():  # learned policies: one row per training config
        st = (g.get("metrics") or {}).get("headline")
        if st is None:
            continue
        hi = g.get("headline_iqm") or {}
        iqm = {"mean": hi.get("iqm"), "ci_low": hi.get("iqm_ci_low"),
               "ci_high": hi.get("iqm_ci_high")}
        cells = [f"{label} ({len(g.get('training_seeds', []))} seeds, t-CI)", format_ci(st),
                 format_ci(iqm), ""]
        for b in bases:
            d = (g.get("headline_minus") or {}).get(b)
            cells.append("" if d is None else format_ci(d, 3))
        rows.append((_num(st.get("mean")) or math.inf, cells))
    for p in pols:
        if p in members:
            continue
        st = _stat(summary, p, "headline") or {}
        worst = st.get("worst_load") or {}
        iqm = {"mean": st.get("iqm"), "ci_low": st.get("iqm_ci_low"),
               "ci_high": st.get("iqm_ci_high")}
        cells = [p, format_ci(st), format_ci(iqm),
                 f"{worst.get('load', '')} ({_num(worst.get('value')) or 0:.2f})"]
        for b in bases:
            d = (paired.get(p) or {}).get(b)
            cells.append("" if d is None else format_ci(d, 3))
        rows.append((_num(st.get("mean")) or math.inf, cells))
    rows.sort(key=lambda r: r[0])
    return _md_table(headers, [cells for _, cells in rows])


def format_probability_table(summary: Mapping[str, Any], grouped: bool = True) -> str | None:
    """P(X < B) of each policy or group X against each baseline B, ``p [95 % CI]``:
    the probability that X scores a lower (better) headline than B on the same load
    (rliable's probability of improvement on the negated costs); None without it."""
    poi = summary.get("probability_of_improvement")
    if not isinstance(poi, Mapping) or not poi:
        return None
    bases = list(dict.fromkeys(b for by_b in poi.values() if isinstance(by_b, Mapping)
                               for b in by_b))
    entries = [e for e, _ in _entries(summary, grouped) if e in poi]
    if not entries or not bases:
        return None

    def cell(d: Any) -> str:
        if not isinstance(d, Mapping) or _num(d.get("p")) is None:
            return ""
        if d.get("ci_low") == d.get("ci_high") == d["p"]:  # one run a side: no interval
            return format_ci({"mean": d["p"]})
        return format_ci({"mean": d["p"], "ci_low": d.get("ci_low"),
                          "ci_high": d.get("ci_high")})

    rows = [[_entry_label(summary, e), *[cell(poi[e].get(b)) for b in bases]]
            for e in _by_headline(summary, entries)]
    return _md_table(["policy", *[f"P(< {b})" for b in bases]], rows)


RESULT_COLUMNS: dict[str, str] = {
    "headline": "headline",
    "floor_force_rms_n": "floor force RMS (N)",
    "strike_impulse_ns": "strike impulse (N s)",
    "J_omega_paper_rpm": "J_omega (rpm)",
    "J_v_sum": "J_v summed",
    **{f"J_v_{sig}": f"J_v {sig}" for sig in SIGNALS},
    "slip_mm": "slip (mm)",
    "lift_off_s": "lift-off (s)",
    "ended_early": "ended early (%)",
}
BASELINES = ("uncontrolled", "rule", "rule:calibrated", "fixed:best", "schedule:tuned",
             "resonance")


def format_results_table(summary: Mapping[str, Any]) -> str | None:
    """Baselines (interval over the evaluation episodes) beside learned-policy groups
    (interval over training seeds, each seed averaged over the same episodes).

    None when the summary has no groups (no exported PPO models were evaluated).
    """
    groups = summary.get("groups")
    if not isinstance(groups, Mapping) or not groups:
        return None
    headers = ["policy", "CI over", *RESULT_COLUMNS.values()]
    rows = []
    for p in BASELINES:
        if p in summary.get("policies", {}):
            n = (_stat(summary, p, "J_v_sum") or {}).get("n_seeds", "")
            rows.append([p, f"{n} episodes",
                         *[format_ci(_stat(summary, p, m)) for m in RESULT_COLUMNS]])
    for label, g in groups.items():
        stats = g.get("metrics", {})
        rows.append([label, f"{len(g.get('training_seeds', []))} training seeds",
                     *[format_ci(stats.get(m)) for m in RESULT_COLUMNS]])
    return _md_table(headers, rows)


def format_paired_table(summary: Mapping[str, Any]) -> str | None:
    """Each group's J_v summed minus the rule's, paired on the same episodes."""
    groups = summary.get("groups") or {}
    rows = [[label, format_ci(g["J_v_sum_minus_rule"], 4),
             ", ".join(f"{v:+.4f}" for v in g["J_v_sum_minus_rule"]["per_seed"])]
            for label, g in groups.items() if "J_v_sum_minus_rule" in g]
    if not rows:
        return None
    return _md_table(["policy", "J_v summed - rule, mean [95 % t-CI]", "per training seed"],
                     rows)


def _unstable_counts(summary: Mapping[str, Any],
                     episodes: Sequence[Mapping[str, str]]) -> dict[str, int | None]:
    from_summary = summary.get("unstable")
    from_csv: Counter[str] = Counter(r.get("policy", "") for r in episodes if _is_unstable(r))
    out: dict[str, int | None] = {}
    for p in _policies(summary):
        n = from_summary.get(p) if isinstance(from_summary, Mapping) else None
        if isinstance(n, int | float) and not isinstance(n, bool):
            out[p] = int(n)
        elif episodes:
            out[p] = from_csv.get(p, 0)
        else:
            out[p] = None
    return out


def format_unstable_table(summary: Mapping[str, Any],
                          episodes: Sequence[Mapping[str, str]], grouped: bool = True) -> str:
    """Unstable episodes per policy (or group: summed over its seeds), stable episodes and
    seeds counted in the statistics, and the termination reasons seen in episodes.csv."""
    counts = _unstable_counts(summary, episodes)
    reasons: dict[str, Counter[str]] = {}
    totals: Counter[str] = Counter()
    for r in episodes:
        p = r.get("policy", "")
        totals[p] += 1
        for reason in str(r.get("termination", "") or "").split(";"):
            reason = reason.strip()
            if reason:
                reasons.setdefault(p, Counter())[reason] += 1
    headers = ["policy", "unstable episodes", "episodes in statistics", "seeds",
               "termination reasons"]
    rows = []
    for label, members in _entries(summary, grouped):
        unst = [counts[p] for p in members]
        n_unst = None if any(n is None for n in unst) else sum(n for n in unst if n is not None)
        n_ep, n_seeds = _NA, _NA
        eps = []
        for p in members:
            stats = summary["policies"].get(p)
            if isinstance(stats, Mapping):
                for s in stats.values():
                    if isinstance(s, Mapping) and "n_episodes" in s:
                        eps.append(int(s["n_episodes"]))
                        n_seeds = str(s.get("n_seeds", _NA))
                        break
        if eps:
            n_ep = str(sum(eps))
        if label in _groups(summary):
            n_seeds = f"{len(members)} training"
        total = sum(totals.get(p, 0) for p in members)
        if total:
            n_unst_txt = f"{n_unst} of {total}" if n_unst is not None else _NA
        else:
            n_unst_txt = str(n_unst) if n_unst is not None else _NA
        why_count: Counter[str] = Counter()
        for p in members:
            why_count.update(reasons.get(p, Counter()))
        why = ", ".join(f"{k} x{v}" for k, v in sorted(why_count.items()))
        rows.append([_entry_label(summary, label), n_unst_txt, n_ep, n_seeds, why or "-"])
    return _md_table(headers, rows)


def _config_lines(summary: Mapping[str, Any]) -> list[str]:
    cfg = summary.get("config")
    cfg = cfg if isinstance(cfg, Mapping) else {}

    def show(x: Any) -> str:
        if x is None:
            return _NA
        if isinstance(x, list | tuple):
            return ", ".join(str(v) for v in x)
        return str(x)

    lines = [
        f"- loads: {show(cfg.get('loads'))}",
        f"- episodes: {show(cfg.get('episodes'))}",
        f"- seeds: {show(cfg.get('seeds'))}",
        f"- policies: {', '.join(_policies(summary)) or _NA}",
    ]
    if cfg.get("load_names"):
        lines.insert(1, f"- loads run: {show(cfg.get('load_names'))}")
    env = cfg.get("env")
    if isinstance(env, Mapping) and env:
        lines.append("- env: " + ", ".join(f"{k}={v}" for k, v in env.items()))
    own = cfg.get("policy_env")
    if isinstance(own, Mapping):
        for p, kw in own.items():  # exports that run in the env their model.json records
            if isinstance(kw, Mapping):
                lines.append(f"- env of {p} (from its model.json): "
                             + ", ".join(f"{k}={v}" for k, v in kw.items()))
    return lines


def _figure_links(out_dir: Path) -> list[str]:
    fig_dir = out_dir / "figures"
    if not fig_dir.is_dir():
        return []
    pngs = {p.name: p for p in fig_dir.glob("*.png") if p.is_file()}
    order = [n for n in FIGURE_CAPTIONS if n in pngs]
    order += sorted(n for n in pngs if n not in FIGURE_CAPTIONS)
    lines = []
    for name in order:
        caption = FIGURE_CAPTIONS.get(name, Path(name).stem)
        lines.append(f"![{caption}](figures/{name})")
        lines.append("")
    return lines


# --------------------------------------------------------------------------- report


def render_report(out_dir: Path | str) -> str:
    """The text of ``report.md`` for ``out_dir`` (see :func:`write_report`)."""
    out_dir = Path(out_dir)
    summary = load_summary(out_dir)
    episodes = read_episodes(out_dir)
    md: list[str] = ["# washenv evaluation report", ""]
    md += [f"Output directory: `{out_dir.name}`", ""]
    md += ["## Configuration", ""] + _config_lines(summary) + [""]
    md += [
        "Every statistic is over stable episodes only, with seeds as the replication "
        "unit (`washenv.evaluation.stats`: each seed's episodes are averaged first, then "
        "the seeds' means are bootstrapped); `mean [low, high]` is the mean with its "
        "95 % bootstrap confidence interval.",
        "",
    ]

    headline = format_headline_table(summary)
    if headline is not None:
        md += ["## The verdict: headline score (lower is better)", ""]
        md += ["headline = floor force RMS / reference + slip / 5 mm + strike impulse / "
               "20 N s over the whole spin profile (`configs/score/`, frozen). A policy's "
               "interval is over the evaluation loads; the columns `- B` are the paired "
               "difference from baseline B on the same (load, seed) episodes, mean [95 % "
               "bootstrap CI]: negative means better than B. An episode that ended in a "
               "catastrophe is charged the worst score on its load.", ""]
        md += [headline, ""]
    poi = format_probability_table(summary)
    if poi is not None:
        md += ["P(X < B): the probability that X scores a lower (better) headline than "
               "baseline B on the same load, averaged over loads (rliable's probability of "
               "improvement on the negated costs; ties count half). Above 0.5, X tends to "
               "beat B. Runs: a baseline's one episode per load, a group's training seeds; "
               "the 95 % interval is rliable's stratified bootstrap over runs (with one run "
               "on each side it is the point). The IQM column above is rliable's too: the "
               "25 % trimmed mean with a stratified bootstrap CI over runs (a group: its "
               "seeds x loads).", ""]
        md += [poi, ""]
    if _groups(summary):
        md += ["Learned policies of one training config are one row or column in every "
               "table of this report (mean over training seeds, Student-t 95 % CI over the "
               "seeds); the same tables per model seed are in "
               "[per_seed.md](per_seed.md).", ""]

    md += ["## J_v per signal (paper Table 3 layout)", ""]
    md += ["J_v = mean |K| over the run (eq. 23; lower is better). The paper's columns "
           "are its printed Table 3 (one run each).", ""]
    md += [format_table(summary), ""]

    results = format_results_table(summary)
    if results is not None:
        md += ["## Learned policies against the baselines", ""]
        md += ["A baseline's interval is over the evaluation episodes (loads); a learned "
               "policy's is a Student-t 95 % interval over its training seeds, each seed "
               "first averaged over the same episodes.", ""]
        md += [results, ""]
        paired = format_paired_table(summary)
        if paired is not None:
            md += ["Paired on the same (load, seed) episodes (negative: lower J_v than the "
                   "rule):", "", paired, ""]
    md += ["## Improvement of J_v over uncontrolled (paper Table 4 layout)", ""]
    imp = format_improvement_table(summary)
    if imp is None:
        md += ["Not available: `uncontrolled` (level 0 held) was not evaluated, so there "
               "is no baseline for the improvement 100 (1 - J_v / J_v,uncontrolled).", ""]
    else:
        md += ["Improvement = 100 (1 - J_v / J_v,uncontrolled) in %, higher is better. "
               "The paper prints its Table 4 truncated to two decimals.", ""]
        md += [imp, ""]

    md += ["## J_omega (eq. 22)", ""]
    md += ["Mean walking threshold omega_walk over the run (rpm; higher is better). "
           "Paper-style: eq. 19 with Table 2 parameters and each element's commanded "
           "Table 1 force; measured: eq. 19 with the simulated suspension's actual forces.",
           ""]
    md += [format_j_omega_table(summary), ""]
    md += [f"Note: the paper's {PAPER_J_OMEGA_RPM:.1f} rpm cannot come from eq. 19 with "
           "Table 2 parameters, which give about 120 rpm (level 0) to 144 rpm (level 11); "
           "see the `washenv.metrics` docstring.", ""]

    md += ["## Ground truth (what the paper could not measure)", ""]
    md += ["From the simulator, over every physics step of the whole profile: floor "
           "force = RMS of the dynamic floor reaction (total minus static weight), "
           "IMU accel/rate = RMS true acceleration and angular rate at the IMU point, "
           "excursion = radial tub offset relative to the cabinet, strikes = contacts "
           "with the bump stop beyond the clearance (impulse = integral of its force, "
           "penetration past the clearance), slip = path length of the feet sliding on "
           "the floor, drift = net horizontal displacement of the cabinet, lift-off = "
           "time with at least one foot unloaded.", ""]
    md += [format_ground_truth_table(summary), ""]

    md += ["## Unstable episodes", ""]
    md += ["Unstable episodes (flagged by the harness: the simulation did not give "
           "meaningful metric values) are excluded from all statistics above, never "
           "averaged; they are counted here. Termination reasons are counted over all "
           "episodes of episodes.csv.", ""]
    md += [format_unstable_table(summary, episodes), ""]

    figs = _figure_links(out_dir)
    if figs:
        md += ["## Figures", ""] + figs
    return "\n".join(md).rstrip("\n") + "\n"


def render_per_seed(out_dir: Path | str) -> str:
    """The text of ``per_seed.md``: the report's tables with one row or column per policy
    (each model seed its own), for runs with groups of learned policies."""
    out_dir = Path(out_dir)
    summary = load_summary(out_dir)
    episodes = read_episodes(out_dir)
    md = ["# washenv evaluation: per model seed", "",
          f"Output directory: `{out_dir.name}`. The tables of [report.md](report.md) with "
          "every policy, each training seed of a learned config, as its own row or column; "
          "intervals over the evaluation episodes.", ""]
    headline = format_headline_table(summary, grouped=False)
    if headline is not None:
        md += ["## Headline score (lower is better)", "", headline, ""]
    poi = format_probability_table(summary, grouped=False)
    if poi is not None:
        md += ["## P(X < baseline) on the same loads", "", poi, ""]
    md += ["## J_v per signal (paper Table 3 layout)", "",
           format_table(summary, grouped=False), ""]
    imp = format_improvement_table(summary, grouped=False)
    if imp is not None:
        md += ["## Improvement of J_v over uncontrolled (paper Table 4 layout)", "", imp, ""]
    md += ["## J_omega (eq. 22)", "", format_j_omega_table(summary, grouped=False), ""]
    md += ["## Ground truth", "", format_ground_truth_table(summary, grouped=False), ""]
    md += ["## Unstable episodes", "", format_unstable_table(summary, episodes, grouped=False),
           ""]
    return "\n".join(md).rstrip("\n") + "\n"


def _write_atomic(target: Path, text: str) -> None:
    from washenv.io import atomic_write_text

    atomic_write_text(target, text)


def write_report(out_dir: Path | str) -> Path:
    """Write ``out_dir/report.md`` atomically and return its path.

    Reads ``out_dir/summary.json`` (FileNotFoundError naming it when missing, ValueError
    when malformed) and ``out_dir/episodes.csv`` if present. The text goes to a
    temporary file in ``out_dir`` that replaces ``report.md`` in one
    :func:`os.replace`, so a reader never sees a half-written report and no temporary
    file is left behind, even on error. When the summary has groups of learned policies,
    ``out_dir/per_seed.md`` (:func:`render_per_seed`) is written the same way.
    """
    out_dir = Path(out_dir)
    text = render_report(out_dir)
    target = out_dir / "report.md"
    if _groups(load_summary(out_dir)):
        _write_atomic(out_dir / "per_seed.md", render_per_seed(out_dir))
    _write_atomic(target, text)
    return target
