"""What either task hands the agent each step: the IMU part of the observation and the
``info``.

The IMU part: its names, the scales, and the samples it is built from. Physical value =
observation * scale; values are clipped to +-OBS_CLIP. Each task appends its own
entries (SpinCycle: ``washenv.envs.spin_cycle.cycle_observation``).

The ``info``: the physical values behind the observation, the paper's J and G (eq.
20-21), the walking indices, the damper and ground-truth readings.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from washenv import metrics
from washenv.plant import Plant, PlantUnstable
from washenv.plant.truth import SuspensionOutput
from washenv.sensors import ImuSample

#: The info key of the end-of-episode summary (the last step's info). Not "episode":
#: Gymnasium's RecordEpisodeStatistics and SB3's Monitor write their own record there.
SUMMARY_KEY = "episode_summary"

# Measured on the default machine's 60 s ramp at level 0: mean |theta| 0.02-0.8 deg
# (gyro-bias drift dominates), mean |alpha| 0.03-0.15 deg/s^2, peaks about 4x the means;
# these scales put them at O(0.1-1).
SIGNAL_SCALES: dict[str, float] = {
    "theta_x": 2.0, "theta_y": 2.0, "theta_z": 2.0,
    "alpha_x": 0.5, "alpha_y": 0.5, "alpha_z": 0.5,
}
RATE_SCALE = 5.0  # deg/s
ACCEL_SCALE = 0.05  # g, after removing 1 g on z
# Window RMS of the AC part per host period. Measured at level 0 over the default ramp:
# gyro 0.05-2 deg/s, accelerometer 0.002-0.1 g; these scales put them at O(0.1-1).
RATE_RMS_SCALE = 1.0  # deg/s
ACCEL_RMS_SCALE = 0.02  # g
OBS_CLIP = 10.0


def sample_names(history: int, raw_imu: bool, window_rms: bool) -> list[str]:
    """The names of the IMU part: each kept sample's signals, ``[t-k]`` marking the
    older ones."""
    names = []
    per_sample = list(SIGNAL_SCALES)
    if raw_imu:
        per_sample += ["rate_x", "rate_y", "rate_z", "accel_x", "accel_y", "accel_z"]
    if window_rms:
        per_sample += [f"{s}_rms_{a}" for s in ("gyro", "accel") for a in "xyz"]
    for k in range(history):
        lag = history - 1 - k
        names += [f"{s}[t-{lag}]" if lag else s for s in per_sample]
    return names


def sample_values(samples: list[ImuSample], raw_imu: bool, window_rms: bool) -> list[float]:
    """The IMU part of an observation, scaled, oldest sample first."""
    vals: list[float] = []
    theta, alpha = SIGNAL_SCALES["theta_x"], SIGNAL_SCALES["alpha_x"]
    for smp in samples:  # plain floats: the same divisions, without numpy's scalars
        vals += [v / theta for v in smp.theta_deg.tolist()]
        vals += [v / alpha for v in smp.alpha_dps2.tolist()]
        if raw_imu:
            vals += [v / RATE_SCALE for v in smp.rate_dps.tolist()]
            a = smp.accel_g.tolist()
            vals += [a[0] / ACCEL_SCALE, a[1] / ACCEL_SCALE, (a[2] - 1.0) / ACCEL_SCALE]
        if window_rms:
            vals += [v / RATE_RMS_SCALE for v in smp.gyro_rms_dps.tolist()]
            vals += [v / ACCEL_RMS_SCALE for v in smp.accel_rms_g.tolist()]
    return vals


def finish(vals: list[float]) -> np.ndarray:
    """The observation array: float32, clipped to +-OBS_CLIP, never NaN (clipping has
    already put an infinity at the bound; only a NaN is left to replace, by 0)."""
    obs = np.clip(np.asarray(vals, dtype=np.float32), -OBS_CLIP, OBS_CLIP)
    obs[np.isnan(obs)] = 0.0
    return obs


def vibration_j_g(samples: list[ImuSample], imu_period: float) -> tuple[float, float]:
    """J of the latest sample and G over one sampling period T_s (eq. 21): the last two
    IMU samples, whatever the observation's history length."""
    prev, latest = samples[-2], samples[-1]
    j_now = metrics.vibration_j(latest.theta_deg, latest.alpha_dps2)
    j_prev = metrics.vibration_j(prev.theta_deg, prev.alpha_dps2)
    return j_now, metrics.gradient_g(j_now, j_prev, imu_period)


class VibrationJG:
    """:func:`vibration_j_g`, each sample's J computed once: the J of the sample that was
    the latest last step is kept for this step's G (samples are immutable)."""

    def __init__(self) -> None:
        self._last: tuple[ImuSample | None, float] = (None, 0.0)

    def _j(self, sample: ImuSample) -> float:
        seen, j = self._last
        return j if seen is sample else metrics.vibration_j(sample.theta_deg, sample.alpha_dps2)

    def __call__(self, samples: list[ImuSample], imu_period: float) -> tuple[float, float]:
        prev, latest = samples[-2], samples[-1]
        j_prev, j_now = self._j(prev), self._j(latest)
        self._last = (latest, j_now)
        return j_now, metrics.gradient_g(j_now, j_prev, imu_period)


def step_info(plant: Plant, target_rpm: float, load: str | None, smp: ImuSample,
              out: SuspensionOutput, *, j: float, g: float, omega_paper: float,
              omega_measured: float) -> dict[str, Any]:
    """The info of a step: ``target_rpm`` is the drum's speed command now, ``load`` the
    load's name, ``smp`` the latest IMU sample, ``out`` the suspension's last output."""
    truth = plant.truth
    return {
        "t": plant.t, "level": plant.levels, "drum_rpm": plant.drum_rpm(),
        "target_rpm": target_rpm, "J": j, "G": g,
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
        "load": load,
    }


def reset_info(plant: Plant, target_rpm: float, load: str | None, smp: ImuSample,
               out: SuspensionOutput) -> dict[str, Any]:
    """The info of a reset: a step's, without G's history (0) or the walking indices."""
    j0 = metrics.vibration_j(smp.theta_deg, smp.alpha_dps2)
    info = step_info(plant, target_rpm, load, smp, out, j=j0, g=0.0,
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
        steps, square = plant.truth.floor_sums()
        prev_steps, prev_square = self._sums
        self._sums = (steps, square)
        n = steps - prev_steps
        return math.sqrt(max(square - prev_square, 0.0) / n) if n > 0 else 0.0
