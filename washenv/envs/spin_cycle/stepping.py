"""One SpinCycle control step and the episode it belongs to: the physics of the step,
the walking indices, the reward, and the episode's record, ends and summary.

One control step of physics: the plant advanced IMU sample by IMU sample, the policy's
samples handed to its observation, and what each sample of the reference chain (the
0.3 s host period every reported metric is computed from, whatever the policy reads)
adds to the reward and the episode.

The walking index (eq. 15-19) of one plant and load: the paper's, from the forces
the damper levels command and Table 2's geometry, and the measured one, from the
simulated suspension's forces and the simulated machine's geometry.

SpinCycle's reward: each control step's terms (washenv.rewards) and their weighted
sum, and the charge for the steps an early end cuts off.

One SpinCycle episode's bookkeeping: whether it runs, its control steps, every IMU
sample's signals and walking indices, why it ends, and its summary.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, NamedTuple, Protocol

import numpy as np

from washenv import metrics
from washenv.envs.spin_cycle.cycle_config import SpinCycleConfig
from washenv.envs.spin_cycle.signals import SIGNAL_SCALES
from washenv.loads import LoadSpec
from washenv.plant import Plant, kernel
from washenv.plant.suspension import SuspensionOutput
from washenv.plant.truth import GroundTruth
from washenv.rewards import failure_cost, j_v_term, walk_term
from washenv.score import HeadlineScore
from washenv.sensors import ImuSample


class SampleWindow(Protocol):
    """Where the policy's IMU samples go (an env's observation)."""

    def push(self, sample: ImuSample) -> None: ...


class StepSamples(NamedTuple):
    """Per reference-chain IMU sample of one control step: both walking indices (rpm),
    theta (deg) and alpha (deg/s^2); and the reference samples themselves."""

    omega_paper: list[float]
    omega_measured: list[float]
    theta: list[np.ndarray]
    alpha: list[np.ndarray]
    reference: list[ImuSample]


def simulate(plant: Plant, physics_steps: int, observation: SampleWindow,
             walking: WalkingIndex) -> StepSamples:
    """Run ``physics_steps`` steps, stopping at each IMU sample to hand the policy's to the
    observation's window and to record the reference chain's; PlantUnstable propagates
    (the window keeps what came before)."""
    omegas_p: list[float] = []
    omegas_m: list[float] = []
    thetas: list[np.ndarray] = []
    alphas: list[np.ndarray] = []
    reference: list[ImuSample] = []
    done_steps = 0
    while done_steps < physics_steps:
        chunk = min(plant.steps_to_next_imu_sample, physics_steps - done_steps)
        st = plant.advance(chunk * plant.dt)
        done_steps += chunk
        for smp in st.imu_samples:
            observation.push(smp)
        for smp in st.reference_samples:
            reference.append(smp)
            thetas.append(np.asarray(smp.theta_deg))
            alphas.append(np.asarray(smp.alpha_dps2))
            omegas_p.append(walking.paper(smp.t))
            omegas_m.append(walking.measured(st.suspension))
    return StepSamples(omegas_p, omegas_m, thetas, alphas, reference)


def walk_geometry(plant: Plant, load: LoadSpec) -> metrics.WalkGeometry:
    """Eq. 19's inputs for the simulated machine with ``load``."""
    p = plant.params
    lumps = load.lumps
    m_u = sum(lp.mass for lp in lumps)
    x_lump = sum(lp.mass * lp.axial * p.drum.length / 2 for lp in lumps) / m_u
    r_lump = sum(lp.mass * lp.radius for lp in lumps) / m_u
    back = p.cabinet.foot_half_spacing_x  # depths are measured from the back feet
    return metrics.WalkGeometry(
        machine_mass=plant.total_mass, x1=back + 0.0, x2=back + p.tub.center_x + x_lump,
        friction_n=plant.foot_mu, unbalance_mass=m_u, unbalance_radius=r_lump)


class WalkingIndex:
    """Both walking indices (rpm) of ``plant`` running ``load``; built at each reset."""

    def __init__(self, plant: Plant, load: LoadSpec) -> None:
        self._plant = plant
        self._geometry = walk_geometry(plant, load)

    def paper(self, t: float) -> float:
        """Eq. 19 at time ``t`` with the forces the current levels command."""
        plant = self._plant
        f_left, f_right = plant.dampers.commanded(plant.levels)
        return metrics.omega_walk_paper(t, f_left, f_right, plant.params.paper_index,
                                        plant.params.sim.gravity)

    def measured(self, out: SuspensionOutput) -> float:
        """Eq. 15-16 with the simulated elements: each damper's actual force magnitude and
        each spring's change of tension from its preload, at their actual angles."""
        plant = self._plant
        a = b = 0.0
        for f, ang in zip(out.damper_force, out.damper_angle, strict=True):
            a -= abs(f) * math.sin(ang)
            b -= abs(f) * math.cos(ang)
        t0 = plant.suspension.design_spring_tension
        for f, ang in zip(out.spring_tension, out.spring_angle, strict=True):
            a -= (f - t0) * math.sin(abs(ang))
            b -= (f - t0) * math.cos(abs(ang))
        return metrics.omega_walk_measured(a, b, self._geometry, plant.params.sim.gravity)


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
        a, n = truth.acc, self._whole_steps
        floor_rms = math.hypot(math.sqrt(float(a[kernel.SUM_FLOOR_V2]) / n),
                               math.sqrt(float(a[kernel.SUM_FLOOR_H2]) / n))
        return sum(self._score.terms(floor_rms, 1e3 * truth.slip,
                                     truth.strike_impulse).values())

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


#: The catastrophe that always ends an episode: the cabinet tipped past ``max_tilt_deg``.
TIPPED = "tipped"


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
