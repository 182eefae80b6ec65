"""SpinCycle's reward: each control step's terms (washenv.rewards) and their weighted
sum, the charge for the steps an early end cuts off, and why an episode ends.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from washenv import metrics
from washenv.envs.core.base import TIPPED, StepSamples
from washenv.envs.core.signals import SIGNAL_SCALES
from washenv.envs.spin_cycle.cycle_config import SpinCycleConfig
from washenv.plant.truth import GroundTruth
from washenv.rewards import failure_cost, j_v_term, walk_term
from washenv.score import HeadlineScore

# eq. 23 summed over the signals as the paper reports them: deg and deg/s^2, unweighted.
PAPER_UNITS: dict[str, float] = dict.fromkeys(SIGNAL_SCALES, 1.0)


class StepReward:
    """The reward of each control step of an episode, and the worst one so far.

    The ``headline`` term telescopes: with S_t the headline score of the episode so far,
    its floor RMS normalised over the physics steps of a whole episode
    (``whole_steps``), the step's term is S_{t-1} - S_t. Over a whole episode the terms
    sum to S_0 - S_T = -score exactly (up to rounding), so the return a learner
    maximises is minus the benchmark's score, and the shaping stays dense.
    """

    def __init__(self, weights: Mapping[str, float], score: HeadlineScore | None,
                 whole_steps: int) -> None:
        self._weights = weights
        self._score = score
        self._whole_steps = max(int(whole_steps), 1)
        self._failure_cost = failure_cost(weights)
        self._prev_slip = self._prev_lift = 0.0
        self._prev_score = 0.0
        self._worst = 0.0

    def reset(self, truth: GroundTruth) -> None:
        """Start an episode (``truth`` is the plant's, just reset)."""
        self._prev_slip = 0.0
        self._prev_lift = 0.0
        self._prev_score = self.score_so_far(truth)
        self._worst = 0.0

    def score_so_far(self, truth: GroundTruth) -> float:
        """S_t: the headline score of the episode so far, its floor RMS taken over a whole
        episode's physics steps (0 without a score)."""
        if self._score is None:
            return 0.0
        return sum(self._score.terms(*truth.score_inputs(self._whole_steps)).values())

    def step(self, samples: StepSamples, truth: GroundTruth) -> tuple[float, dict[str, float]]:
        """This step's reward and its terms (all of them, weighted or not)."""
        terms = self.terms(samples, truth)
        reward = float(sum(w * terms[k] for k, w in self._weights.items()))
        self._worst = min(self._worst, reward)
        return reward, terms

    def terms(self, samples: StepSamples, truth: GroundTruth) -> dict[str, float]:
        omegas_p, omegas_m, thetas, alphas, _ = samples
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
        score = self.score_so_far(truth)
        terms["headline"] = self._prev_score - score
        self._prev_score = score
        return terms

    def charge_rest(self, steps_left: int) -> tuple[int, float]:
        """The control steps an early end cuts off (those not yet rewarded) and their
        charge: each at the worst reward so far (if negative) minus the failure cost,
        so that ending early never raises the return."""
        steps = max(0, steps_left)
        return steps, steps * (self._worst - self._failure_cost)




def termination_reasons(truth: GroundTruth, config: SpinCycleConfig) -> list[str]:
    """Why the episode ends now: a tipped cabinet always, the rest if ``terminate_on``
    names them (empty: it goes on)."""
    reasons = []
    if truth.max_tilt > math.radians(config.max_tilt_deg):
        reasons.append(TIPPED)
    on = config.terminate_on
    if "walked" in on and truth.drift > config.max_walk:
        reasons.append("walked")
    if "lift_off" in on and truth.max_lift_off_run > config.max_lift_off:
        reasons.append("lift_off")
    if "tub_strike" in on and truth.strikes > 0:
        reasons.append("tub_strike")
    return reasons
