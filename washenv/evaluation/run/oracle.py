"""The privileged oracle of each task: per load, the best plan of a grid.

It knows the true load but not the outcome of future random draws (the redistributions'
new lumps, the sensors' noise): per load it takes the plan, from the grid of
:func:`oracle_plans`, with the best mean score over that load's evaluation episodes
(each load runs on one seed or several: ``--episodes`` a multiple of the set's size), and
its score on the load is that mean. ``--policy oracle`` runs the grid; the summary derives
the oracle from the plans' episodes (:func:`oracle_rows`) and reports it as the upper
reference, marked privileged and never ranked.

SpinControl's plans (washenv_agents.spin_baselines.SpinPlan) know what the physics uses:

- ``plan:0@R[/L@B]``: no redistribution, straight to set-point R (R = 93 never leaves the
  distribution plateau), the dampers at schedule:tuned's levels (2 below 270 rpm, 11
  above) or stiff (level L below B rpm);
- ``plan:K<U,C@R|F``: redistribute while the *true* static unbalance is above U kg m or
  the true couple above C kg m (the two moments the rigid-body response, the floor force
  and the walking depend on), at most K times, then set-point R, or F when K
  redistributions leave the truth above the thresholds. Keyed on the truth after each
  redistribution's draw, it needs no grid over K: it stops as soon as a draw came out
  well, which a fixed K cannot, and it sees the couple that the torque ripple (and so the
  firmware) cannot.

Selecting on the same episodes it is scored on makes the oracle optimistic by the noise of
a best-of-N choice (N plans); the report gives its seeds.

SpinCycle's oracle is the same over a band-profile grid (:func:`spin_cycle_plans`): a
stiff level below a breakpoint and the softest above, 5 levels x 5 breakpoints around
``schedule:tuned``, the per-load best of which is the headroom a load-aware damper policy
could win on the paper's task.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

ORACLE = "oracle"
ORACLE_CAPS = (93.0, 400.0, 800.0, 1100.0, 1400.0)
#: The fixed plans' dampers: schedule:tuned's, or stiff (level 0) through the whole
#: resonance band, to 400 rpm.
ORACLE_DAMPERS = ("", "0@400")
#: The adaptive plans: up to ORACLE_ATTEMPTS redistributions while the true static
#: unbalance is above U or the true couple above C (kg m; None: the static alone), then
#: full speed, or the plateau (ORACLE_FALLBACK_RPM) if the truth is still above them.
ORACLE_ATTEMPTS = 8
ORACLE_UNTIL_KGM = (0.08, 0.12, 0.16, 0.20)
ORACLE_UNTIL_COUPLE_KGM = (0.10, 0.15, 0.20, 0.30, None)
ORACLE_FALLBACK_RPM = 93.0
#: Adaptive plans to lower tops, for loads that walk even when balanced (a slippery floor).
ORACLE_LOW_TOPS = ((0.12, 0.15, 800.0), (0.12, 0.15, 1100.0))
PLAN_PREFIX = "plan:"


SPIN_CYCLE_LEVELS = (0, 1, 2, 3, 4)
SPIN_CYCLE_BREAKPOINTS = (230, 250, 270, 290, 310)


def oracle_plans() -> list[str]:
    """SpinControl's grid (the module docstring): 5 top speeds with schedule:tuned's
    dampers and full speed with stiff ones (6 fixed plans), 4 x 5 adaptive plans to full
    speed on the true static and couple unbalance, and 2 adaptive plans to lower tops:
    28 plans."""
    top = ORACLE_CAPS[-1]
    fixed = [f"{PLAN_PREFIX}0@{cap:g}" for cap in ORACLE_CAPS]
    fixed += [f"{PLAN_PREFIX}0@{top:g}/{d}" for d in ORACLE_DAMPERS if d]
    adaptive = [_adaptive(u, c, top) for u in ORACLE_UNTIL_KGM
                for c in ORACLE_UNTIL_COUPLE_KGM]
    return fixed + adaptive + [_adaptive(u, c, r) for u, c, r in ORACLE_LOW_TOPS]


def _adaptive(until_kgm: float, couple_kgm: float | None, top_rpm: float) -> str:
    couple = "" if couple_kgm is None else f",{couple_kgm:g}"
    return (f"{PLAN_PREFIX}{ORACLE_ATTEMPTS}<{until_kgm:g}{couple}@{top_rpm:g}"
            f"|{ORACLE_FALLBACK_RPM:g}")


def spin_cycle_plans() -> list[str]:
    """SpinCycle's grid: level L below B rpm, the softest (11) above."""
    return [f"schedule:{lv}@{b},11" for lv in SPIN_CYCLE_LEVELS for b in SPIN_CYCLE_BREAKPOINTS]


def oracle_grid(env_id: str) -> list[str]:
    """The oracle's grid for a run of env ``env_id``: SpinControl's plans, or SpinCycle's
    band profiles."""
    from washenv import SPIN_CONTROL_ID

    return oracle_plans() if env_id == SPIN_CONTROL_ID else spin_cycle_plans()


def is_plan(policy: str, grid: Iterable[str] = ()) -> bool:
    """Whether ``policy`` is a grid member: SpinControl's ``plan:`` specs, or one of
    ``grid`` (the run's config records it)."""
    return policy.startswith(PLAN_PREFIX) or policy in set(grid)


def oracle_rows(rows: Iterable[Mapping[str, Any]], score: str = "headline",
                grid: Iterable[str] = ()) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """The oracle's episodes (per load, the rows of its best plan, relabelled "oracle")
    and its choices: load -> {"plan", "mean", "plans": every plan's mean}. Empty unless
    the rows hold at least two plans; a plan with an unstable episode on a load is not
    chosen there."""
    grid = list(grid)
    by_load: dict[str, dict[str, list[Mapping[str, Any]]]] = {}
    for r in rows:
        if is_plan(str(r["policy"]), grid):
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
