"""The privileged oracle of each task: per load, the best plan of a grid.

It knows the true load but not the outcome of future random draws (the redistributions'
new lumps, the sensors' noise): per load it takes the plan, from the grid of
:func:`oracle_grid`, with the best mean score over that load's evaluation episodes
(each load runs on one seed or several: ``--episodes`` a multiple of the set's size), and
its score on the load is that mean. ``--policy oracle`` runs the grid; the summary derives
the oracle from the plans' episodes (:func:`oracle_rows`) and reports it as the upper
reference, marked privileged and never ranked.

The grids are the agents' (``washenv_agents.oracle_grids``, registered with the policy
registry). SpinControl's plans (washenv_agents.spin_control.control_baselines.SpinPlan)
know what the physics uses:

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

SpinCycle's oracle is the same over a band-profile grid: a
stiff level below a breakpoint and the softest above, 5 levels x 5 breakpoints around
``schedule:tuned``, the per-load best of which is the headroom a load-aware damper policy
could win on the paper's task.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

ORACLE = "oracle"
#: The family of the privileged plans (SpinControl's ``plan:`` specs): a member of the
#: oracle's grid even where a run's config names none.
PLAN_PREFIX = "plan:"


def oracle_grid(env_id: str) -> list[str]:
    """The oracle's grid for a run of env ``env_id``, as the policy plugin that owns the
    task's policies registers it (washenv_agents.oracle_grids: SpinControl's plans,
    SpinCycle's band profiles)."""
    from washenv.policy import registry

    return registry.oracle_grid(env_id)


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
