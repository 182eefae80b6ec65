"""The privileged oracle of each task: per load, the best plan of a grid.

It knows the true load but not the outcome of future random draws (the redistributions'
new lumps, the sensors' noise): per load it takes the plan, from the grid of
:func:`oracle_plans`, with the best mean score over that load's evaluation episodes
(each load runs on several seeds: ``--episodes`` a multiple of the set's size), and its
score on the load is that mean. ``--policy oracle`` runs the grid; the summary derives the
oracle from the plans' episodes (:func:`oracle_rows`) and reports it as the upper
reference, marked privileged and never ranked. A plan is ``plan:K@R[/L@B]``:
redistribute K times, then straight up to R rpm, the dampers at level L below B rpm and
11 above (default: schedule:tuned's 2 below 270 rpm;
washenv_agents.spin_baselines.SpinPlan); R = 93 never leaves the distribution plateau.
``plan:K<U@R`` redistributes only while the true unbalance is above U (at most K times):
a fixed K is blind to each redistribution's outcome, which the firmware measures, so
without these the grid's best could lose to the firmware on a load (it did: 8.70
against 6.88 on spin-validation-04). ``plan:K<U@R|93`` is the firmware's own logic with
the truth for its measurement: when K redistributions leave the true unbalance above U it
stays at the plateau instead of spinning up (without it, a load whose three draws all
came out heavy walked the cabinet 4 m under the oracle's plan while the firmware stayed
put). ``plan:6<U@1400|93`` is the same with six attempts: the firmware's tuned attempts
went past three once its tuner searched them, and the grid's ceiling had to follow.
Selecting on the same episodes it is scored on makes the oracle optimistic by the noise of
a best-of-48 choice; the README reports its seeds.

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
ORACLE_REDISTRIBUTIONS = (0, 1, 2)
#: The dampers of a plan: schedule:tuned's (level 2 below 270 rpm, 11 above), or stiff
#: (level 0) through the whole resonance band, to 400 rpm.
ORACLE_DAMPERS = ("", "0@400")
#: The adaptive plans: at most 3 redistributions while the true unbalance is above U
#: (kg m; the firmware's tuned threshold is 0.16), then straight to a cap that leaves the
#: plateau.
ORACLE_UNTIL_KGM = (0.08, 0.12, 0.16)
ORACLE_UNTIL_ATTEMPTS = 3
#: Where the fallback plans stay when the redistributions leave the true unbalance above U:
#: the distribution plateau (the tuned firmware's low_rpm).
ORACLE_FALLBACK_RPM = 93.0
#: The long fallback plans: up to 6 redistributions while the true unbalance is above U.
ORACLE_LONG_ATTEMPTS = 6
ORACLE_LONG_UNTIL_KGM = (0.12, 0.16, 0.20)
PLAN_PREFIX = "plan:"


SPIN_CYCLE_LEVELS = (0, 1, 2, 3, 4)
SPIN_CYCLE_BREAKPOINTS = (230, 250, 270, 290, 310)


def oracle_plans() -> list[str]:
    """SpinControl's grid: redistribute K times, then straight to a cap, with one of two
    damper schedules (30 plans); then redistribute while the true unbalance is above U,
    then straight to a cap above the plateau (12 plans); the same to full speed, staying at
    the plateau if the unbalance is still above U (3 plans), and that with up to 6
    redistributions (3 plans)."""
    fixed = [f"{PLAN_PREFIX}{k}@{cap:g}" + (f"/{d}" if d else "") for d in ORACLE_DAMPERS
             for k in ORACLE_REDISTRIBUTIONS for cap in ORACLE_CAPS]
    adaptive = [f"{PLAN_PREFIX}{ORACLE_UNTIL_ATTEMPTS}<{u:g}@{cap:g}" for u in ORACLE_UNTIL_KGM
                for cap in ORACLE_CAPS if cap > ORACLE_CAPS[0]]
    return (fixed + adaptive + _fallback_plans(ORACLE_UNTIL_ATTEMPTS, ORACLE_UNTIL_KGM)
            + _fallback_plans(ORACLE_LONG_ATTEMPTS, ORACLE_LONG_UNTIL_KGM))


def _fallback_plans(attempts: int, until_kgm: Iterable[float]) -> list[str]:
    """Up to ``attempts`` redistributions while the true unbalance is above U, then full
    speed, or the plateau if it is still above U."""
    return [f"{PLAN_PREFIX}{attempts}<{u:g}@{ORACLE_CAPS[-1]:g}|{ORACLE_FALLBACK_RPM:g}"
            for u in until_kgm]


def spin_cycle_plans() -> list[str]:
    """SpinCycle's grid: level L below B rpm, the softest (11) above."""
    return [f"schedule:{lv}@{b},11" for lv in SPIN_CYCLE_LEVELS for b in SPIN_CYCLE_BREAKPOINTS]


def oracle_grid(wet: bool) -> list[str]:
    """The oracle's grid for a run on wet loads (SpinControl) or dry ones (SpinCycle)."""
    return oracle_plans() if wet else spin_cycle_plans()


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
