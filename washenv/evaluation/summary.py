"""summary.json: per policy and metric, mean, IQM and a 95 % bootstrap CI over seeds;
the Table 4 improvement over ``uncontrolled``, paired on the same (load, seed); and, for
learned policies, groups over training seeds.

A group is every ``ppo:DIR`` policy whose model.json names the same training config:
each member (one training seed) is reduced to its mean over the evaluation episodes, and
the group's interval is a Student-t 95 % interval over those per-seed means, with the
training seed as the replication unit. ``J_v_sum`` (eq. 23 summed over the six signals)
and its paired difference from ``rule`` on the same episodes are added, and
``ended_early``: 100 for an episode the env terminated (walked, lift-off, tub strike),
else 0, so its mean is the percentage of episodes ended early. An episode's ground truth
stops accumulating where it ends, so slip and lift-off compare fairly only beside it.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from washenv import metrics
from washenv.evaluation.harness import METRIC_COLUMNS
from washenv.evaluation.stats import summarize, t_interval
from washenv.io import atomic_write_text

BOOT_SEED = 12345  # the bootstrap's own stream: the same rows give the same CIs
N_BOOT = 2000


def _by_seed(rows: list[dict[str, Any]], col: str) -> dict[int, list[float]]:
    out: dict[int, list[float]] = {}
    for r in rows:
        out.setdefault(r["seed"], []).append(float(r[col]))
    return out


def improvement(controlled: list[dict[str, Any]], uncontrolled: list[dict[str, Any]],
                signal: str, rng: np.random.Generator) -> dict[str, float]:
    """100 (1 - mean_c / mean_u) on the episodes both ran, with a paired seed bootstrap."""
    col = f"J_v_{signal}"
    u = {(r["load"], r["seed"]): float(r[col]) for r in uncontrolled}
    pairs = [(float(r[col]), u[(r["load"], r["seed"])]) for r in controlled
             if (r["load"], r["seed"]) in u]
    if not pairs:
        return {"mean": float("nan"), "ci_low": float("nan"), "ci_high": float("nan"), "n": 0}
    c = np.array([p[0] for p in pairs])
    v = np.array([p[1] for p in pairs])
    idx = rng.integers(0, len(c), size=(N_BOOT, len(c)))
    boot = 100.0 * (1.0 - c[idx].mean(axis=1) / v[idx].mean(axis=1))
    lo, hi = np.quantile(boot, [0.025, 0.975])
    return {"mean": metrics.improvement_percent(float(c.mean()), float(v.mean())),
            "ci_low": float(lo), "ci_high": float(hi), "n": len(c)}


J_V_SUM = "J_v_sum"
ENDED_EARLY = "ended_early"
DERIVED_COLUMNS = (J_V_SUM, ENDED_EARLY)
HEADLINE = "headline"
#: The baselines every policy is compared with, paired on the same episodes.
BASELINES = ("uncontrolled", "rule", "rule:calibrated", "fixed:best", "schedule:tuned",
             "resonance")


def _with_derived(row: dict[str, Any]) -> dict[str, Any]:
    if row["unstable"]:
        return {**row, J_V_SUM: float("nan"), ENDED_EARLY: float("nan")}
    return {**row, J_V_SUM: sum(float(row[f"J_v_{s}"]) for s in metrics.SIGNALS),
            ENDED_EARLY: 100.0 if str(row.get("termination") or "").strip() else 0.0}


def charge_catastrophes(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """An episode the env ended early (the cabinet tipped, or a training-style
    termination) is a failure: its headline becomes at least the worst headline any
    policy scored on that load in this run, so ending that way never pays."""
    worst: dict[str, float] = {}
    for r in rows:
        v = float(r.get(HEADLINE, "nan") or "nan")
        if not r["unstable"] and math.isfinite(v):
            worst[r["load"]] = max(worst.get(r["load"], v), v)
    out = []
    for r in rows:
        ended = str(r.get("termination") or "").strip() and not r["unstable"]
        if ended and r["load"] in worst:
            r = {**r, HEADLINE: max(float(r[HEADLINE] or "nan"), worst[r["load"]]),
                 "charged": True}
        out.append(r)
    return out


def worst_load(rows: list[dict[str, Any]], col: str) -> dict[str, Any] | None:
    """The load with the highest (worst) mean of a cost column, and that mean."""
    by_load: dict[str, list[float]] = {}
    for r in rows:
        v = float(r[col])
        if math.isfinite(v):
            by_load.setdefault(r["load"], []).append(v)
    if not by_load:
        return None
    name = max(by_load, key=lambda k: float(np.mean(by_load[k])))
    return {"load": name, "value": float(np.mean(by_load[name]))}


def paired_difference(a: list[dict[str, Any]], b: list[dict[str, Any]], col: str,
                      rng: np.random.Generator) -> dict[str, Any] | None:
    """mean(a - b) of ``col`` over the (load, seed) episodes both ran, with a 95 %
    bootstrap CI over those episodes and the share of episodes where a is lower."""
    vb = {(r["load"], r["seed"]): float(r[col]) for r in b}
    d = np.array([float(r[col]) - vb[(r["load"], r["seed"])] for r in a
                  if (r["load"], r["seed"]) in vb])
    d = d[np.isfinite(d)]
    if d.size == 0:
        return None
    idx = rng.integers(0, d.size, size=(N_BOOT, d.size))
    lo, hi = np.quantile(d[idx].mean(axis=1), [0.025, 0.975])
    return {"mean": float(d.mean()), "ci_low": float(lo), "ci_high": float(hi),
            "n": int(d.size), "lower_share": float(np.mean(d < 0))}


def policy_group(spec: str) -> tuple[str, int] | None:
    """(group label, training seed) of a ``ppo:DIR`` export; None for anything else."""
    if not spec.startswith("ppo:"):
        return None
    try:
        meta = json.loads((Path(spec[4:]) / "model.json").read_text())
        return f"PPO-{meta['config']['name']}", int(meta["seed"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def build_groups(stable: dict[str, list[dict[str, Any]]]) -> dict[str, Any]:
    members: dict[str, dict[int, str]] = {}
    for p in stable:
        g = policy_group(p)
        if g is not None and stable[p]:
            members.setdefault(g[0], {})[g[1]] = p
    rule = {(r["load"], r["seed"]): r for r in stable.get("rule", [])}
    groups: dict[str, Any] = {}
    for label, by_seed in members.items():
        policies = [by_seed[s] for s in sorted(by_seed)]
        entry: dict[str, Any] = {"policies": policies, "training_seeds": sorted(by_seed),
                                 "metrics": {}}
        for col in (*METRIC_COLUMNS, *DERIVED_COLUMNS):
            means = [float(np.mean([float(r[col]) for r in stable[p]])) for p in policies]
            entry["metrics"][col] = t_interval(means)
        if rule:
            diffs = []
            for p in policies:
                d = [r[J_V_SUM] - rule[(r["load"], r["seed"])][J_V_SUM] for r in stable[p]
                     if (r["load"], r["seed"]) in rule]
                if d:
                    diffs.append(float(np.mean(d)))
            if len(diffs) == len(policies):
                entry["J_v_sum_minus_rule"] = t_interval(diffs)
        for base in BASELINES:
            ref = {(r["load"], r["seed"]): r for r in stable.get(base, [])}
            if not ref:
                continue
            diffs = []
            for p in policies:
                d = [float(r[HEADLINE]) - float(ref[(r["load"], r["seed"])][HEADLINE])
                     for r in stable[p] if (r["load"], r["seed"]) in ref]
                d = [v for v in d if math.isfinite(v)]
                if d:
                    diffs.append(float(np.mean(d)))
            if len(diffs) == len(policies):
                entry.setdefault("headline_minus", {})[base] = t_interval(diffs)
        groups[label] = entry
    return groups


def build_summary(rows: list[dict[str, Any]], config: dict[str, Any]) -> dict[str, Any]:
    rng = np.random.default_rng(BOOT_SEED)
    rows = charge_catastrophes([_with_derived(r) for r in rows])
    policies = list(dict.fromkeys(r["policy"] for r in rows))
    stable = {p: [r for r in rows if r["policy"] == p and not r["unstable"]] for p in policies}
    summary: dict[str, Any] = {"metrics": [*METRIC_COLUMNS, *DERIVED_COLUMNS], "policies": {},
                               "unstable": {}, "config": config}
    for p in policies:
        summary["unstable"][p] = sum(1 for r in rows if r["policy"] == p and r["unstable"])
        summary["policies"][p] = {}
        for col in (*METRIC_COLUMNS, *DERIVED_COLUMNS):
            vals = [r for r in stable[p] if not math.isnan(float(r[col]))]
            if vals:
                summary["policies"][p][col] = summarize(_by_seed(vals, col), rng, n_boot=N_BOOT,
                                                        iqm_ci=col == HEADLINE)
        worst = worst_load(stable[p], HEADLINE) if stable[p] else None
        if worst is not None and HEADLINE in summary["policies"][p]:
            summary["policies"][p]["headline"]["worst_load"] = worst
    summary["paired_headline"] = {
        p: {b: d for b in BASELINES if b in stable and b != p
            and (d := paired_difference(stable[p], stable[b], HEADLINE, rng)) is not None}
        for p in policies}
    if "uncontrolled" in stable:
        summary["improvement_vs_uncontrolled"] = {
            p: {s: improvement(stable[p], stable["uncontrolled"], s, rng)
                for s in metrics.SIGNALS}
            for p in policies if p != "uncontrolled"}
    groups = build_groups(stable)
    if groups:
        summary["groups"] = groups
    return summary


def write_summary(out: Path, rows: list[dict[str, Any]], config: dict[str, Any]) -> Path:
    summary = build_summary(rows, config)
    path = Path(out) / "summary.json"
    atomic_write_text(path, json.dumps(summary, indent=2, allow_nan=True))
    return path
