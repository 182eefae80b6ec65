"""summary.json: per policy and metric, mean, IQM and a 95 % bootstrap CI over seeds;
the Table 4 improvement over ``uncontrolled``, paired on the same (load, seed)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from washenv import metrics
from washenv.evaluation.harness import METRIC_COLUMNS, atomic_write_text
from washenv.evaluation.stats import summarize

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


def build_summary(rows: list[dict[str, Any]], config: dict[str, Any]) -> dict[str, Any]:
    rng = np.random.default_rng(BOOT_SEED)
    policies = list(dict.fromkeys(r["policy"] for r in rows))
    stable = {p: [r for r in rows if r["policy"] == p and not r["unstable"]] for p in policies}
    summary: dict[str, Any] = {"metrics": list(METRIC_COLUMNS), "policies": {}, "unstable": {},
                               "config": config}
    for p in policies:
        summary["unstable"][p] = sum(1 for r in rows if r["policy"] == p and r["unstable"])
        summary["policies"][p] = {}
        for col in METRIC_COLUMNS:
            vals = [r for r in stable[p] if not math.isnan(float(r[col]))]
            if vals:
                summary["policies"][p][col] = summarize(_by_seed(vals, col), rng, n_boot=N_BOOT)
    if "uncontrolled" in stable:
        summary["improvement_vs_uncontrolled"] = {
            p: {s: improvement(stable[p], stable["uncontrolled"], s, rng)
                for s in metrics.SIGNALS}
            for p in policies if p != "uncontrolled"}
    return summary


def write_summary(out: Path, rows: list[dict[str, Any]], config: dict[str, Any]) -> Path:
    summary = build_summary(rows, config)
    path = Path(out) / "summary.json"
    atomic_write_text(path, json.dumps(summary, indent=2, allow_nan=True))
    return path
