"""One control step of physics: the plant advanced IMU sample by IMU sample, the policy's
samples handed to its observation, and what each sample of the reference chain (the
0.3 s host period every reported metric is computed from, whatever the policy reads)
adds to the reward and the episode.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np

from washenv.envs.spin_cycle.walking import WalkingIndex
from washenv.plant import Plant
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
