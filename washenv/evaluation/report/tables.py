"""The report's tables, each from a summary.json (and episodes.csv for the unstable
episodes): the paper's Table 3 and Table 4 layouts, J_omega, the ground truth, the
headline verdict, P(X < baseline), learned policies against the baselines, and the
unstable episodes.

Every table takes ``grouped``: with it, the learned policies of one training config are
one column or row (their mean over training seeds, Student-t 95 % CI); without it, every
policy (each model seed) is its own. Pure standard library.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping, Sequence
from typing import Any

from washenv.evaluation.report.markdown import NA, format_ci, md_table
from washenv.evaluation.report.summary_view import (
    by_headline,
    entry_label,
    entry_stat,
    policy_groups,
    policy_names,
    policy_stat,
    table_entries,
)
from washenv.evaluation.run.schema import BASELINES, finite_number, is_unstable
from washenv.metrics import PAPER_J_OMEGA_RPM, PAPER_TABLE3, PAPER_TABLE4, SIGNALS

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

#: SpinControl's columns of episodes.csv -> their label: what the spin did to the laundry.
SPIN_METRICS: dict[str, str] = {
    "rmc_end": "RMC at the end",
    "water_removed_kg": "water removed (kg)",
    "top_rpm": "top speed (rpm)",
    "redistributions": "redistributions",
    "unbalance_end_kgm": "static unbalance at the end (kg m)",
    "couple_end_kgm": "couple at the end (kg m)",
}

J_OMEGA_METRICS: dict[str, str] = {
    "J_omega_paper_rpm": "J_omega paper-style (rpm)",
    "J_omega_measured_rpm": "J_omega measured (rpm)",
}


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
    entries = [label for label, _ in table_entries(summary, grouped)]
    headers = ["signal (unit)", *[entry_label(summary, e) for e in entries],
               "paper controlled", "paper uncontrolled"]
    rows = []
    for sig in SIGNALS:
        cells = [_signal_label(sig)]
        cells += [format_ci(entry_stat(summary, e, f"J_v_{sig}")) for e in entries]
        controlled, uncontrolled = PAPER_TABLE3[sig]
        cells += [f"{controlled:.2f}", f"{uncontrolled:.2f}"]
        rows.append(cells)
    return md_table(headers, rows)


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
    groups = policy_groups(summary)
    entries = [label for label, _ in table_entries(summary, grouped)
               if label != "uncontrolled" and (label in imp or label in groups)]
    entries += [p for p in imp if p != "uncontrolled" and p not in policy_names(summary)
                and p not in entries]
    headers = ["signal", *[f"{entry_label(summary, e)} (%)" for e in entries], "paper (%)"]
    rows = []
    for sig in SIGNALS:
        cells = [sig]
        for e in entries:
            by_sig = (groups[e].get("improvement_vs_uncontrolled") if e in groups
                      else imp.get(e))
            cells.append(format_ci(by_sig.get(sig) if isinstance(by_sig, Mapping) else None))
        cells.append(f"{PAPER_TABLE4[sig]:.2f}")
        rows.append(cells)
    return md_table(headers, rows)


def format_j_omega_table(summary: Mapping[str, Any], grouped: bool = True) -> str:
    """J_omega (eq. 22) per policy (or group), paper-style and measured, with the paper's
    value."""
    headers = ["policy", *J_OMEGA_METRICS.values(), "paper (controlled, printed)"]
    rows = []
    for e, _ in table_entries(summary, grouped):
        rows.append([entry_label(summary, e),
                     *[format_ci(entry_stat(summary, e, m)) for m in J_OMEGA_METRICS], ""])
    rows.append(["paper", "", "", f"{PAPER_J_OMEGA_RPM:.1f}"])
    return md_table(headers, rows)


def format_ground_truth_table(summary: Mapping[str, Any], grouped: bool = True) -> str:
    """The simulator's ground truth per policy (or group), ``mean [95 % CI]``, sorted by
    the headline score (best first)."""
    metrics = list(GROUND_TRUTH_METRICS)
    listed = summary.get("metrics")
    if isinstance(listed, list) and listed:
        present = [m for m in metrics if m in listed]
        metrics = present or metrics
    headers = ["policy", *[GROUND_TRUTH_METRICS[m] for m in metrics]]
    entries = [e for e, _ in table_entries(summary, grouped)]
    rows = [[entry_label(summary, e), *[format_ci(entry_stat(summary, e, m)) for m in metrics]]
            for e in by_headline(summary, entries)]
    return md_table(headers, rows)


def format_spin_table(summary: Mapping[str, Any], episodes: Sequence[Mapping[str, str]],
                      grouped: bool = True) -> str:
    """SpinControl: what each policy's spins did to the laundry (``mean [95 % CI]``) and
    how many ended in each catastrophe (episodes.csv's termination), best first."""
    counts: dict[str, Counter[str]] = {}
    for r in episodes:
        why = str(r.get("termination", "") or "")
        if why:
            counts.setdefault(r.get("policy", ""), Counter()).update(why.split(";"))
    headers = ["policy", *SPIN_METRICS.values(), "catastrophes"]
    rows = []
    entries = table_entries(summary, grouped)
    members = dict(entries)
    for e in by_headline(summary, [e for e, _ in entries]):
        seen: Counter[str] = Counter()
        for p in members[e]:
            seen.update(counts.get(p, Counter()))
        rows.append([entry_label(summary, e),
                     *[format_ci(entry_stat(summary, e, m)) for m in SPIN_METRICS],
                     ", ".join(f"{k} x{v}" for k, v in sorted(seen.items())) or "-"])
    return md_table(headers, rows)


def format_headline_table(summary: Mapping[str, Any], grouped: bool = True) -> str | None:
    """The verdict: the headline score per policy (sorted, best first) with its mean and
    IQM over loads (95 % bootstrap CIs), the worst load, and the paired difference from
    each baseline (negative: better than that baseline). Learned policies of one
    training config are one row: the mean over training seeds, each seed averaged over
    the same episodes, with Student-t 95 % intervals over the seeds."""
    paired = summary.get("paired_headline") or {}
    pols = [p for p in policy_names(summary) if policy_stat(summary, p, "headline")]
    if not pols:
        return None
    bases = [b for b in ("rule", "rule:calibrated", "fixed:best", "schedule:tuned",
                         "resonance", "uncontrolled") if b in summary.get("policies", {})]
    headers = ["policy", "headline mean [95 % CI]", "IQM [95 % CI]", "worst load",
               *[f"- {b}" for b in bases]]
    groups = policy_groups(summary) if grouped else {}
    members = {m for g in groups.values() for m in g.get("policies", [])}
    rows = []
    for label, g in groups.items():  # learned policies: one row per training config
        st = (g.get("metrics") or {}).get("headline")
        if st is None:
            continue
        hi = g.get("headline_iqm") or {}
        iqm = {"mean": hi.get("iqm"), "ci_low": hi.get("iqm_ci_low"),
               "ci_high": hi.get("iqm_ci_high")}
        n = len(g.get("training_seeds", []))
        cells = [f"{label} ({n} seed{'' if n == 1 else 's'}, t-CI)", format_ci(st),
                 format_ci(iqm), ""]
        for b in bases:
            d = (g.get("headline_minus") or {}).get(b)
            cells.append("" if d is None else format_ci(d, 3))
        rows.append((finite_number(st.get("mean")) or math.inf, cells))
    for p in pols:
        if p in members:
            continue
        st = policy_stat(summary, p, "headline") or {}
        worst = st.get("worst_load") or {}
        iqm = {"mean": st.get("iqm"), "ci_low": st.get("iqm_ci_low"),
               "ci_high": st.get("iqm_ci_high")}
        cells = [p, format_ci(st), format_ci(iqm),
                 f"{worst.get('load', '')} ({finite_number(worst.get('value')) or 0:.2f})"]
        for b in bases:
            d = (paired.get(p) or {}).get(b)
            cells.append("" if d is None else format_ci(d, 3))
        rows.append((finite_number(st.get("mean")) or math.inf, cells))
    rows.sort(key=lambda r: r[0])
    return md_table(headers, [cells for _, cells in rows])


def format_probability_table(summary: Mapping[str, Any], grouped: bool = True) -> str | None:
    """P(X < B) of each policy or group X against each baseline B, ``p [95 % CI]``:
    the probability that X scores a lower (better) headline than B on the same load
    (rliable's probability of improvement on the negated costs); None without it."""
    poi = summary.get("probability_of_improvement")
    if not isinstance(poi, Mapping) or not poi:
        return None
    bases = list(dict.fromkeys(b for by_b in poi.values() if isinstance(by_b, Mapping)
                               for b in by_b))
    entries = [e for e, _ in table_entries(summary, grouped) if e in poi]
    if not entries or not bases:
        return None

    def cell(d: Any) -> str:
        if not isinstance(d, Mapping) or finite_number(d.get("p")) is None:
            return ""
        if d.get("ci_low") == d.get("ci_high") == d["p"]:  # one run a side: no interval
            return format_ci({"mean": d["p"]})
        return format_ci({"mean": d["p"], "ci_low": d.get("ci_low"),
                          "ci_high": d.get("ci_high")})

    rows = [[entry_label(summary, e), *[cell(poi[e].get(b)) for b in bases]]
            for e in by_headline(summary, entries)]
    return md_table(["policy", *[f"P(< {b})" for b in bases]], rows)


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
            n = (policy_stat(summary, p, "J_v_sum") or {}).get("n_seeds", "")
            rows.append([p, f"{n} episodes",
                         *[format_ci(policy_stat(summary, p, m)) for m in RESULT_COLUMNS]])
    for label, g in groups.items():
        stats = g.get("metrics", {})
        rows.append([label, f"{len(g.get('training_seeds', []))} training seeds",
                     *[format_ci(stats.get(m)) for m in RESULT_COLUMNS]])
    return md_table(headers, rows)


def format_paired_table(summary: Mapping[str, Any]) -> str | None:
    """Each group's J_v summed minus the rule's, paired on the same episodes."""
    groups = summary.get("groups") or {}
    rows = [[label, format_ci(g["J_v_sum_minus_rule"], 4),
             ", ".join(f"{v:+.4f}" for v in g["J_v_sum_minus_rule"]["per_seed"])]
            for label, g in groups.items() if "J_v_sum_minus_rule" in g]
    if not rows:
        return None
    return md_table(["policy", "J_v summed - rule, mean [95 % t-CI]", "per training seed"],
                    rows)


def _unstable_counts(summary: Mapping[str, Any],
                     episodes: Sequence[Mapping[str, str]]) -> dict[str, int | None]:
    from_summary = summary.get("unstable")
    from_csv: Counter[str] = Counter(r.get("policy", "") for r in episodes if is_unstable(r))
    out: dict[str, int | None] = {}
    for p in policy_names(summary):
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
    for label, members in table_entries(summary, grouped):
        unst = [counts[p] for p in members]
        n_unst = None if any(n is None for n in unst) else sum(n for n in unst if n is not None)
        n_ep, n_seeds = NA, NA
        eps = []
        for p in members:
            stats = summary["policies"].get(p)
            if isinstance(stats, Mapping):
                for s in stats.values():
                    if isinstance(s, Mapping) and "n_episodes" in s:
                        eps.append(int(s["n_episodes"]))
                        n_seeds = str(s.get("n_seeds", NA))
                        break
        if eps:
            n_ep = str(sum(eps))
        if label in policy_groups(summary):
            n_seeds = f"{len(members)} training"
        total = sum(totals.get(p, 0) for p in members)
        if total:
            n_unst_txt = f"{n_unst} of {total}" if n_unst is not None else NA
        else:
            n_unst_txt = str(n_unst) if n_unst is not None else NA
        why_count: Counter[str] = Counter()
        for p in members:
            why_count.update(reasons.get(p, Counter()))
        why = ", ".join(f"{k} x{v}" for k, v in sorted(why_count.items()))
        rows.append([entry_label(summary, label), n_unst_txt, n_ep, n_seeds, why or "-"])
    return md_table(headers, rows)


def format_per_load_table(summary: Mapping[str, Any]) -> str | None:
    """The headline score of every policy (a group: its seeds' mean) on every load,
    the entries sorted by their mean headline, best first."""
    per_load = summary.get("per_load")
    if not isinstance(per_load, Mapping) or not per_load:
        return None
    entries = by_headline(summary, list(dict.fromkeys(
        e for scores in per_load.values() for e in scores)))
    rows = [[load, *(_number(scores.get(e)) for e in entries)]
            for load, scores in per_load.items()]
    return md_table(["load", *entries], rows)


def format_normalized_table(summary: Mapping[str, Any]) -> str | None:
    """Each entry's normalised score, 100 (J_ref - J) / (J_ref - J_oracle) per load: the
    IQM over runs x loads with its stratified bootstrap CI, the mean, rliable's
    optimality gap, each training seed's IQM, the worst load."""
    norm = summary.get("normalized")
    if not isinstance(norm, Mapping) or not norm.get("entries"):
        return None
    rows = []
    for e, d in _best_first(norm["entries"], "iqm"):
        worst = d["worst_load"]
        seeds = ", ".join(f"{v:.1f}" for v in d.get("per_seed", []))
        name = e + (" (privileged)" if e == norm.get("oracle") else "") + (
            " (the reference)" if e == norm.get("reference") else "")
        rows.append([name, _one_decimal(d["iqm"], d["iqm_ci_low"], d["iqm_ci_high"]),
                     f"{d['mean']:.1f}",
                     _one_decimal(d["optimality_gap"], d["optimality_gap_ci_low"],
                                  d["optimality_gap_ci_high"]),
                     seeds, f"{worst} ({d['per_load'][worst]:.1f})", str(d["n_loads"])])
    return md_table(["policy", "normalised IQM [95 % CI]", "mean", "optimality gap",
                     "per training seed", "worst load", "loads"], rows)


def _best_first(entries: Mapping[str, Mapping[str, Any]],
                key: str) -> list[tuple[str, Mapping[str, Any]]]:
    """The entries, highest ``key`` first (a stable sort: ties keep their order)."""
    return sorted(entries.items(), key=lambda item: -float(item[1][key]))


def _one_decimal(point: float, low: float | None, high: float | None) -> str:
    """A normalised value (a 0-100 scale) with its interval, one decimal."""
    if low is None or high is None:
        return f"{point:.1f}"
    return f"{point:.1f} [{low:.1f}, {high:.1f}]"


def _number(v: Any) -> str:
    x = finite_number(v)
    if x is None:
        return NA
    return f"{x:.{3 if abs(x) < 10 else 2 if abs(x) < 100 else 1}f}"


def gap_unresolved_reason(gap: Mapping[str, Any]) -> str:
    """Why a gap closed's denominator (the best baseline minus the oracle) is unresolved:
    its paired interval includes zero, or it is below the MIN_SPAN resolution of B."""
    from washenv.evaluation.stats.normalized import MIN_SPAN

    if gap["gap_ci_low"] <= 0.0:
        return "its CI includes zero"
    return (f"it is {100 * gap['gap'] / gap['baseline_mean']:.2g} % of B, below the "
            f"{100 * MIN_SPAN:g} % resolution")


def format_gap_table(summary: Mapping[str, Any]) -> str | None:
    """Each entry's gap closed between the best baseline and the privileged oracle; None
    without an oracle, or when the gap's denominator is unresolved (the report then says
    "within noise")."""
    gap = summary.get("gap_closed")
    if not isinstance(gap, Mapping) or not gap.get("resolved") or not gap.get("entries"):
        return None
    rows = []
    for e, d in _best_first(gap["entries"], "gap_closed"):
        cell = (format_ci({"mean": d["gap_closed"], "ci_low": d.get("ci_low"),
                           "ci_high": d.get("ci_high")})
                if "n_seeds" in d else f"{d['gap_closed']:.2f}")
        seeds = ", ".join(f"{v:.2f}" for v in d.get("per_seed", []))
        rows.append([e + (" (privileged)" if e == gap["oracle"] else ""), cell, seeds])
    return md_table(["policy", "gap closed", "per training seed"], rows)
