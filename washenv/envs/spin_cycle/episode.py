"""One SpinCycle episode's bookkeeping: whether it runs, its control steps, every IMU
sample's signals and walking indices, why it ends, and its summary.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from washenv import metrics
from washenv.envs.spin_cycle.config import SpinCycleConfig
from washenv.envs.spin_cycle.simulation import StepSamples
from washenv.plant import Plant
from washenv.plant.truth import GroundTruth
from washenv.score import HeadlineScore

#: The catastrophe that always ends an episode: the cabinet tipped past ``max_tilt_deg``.
TIPPED = "tipped"
#: The info key of the end-of-episode summary (the last step's info). Not "episode":
#: Gymnasium's RecordEpisodeStatistics and SB3's Monitor write their own record there.
SUMMARY_KEY = "episode_summary"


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


class Episode:
    """The running episode's record (``running`` is False before the first reset and
    after an end)."""

    def __init__(self) -> None:
        self.running = False
        self.control_steps = 0
        self._omega_paper: list[float] = []
        self._omega_measured: list[float] = []
        self._theta: list[np.ndarray] = []
        self._alpha: list[np.ndarray] = []

    def start(self) -> None:
        self._omega_paper = []
        self._omega_measured = []
        self._theta = []
        self._alpha = []
        self.control_steps = 0
        self.running = True

    def add(self, samples: StepSamples) -> None:
        """A control step done: its samples join the episode's."""
        self._omega_paper += samples.omega_paper
        self._omega_measured += samples.omega_measured
        self._theta += samples.theta
        self._alpha += samples.alpha
        self.control_steps += 1

    def end(self, plant: Plant, score: HeadlineScore | None, *, unstable: bool,
            charged_steps: int) -> dict[str, Any]:
        """End the episode; its summary: J_omega (paper and measured), J_v per signal
        and the number of samples (unless unstable), the ground truth, the headline
        score (unless unstable or none), the control steps charged."""
        self.running = False
        summary: dict[str, Any] = {"unstable": unstable, "duration_s": plant.t}
        if self._theta and not unstable:
            jv = metrics.j_v_per_signal(np.array(self._theta), np.array(self._alpha))
            summary.update({f"J_v_{k}": v for k, v in jv.items()})
            summary["J_omega_paper_rpm"] = metrics.j_omega(self._omega_paper)
            summary["J_omega_measured_rpm"] = metrics.j_omega(self._omega_measured)
            summary["n_samples"] = len(self._theta)
        summary.update(plant.truth.summary())
        if score is not None and not unstable:
            summary["headline"] = score.score(summary)
        summary["charged_steps"] = charged_steps
        return summary
