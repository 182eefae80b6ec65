"""Reward terms for SpinCycle, built on washenv.metrics; selectable and weightable.

Each term is a per-control-step number; the env's reward is a weighted sum of terms.
- ``j_omega``: the paper-style walking margin, mean omega_walk (eq. 19, commanded
  forces, Table 2 geometry) over the step's IMU samples, in krpm. Maximising it learns
  "always the softest level" (see metrics.py): kept as the paper's objective.
- ``j_omega_measured``: the same index from the simulated suspension forces and the
  simulated machine's geometry, in krpm.
- ``j_v``: minus the sum over the six signals of |K| / scale_K, averaged over the step's
  samples (eq. 23 per step, normalised so that each signal weighs about the same).
- ``j_v_paper``: minus the plain sum over the six signals of |K| in the paper's units
  (deg, deg/s^2): its episode mean is minus J_v summed over the signals (Tables 3-4).
- ``walk``: minus the ground truth: foot sliding (mm) plus lift-off time (s, times 10)
  during the step.
- ``headline``: minus the step's share of the headline score (washenv.score), computed
  by the env from the plant's ground-truth sums.
"""

from __future__ import annotations

from collections.abc import Mapping

REWARD_TERMS = ("j_omega", "j_omega_measured", "j_v", "j_v_paper", "walk", "headline")
PRESETS: dict[str, dict[str, float]] = {
    "j_omega": {"j_omega": 1.0},
    "j_omega_measured": {"j_omega_measured": 1.0},
    "j_v": {"j_v": 1.0},
    "j_v_paper": {"j_v_paper": 1.0},
    "walk": {"walk": 1.0},
    "combined": {"j_v": 1.0, "walk": 1.0},
    "headline": {"headline": 1.0},
}
LIFT_OFF_WEIGHT = 10.0  # reward units per second of lift-off, against 1 per mm of slip
#: Per control step, what each cost term is charged for every step an early termination
#: cuts off (on top of the episode's worst step): j_v at the observation clip (six
#: signals at 10 scales), j_v_paper at the same clip in the paper's units (3 x 20 deg +
#: 3 x 5 deg/s^2), walk at 100 mm of slip per step, headline at 10 (a whole-profile
#: episode of the uncontrolled machine scores about 1-30 in all). The j_omega terms are
#: rewards, not costs: ending early forfeits them, so they are charged nothing.
FAILURE_COST: dict[str, float] = {"j_omega": 0.0, "j_omega_measured": 0.0, "j_v": 60.0,
                                  "j_v_paper": 75.0, "walk": 100.0, "headline": 10.0}


def resolve_weights(reward: str | Mapping[str, float]) -> dict[str, float]:
    """A preset name or a mapping term -> weight; ValueError naming what is allowed."""
    if isinstance(reward, str):
        if reward not in PRESETS:
            raise ValueError(f"reward = {reward!r}: must be one of {sorted(PRESETS)} or a "
                             f"mapping of weights over {list(REWARD_TERMS)}")
        return dict(PRESETS[reward])
    if not isinstance(reward, Mapping) or not reward:
        raise ValueError(f"reward = {reward!r}: must be a preset name or a non-empty mapping")
    weights = {}
    for k, w in reward.items():
        if k not in REWARD_TERMS:
            raise ValueError(f"reward term {k!r}: must be one of {list(REWARD_TERMS)}")
        if isinstance(w, bool) or not isinstance(w, int | float) or w != w:
            raise ValueError(f"reward weight {k} = {w!r}: must be a number")
        weights[k] = float(w)
    return weights


def failure_cost(weights: Mapping[str, float]) -> float:
    """The per-step failure cost of a reward's weights (>= 0; see FAILURE_COST)."""
    return sum(max(w, 0.0) * FAILURE_COST[k] for k, w in weights.items())


def j_v_term(abs_means: Mapping[str, float], scales: Mapping[str, float]) -> float:
    return -sum(abs_means[k] / scales[k] for k in abs_means)


def walk_term(slip_increment_m: float, lift_off_increment_s: float) -> float:
    return -(1e3 * slip_increment_m + LIFT_OFF_WEIGHT * lift_off_increment_s)
