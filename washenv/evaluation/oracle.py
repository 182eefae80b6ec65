"""SpinControl's privileged oracle: per load, the best fixed plan of a grid.

It knows the true load but not the outcome of future random draws (the redistributions'
new lumps, the sensors' noise): per load it takes the plan, from the grid of
:func:`oracle_plans`, with the best mean score over that load's evaluation episodes
(each load runs on several seeds: ``--episodes`` a multiple of the set's size), and its
score on the load is that mean. ``--policy oracle`` runs the grid; the summary derives the
oracle from the plans' episodes (:func:`oracle_rows`) and reports it as the upper
reference, marked privileged and never ranked. A plan is ``plan:K@R``: redistribute K
times, then straight up to R rpm (agents.spin.SpinPlan); R = 93 never leaves the
distribution plateau. Selecting on the same episodes it is scored on makes the oracle
optimistic by the noise of a best-of-15 choice; the README reports its seeds.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

ORACLE = "oracle"
ORACLE_CAPS = (93.0, 400.0, 800.0, 1100.0, 1400.0)
ORACLE_REDISTRIBUTIONS = (0, 1, 2)
PLAN_PREFIX = "plan:"


def oracle_plans() -> list[str]:
    """The oracle's grid: redistribute K times, then straight to a cap."""
    return [f"{PLAN_PREFIX}{k}@{cap:g}" for k in ORACLE_REDISTRIBUTIONS for cap in ORACLE_CAPS]


def is_plan(policy: str) -> bool:
    return policy.startswith(PLAN_PREFIX)


def oracle_rows(rows: Iterable[Mapping[str, Any]], score: str = "headline"
                ) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """The oracle's episodes (per load, the rows of its best plan, relabelled "oracle")
    and its choices: load -> {"plan", "mean", "plans": every plan's mean}. Empty unless
    the rows hold at least two plans; a plan with an unstable episode on a load is not
    chosen there."""
    by_load: dict[str, dict[str, list[Mapping[str, Any]]]] = {}
    for r in rows:
        if is_plan(str(r["policy"])):
            by_load.setdefault(str(r["load"]), {}).setdefault(str(r["policy"]), []).append(r)
    out: list[dict[str, Any]] = []
    choices: dict[str, Any] = {}
    for load, plans in by_load.items():
        if len(plans) < 2:
            continue
        means = {p: float(np.mean([float(r[score]) for r in rs]))
                 for p, rs in plans.items() if not any(_unstable(r) for r in rs)}
        if not means:
            continue
        best = min(means, key=means.__getitem__)
        choices[load] = {"plan": best, "mean": means[best], "plans": means}
        out += [{**r, "policy": ORACLE} for r in plans[best]]
    return out, choices


def _unstable(row: Mapping[str, Any]) -> bool:
    return str(row.get("unstable", "")).strip().lower() in ("true", "1", "yes")
