"""The privileged oracle's grids of plans, one per task (the oracle itself, per load the
best plan of its grid, is washenv.evaluation.run.oracle's). Registered with washenv's
policy registry (washenv_agents.registry), which is how the harness and the command line
find them.
"""

from __future__ import annotations

from washenv.evaluation.run.oracle import PLAN_PREFIX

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
