"""summary.json's per-load scores and normalised scores (the structural-control
benchmarks' way: every controller against the uncontrolled response and a reference).

- ``per_load[load][entry]``: the headline score of every policy on every load (a group
  of learned policies: the mean over its training seeds).
- ``normalized``: per entry and load, ``(zero - entry) / (zero - reference)``, 0 for the
  zero baseline (SpinCycle's uncontrolled machine, SpinControl's ``full``) and 1 for the
  reference, higher is better. The reference is the best baseline of the run (the
  lowest mean headline, the zero excluded), the same on every load; above 1, an entry
  beats it.
  A load where the reference does not improve on the uncontrolled machine (by more than
  1e-9 of its score) has no normalised score and is counted in ``n_undefined``. Per
  entry: the mean and the IQM over loads, each with a 95 % percentile bootstrap over
  loads (the loads are the tasks; a group's value on a load is its seeds' mean).
- ``gap_closed`` (when the run holds the privileged ``oracle``, SpinControl's): per entry,
  ``(B - X) / (B - oracle)`` of the means over the loads, B the best baseline of the run
  (the structural-control benchmarks' normalised criterion): 0 ties the best baseline,
  1 closes the whole gap to the oracle. A group's is each training seed's, with the
  mean and a Student-t 95 % interval over the seeds.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from washenv.evaluation.run.schema import BASELINES, ZERO_BASELINES
from washenv.evaluation.stats.estimators import iqm, stream

HEADLINE = "headline"
N_BOOT = 2000
BOOT_SEED = 54321  # its own stream: adding these leaves every other interval as it was


def per_load_means(rows: list[dict[str, Any]], col: str = HEADLINE) -> dict[str, float]:
    """The mean of ``col`` per load over the finite rows, in the rows' load order."""
    out: dict[str, list[float]] = {}
    for r in rows:
        v = float(r[col])
        if math.isfinite(v):
            out.setdefault(r["load"], []).append(v)
    return {k: float(np.mean(v)) for k, v in out.items()}


def per_load_scores(stable: Mapping[str, list[dict[str, Any]]],
                    groups: Mapping[str, Any]) -> dict[str, dict[str, float]]:
    """load -> entry -> headline: each policy in no group, and each group (the mean of
    its seeds' scores on the load, over the seeds that ran it)."""
    grouped = {m for g in groups.values() for m in g["policies"]}
    entries: dict[str, dict[str, float]] = {}
    for p, rows in stable.items():
        if p not in grouped and (by_load := per_load_means(rows)):
            entries[p] = by_load
    for label, g in groups.items():
        members = [per_load_means(stable[p]) for p in g["policies"]]
        loads = dict.fromkeys(ld for m in members for ld in m)
        entries[label] = {ld: float(np.mean([m[ld] for m in members if ld in m]))
                          for ld in loads}
    loads = dict.fromkeys(ld for e in entries.values() for ld in e)
    return {ld: {e: v[ld] for e, v in entries.items() if ld in v} for ld in loads}


def _interval(values: np.ndarray, statistic: Any, rng: np.random.Generator
              ) -> tuple[float | None, float | None]:
    if values.size < 2:
        return None, None
    idx = rng.integers(0, values.size, size=(N_BOOT, values.size))
    boot = np.fromiter((statistic(values[i]) for i in idx), dtype=float, count=N_BOOT)
    lo, hi = np.quantile(boot, [0.025, 0.975])
    return float(lo), float(hi)


def normalized_scores(per_load: Mapping[str, Mapping[str, float]],
                      policies: Mapping[str, Any]) -> dict[str, Any] | None:
    """The normalised scores (module docstring), or None without the uncontrolled
    machine or another baseline in the run."""
    def mean_headline(b: str) -> float:
        v = (policies.get(b) or {}).get(HEADLINE, {}).get("mean")
        return float(v) if isinstance(v, int | float) and math.isfinite(v) else math.inf

    zero = next((b for b in ZERO_BASELINES if any(b in s for s in per_load.values())), None)
    candidates = [b for b in BASELINES if b not in ZERO_BASELINES
                  and mean_headline(b) < math.inf]
    if zero is None or not candidates:
        return None
    reference = min(candidates, key=mean_headline)
    by_entry: dict[str, dict[str, float]] = {}
    undefined: list[str] = []
    for load, scores in per_load.items():
        if zero not in scores or reference not in scores:
            continue
        u, ref = scores[zero], scores[reference]
        if not u - ref > 1e-9 * max(1.0, abs(u)):
            undefined.append(load)
            continue
        for entry, v in scores.items():
            by_entry.setdefault(entry, {})[load] = (u - v) / (u - ref)
    entries: dict[str, Any] = {}
    for entry, by_load in by_entry.items():
        x = np.array(list(by_load.values()))
        rng = stream(BOOT_SEED, "normalized", entry)
        mean_lo, mean_hi = _interval(x, np.mean, rng)
        iqm_lo, iqm_hi = _interval(x, iqm, rng)
        entries[entry] = {"per_load": by_load, "mean": float(x.mean()), "ci_low": mean_lo,
                          "ci_high": mean_hi, "iqm": iqm(x), "iqm_ci_low": iqm_lo,
                          "iqm_ci_high": iqm_hi, "n_loads": int(x.size)}
    return {"reference": reference, "zero": zero, "entries": entries,
            "n_undefined": len(undefined), "undefined_loads": undefined}


def best_baseline(policies: Mapping[str, Any]) -> str | None:
    """The baseline with the lowest mean headline (the zero baselines excluded)."""
    def mean(b: str) -> float:
        v = (policies.get(b) or {}).get(HEADLINE, {}).get("mean")
        return float(v) if isinstance(v, int | float) and math.isfinite(v) else math.inf

    found = [b for b in BASELINES if b not in ZERO_BASELINES and mean(b) < math.inf]
    return min(found, key=mean) if found else None


def gap_closed(per_load: Mapping[str, Mapping[str, float]], policies: Mapping[str, Any],
               groups: Mapping[str, Any], stable: Mapping[str, list[dict[str, Any]]],
               oracle: str = "oracle") -> dict[str, Any] | None:
    """The gap closed (module docstring), or None without an oracle and a baseline."""
    from washenv.evaluation.stats.estimators import t_interval

    base = best_baseline(policies)
    loads = [ld for ld, s in per_load.items() if oracle in s and base in s]
    if base is None or not loads:
        return None
    b = float(np.mean([per_load[ld][base] for ld in loads]))
    o = float(np.mean([per_load[ld][oracle] for ld in loads]))
    if not b - o > 1e-12:
        return {"baseline": base, "oracle": oracle, "gap": b - o, "entries": {},
                "note": "the oracle does not beat the best baseline: no gap to close"}

    def closed(by_load: Mapping[str, float]) -> float | None:
        if not all(ld in by_load for ld in loads):
            return None
        return (b - float(np.mean([by_load[ld] for ld in loads]))) / (b - o)

    entries: dict[str, Any] = {}
    for entry in dict.fromkeys(e for s in per_load.values() for e in s):
        v = closed({ld: s[entry] for ld, s in per_load.items() if entry in s})
        if v is not None:
            entries[entry] = {"gap_closed": v}
    for label, g in groups.items():
        seeds = [closed(per_load_means(stable[p])) for p in g["policies"]]
        values = [float(v) for v in seeds if v is not None]
        if values and len(values) == len(seeds):
            entries[label] = {"gap_closed": float(np.mean(values)), **t_interval(values)}
    return {"baseline": base, "oracle": oracle, "baseline_mean": b, "oracle_mean": o,
            "gap": b - o, "loads": loads, "entries": entries}
