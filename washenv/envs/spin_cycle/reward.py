"""SpinCycle's reward: each control step's terms (washenv.rewards) and their weighted
sum, and the charge for the steps an early end cuts off.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from washenv import metrics
from washenv.envs.spin_cycle.observation import SIGNAL_SCALES
from washenv.envs.spin_cycle.simulation import StepSamples
from washenv.plant import kernel
from washenv.plant.truth import GroundTruth
from washenv.profiles import SpinProfile
from washenv.rewards import failure_cost, j_v_term, walk_term
from washenv.score import HeadlineScore

# eq. 23 summed over the signals as the paper reports them: deg and deg/s^2, unweighted.
PAPER_UNITS: dict[str, float] = dict.fromkeys(SIGNAL_SCALES, 1.0)

TruthSums = tuple[float, float, float, float]


def truth_sums(truth: GroundTruth) -> TruthSums:
    """Physics steps, sum of squared dynamic floor force, slip (m), strike impulse."""
    a = truth.acc
    return (float(a[kernel.STEPS]), float(a[kernel.SUM_FLOOR_V2] + a[kernel.SUM_FLOOR_H2]),
            truth.slip, float(a[kernel.STRIKE_IMPULSE]))


class StepReward:
    """The reward of each control step of an episode, and the worst one so far."""

    def __init__(self, weights: Mapping[str, float], score: HeadlineScore | None,
                 profile: SpinProfile, dt: float) -> None:
        self._weights = weights
        self._score = score
        self._profile_steps = round(profile.duration / dt)
        self._failure_cost = failure_cost(weights)
        self._prev_slip = self._prev_lift = 0.0
        self._prev_truth: TruthSums = (0.0, 0.0, 0.0, 0.0)
        self._worst = 0.0

    def reset(self, truth: GroundTruth) -> None:
        """Start an episode: increments are taken from ``truth`` (the plant's, just reset)."""
        self._prev_slip = 0.0
        self._prev_lift = 0.0
        self._prev_truth = truth_sums(truth)
        self._worst = 0.0

    def step(self, samples: StepSamples, truth: GroundTruth) -> tuple[float, dict[str, float]]:
        """This step's reward and its terms (all of them, weighted or not)."""
        terms = self.terms(samples, truth)
        reward = float(sum(w * terms[k] for k, w in self._weights.items()))
        self._worst = min(self._worst, reward)
        return reward, terms

    def terms(self, samples: StepSamples, truth: GroundTruth) -> dict[str, float]:
        omegas_p, omegas_m, thetas, alphas = samples
        terms = {"j_omega": float(np.mean(omegas_p)) / 1000.0 if omegas_p else 0.0,
                 "j_omega_measured": float(np.mean(omegas_m)) / 1000.0 if omegas_m else 0.0}
        if thetas:
            th = np.abs(np.array(thetas)).mean(axis=0)
            al = np.abs(np.array(alphas)).mean(axis=0)
            means = dict(zip(metrics.SIGNALS, [*th, *al], strict=True))
            terms["j_v"] = j_v_term(means, SIGNAL_SCALES)
            terms["j_v_paper"] = j_v_term(means, PAPER_UNITS)
        else:
            terms["j_v"] = terms["j_v_paper"] = 0.0
        terms["walk"] = walk_term(truth.slip - self._prev_slip,
                                  truth.lift_off_time - self._prev_lift)
        self._prev_slip, self._prev_lift = truth.slip, truth.lift_off_time
        sums = truth_sums(truth)
        if self._score is not None:
            steps, floor2, slip, impulse = (b - a for a, b in zip(self._prev_truth, sums,
                                                                   strict=True))
            terms["headline"] = -self._score.step_cost(floor2 / max(steps, 1.0),
                                                       steps / self._profile_steps,
                                                       1e3 * slip, impulse)
        else:
            terms["headline"] = 0.0
        self._prev_truth = sums
        return terms

    def charge_rest(self, steps_left: int) -> tuple[int, float]:
        """The control steps an early end cuts off (those not yet rewarded) and their
        charge: each at the worst reward so far (if negative) minus the failure cost,
        so that ending early never raises the return."""
        steps = max(0, steps_left)
        return steps, steps * (self._worst - self._failure_cost)
