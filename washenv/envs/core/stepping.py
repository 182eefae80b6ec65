"""One control step of either task and the episode it belongs to: the physics of the
step, the walking indices, and the episode's record and summary.

One control step of physics: the plant advanced IMU sample by IMU sample, the policy's
samples handed to its observation, and what each sample of the reference chain (the
0.3 s host period every reported metric is computed from, whatever the policy reads)
adds to the reward and the episode.

The walking index (eq. 15-19) of one plant and load: the paper's, from the forces
the damper levels command and Table 2's geometry, and the measured one, from the
simulated suspension's forces and the simulated machine's geometry.

One episode's bookkeeping: whether it runs, its control steps, every IMU sample's
signals and walking indices, and its summary. Each task adds its own reward and ends
(SpinCycle: ``washenv.envs.spin_cycle.cycle_reward``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, NamedTuple, Protocol

import numpy as np

from washenv import metrics
from washenv.loads import LoadSpec
from washenv.plant import Plant
from washenv.plant.suspension import SuspensionOutput
from washenv.sensors import DriveSample, ImuSample


class SampleWindow(Protocol):
    """Where the sensors' new samples go (an env's observation): the IMU's of the policy's
    period, and the drive sensor's where the plant has one."""

    def push(self, sample: ImuSample) -> None: ...

    def push_drive(self, sample: DriveSample) -> None: ...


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
    """Run ``physics_steps`` steps, stopping at each IMU sample to hand the sensors' new
    samples to the observation's window and to record the reference chain's; PlantUnstable
    propagates (the window keeps what came before)."""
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
        for drv in st.drive_samples:
            observation.push_drive(drv)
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


#: The catastrophe that always ends an episode: the cabinet tipped past ``max_tilt_deg``.
TIPPED = "tipped"


class EpisodeScore(Protocol):
    """A task's score of a finished episode's summary (lower is better)."""

    def score(self, summary: Mapping[str, Any]) -> float: ...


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

    def end(self, plant: Plant, score: EpisodeScore | None, *, unstable: bool,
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
