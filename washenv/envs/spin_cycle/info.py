"""SpinCycle's ``info``: the physical values behind the observation, the paper's J and G
(eq. 20-21), the walking indices, the damper and ground-truth readings.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from washenv import metrics
from washenv.envs.spin_cycle.episode import SUMMARY_KEY
from washenv.loads import LoadSpec
from washenv.plant import Plant, PlantUnstable, kernel
from washenv.plant.suspension import SuspensionOutput
from washenv.profiles import SpinProfile
from washenv.sensors import ImuSample


def vibration_j_g(samples: list[ImuSample], imu_period: float) -> tuple[float, float]:
    """J of the latest sample and G over one sampling period T_s (eq. 21): the last two
    IMU samples, whatever the observation's history length."""
    prev, latest = samples[-2], samples[-1]
    j_now = metrics.vibration_j(latest.theta_deg, latest.alpha_dps2)
    j_prev = metrics.vibration_j(prev.theta_deg, prev.alpha_dps2)
    return j_now, metrics.gradient_g(j_now, j_prev, imu_period)


def step_info(plant: Plant, profile: SpinProfile, load: LoadSpec | None, smp: ImuSample,
              out: SuspensionOutput, *, j: float, g: float, omega_paper: float,
              omega_measured: float) -> dict[str, Any]:
    """The info of a step: ``smp`` is the latest IMU sample, ``out`` the suspension's
    last output."""
    truth = plant.truth
    return {
        "t": plant.t, "level": plant.levels, "drum_rpm": plant.drum_rpm(),
        "target_rpm": profile.rpm_at(plant.t), "J": j, "G": g,
        "omega_walk_paper_rpm": omega_paper, "omega_walk_measured_rpm": omega_measured,
        "theta_deg": np.asarray(smp.theta_deg, dtype=float),
        "alpha_dps2": np.asarray(smp.alpha_dps2, dtype=float),
        "rate_dps": np.asarray(smp.rate_dps, dtype=float),
        "accel_g": np.asarray(smp.accel_g, dtype=float),
        "damper_force_n": out.damper_force, "damper_stroke_m": out.damper_stroke,
        "slip_mm": 1e3 * truth.slip, "drift_mm": 1e3 * truth.drift,
        "lift_off_s": truth.lift_off_time, "excursion_mm": 1e3 * truth.excursion,
        "max_excursion_mm": 1e3 * truth.max_excursion, "strikes": truth.strikes,
        "strike_impulse_ns": truth.strike_impulse,
        "foot_normal_n": tuple(truth.foot_normal), "unstable": False,
        "load": load.name if load is not None else None,
    }


def reset_info(plant: Plant, profile: SpinProfile, load: LoadSpec | None, smp: ImuSample,
               out: SuspensionOutput) -> dict[str, Any]:
    """The info of a reset: a step's, without G's history (0) or the walking indices."""
    j0 = metrics.vibration_j(smp.theta_deg, smp.alpha_dps2)
    info = step_info(plant, profile, load, smp, out, j=j0, g=0.0,
                     omega_paper=float("nan"), omega_measured=float("nan"))
    info.pop("omega_walk_paper_rpm")
    info.pop("omega_walk_measured_rpm")
    return info


def unstable_info(plant: Plant, exc: PlantUnstable, summary: dict[str, Any]) -> dict[str, Any]:
    """The info of the step a blow-up ended."""
    return {"unstable": True, "unstable_reason": str(exc), "t": plant.t, SUMMARY_KEY: summary}


class StepFloorForce:
    """The RMS of the dynamic floor reaction over each control step's physics steps
    (``info["floor_force_rms_step_n"]``), from the ground truth's running sums."""

    def __init__(self) -> None:
        self._sums = (0.0, 0.0)

    def reset(self) -> None:
        self._sums = (0.0, 0.0)

    def step(self, plant: Plant) -> float:
        a = plant.truth.acc
        steps = float(a[kernel.STEPS])
        square = float(a[kernel.SUM_FLOOR_V2] + a[kernel.SUM_FLOOR_H2])
        prev_steps, prev_square = self._sums
        self._sums = (steps, square)
        n = steps - prev_steps
        return math.sqrt(max(square - prev_square, 0.0) / n) if n > 0 else 0.0
