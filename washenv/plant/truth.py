"""What the compiled kernel writes, named: the suspension's last output
(:class:`SuspensionOutput`) and the ground truth the paper could not measure (floor
force, cabinet vibration, tub excursion and strikes, slip, lift-off): no kernel index is
read outside plant/.

Updated after every physics step (by ``kernel.post_step_kernel``) from the contact
solver's forces, the bump stop and the cabinet's kinematics; everything is cumulative
over the episode unless named ``last``. The accumulators live in one float64 array so
the compiled step can update them in place; this class names them. RMS values are over
every physics step of the episode so far.

- Dynamic floor force: the floor's reaction on the four feet minus the machine's static
  weight; vertical (signed, then RMS and peak of its magnitude) and horizontal (the
  magnitude of the friction forces' sum). ``floor_force_rms`` is the RMS of the
  dynamic reaction vector, sqrt(vertical RMS^2 + horizontal RMS^2).
- Cabinet vibration at the IMU point: the true acceleration of that point (gravity not
  included) and the cabinet's angular rate, RMS of their magnitudes.
- Tub excursion: the radial offset of the tub COM in the cabinet's y-z plane from its
  design position; strikes: contacts with the bump stop beyond ``tub.clearance``
  (count, peak force, impulse, deepest penetration).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from washenv.plant import kernel as k
from washenv.plant.kinematics import BodyState, Vec

N_FEET = 4
FOOT_NAMES = ("front_left", "front_right", "back_left", "back_right")


@dataclass
class SuspensionOutput:
    cab_force: Vec
    cab_torque: Vec
    tub_force: Vec
    tub_torque: Vec
    # Per damper (left, right): axial force on the tub (N, + pushes the tub away from the
    # cabinet anchor), stroke from the design length (m), angle to the floor (rad).
    damper_force: tuple[float, float]
    damper_friction: tuple[float, float]
    damper_stroke: tuple[float, float]
    damper_angle: tuple[float, float]
    # Per spring (left, right): tension (N) and angle to the horizontal (rad).
    spring_tension: tuple[float, float]
    spring_angle: tuple[float, float]
    # Tub centre relative to its design position, cabinet frame (m); rotation vector (rad).
    tub_offset: Vec
    tub_rotation: Vec
    # Bump stop: normal force (N) and penetration past the clearance (m).
    bump_force: float = 0.0
    bump_penetration: float = 0.0


def output_from_array(out: np.ndarray) -> SuspensionOutput:
    v = out.tolist()

    def vec(i: int) -> Vec:
        return (v[i], v[i + 1], v[i + 2])

    def pair(i: int) -> tuple[float, float]:
        return (v[i], v[i + 1])

    return SuspensionOutput(
        cab_force=vec(k.CAB_FORCE), cab_torque=vec(k.CAB_TORQUE),
        tub_force=vec(k.TUB_FORCE), tub_torque=vec(k.TUB_TORQUE),
        damper_force=pair(k.DAMPER_FORCE), damper_friction=pair(k.DAMPER_FRICTION),
        damper_stroke=pair(k.DAMPER_STROKE), damper_angle=pair(k.DAMPER_ANGLE),
        spring_tension=pair(k.SPRING_TENSION), spring_angle=pair(k.SPRING_ANGLE),
        tub_offset=vec(k.TUB_OFFSET), tub_rotation=vec(k.TUB_ROTATION),
        bump_force=v[k.BUMP_FORCE], bump_penetration=v[k.BUMP_PENETRATION])


class _Slot:
    """One scalar of the accumulator array, read as a float attribute."""

    def __init__(self, index: int, doc: str = "") -> None:
        self.index = index
        self.__doc__ = doc

    def __get__(self, obj: GroundTruth, owner: type | None = None) -> float:
        return float(obj.acc[self.index])


class GroundTruth:
    """Running ground-truth accumulators of one episode (SI units)."""

    lift_off_time = _Slot(k.LIFT_OFF_TIME, "Time with at least one foot unloaded (s).")
    max_lift_off_run = _Slot(k.MAX_LIFT_OFF_RUN, "Longest run with a foot unloaded (s).")
    excursion = _Slot(k.EXCURSION, "Radial tub offset in the cabinet's y-z plane at the "
                      "last step (m).")
    max_excursion = _Slot(k.MAX_EXCURSION, "Largest radial tub offset (m).")
    max_excursion_3d = _Slot(k.MAX_EXCURSION_3D, "Largest 3-D tub offset (m).")
    drift = _Slot(k.DRIFT, "Horizontal distance of the cabinet COM from its start (m).")
    yaw = _Slot(k.YAW, "Heading change of the cabinet (rad, wrapped to [-pi, pi)).")
    strike_impulse = _Slot(k.STRIKE_IMPULSE, "Integral of the bump-stop force over the "
                           "episode (N s).")
    max_tilt = _Slot(k.MAX_TILT, "Largest tilt of the cabinet from the vertical (rad).")

    def __init__(self, cab0: BodyState) -> None:
        self.acc = np.zeros(k.N_TRUTH)
        self.acc[k.START_X] = cab0.pos[0]
        self.acc[k.START_Y] = cab0.pos[1]
        m = cab0.mat
        self.acc[k.START_YAW] = math.atan2(m[3], m[0])  # heading of the cabinet's x axis

    def _get(self, i: int, n: int = 1) -> list[float]:
        return self.acc[i:i + n].tolist()

    @property
    def foot_normal(self) -> list[float]:
        """Normal force on each foot at the last step (N), in FOOT_NAMES order."""
        return self._get(k.FOOT_NORMAL, N_FEET)

    @property
    def foot_slip(self) -> list[float]:
        """Sliding path of each foot (m)."""
        return self._get(k.FOOT_SLIP, N_FEET)

    @property
    def max_damper_force(self) -> list[float]:
        return self._get(k.MAX_DAMPER_FORCE, 2)

    @property
    def slip(self) -> float:
        """Mean sliding path of the four feet (m): the cabinet's walking distance."""
        return sum(self.foot_slip) / N_FEET

    def _rms(self, i: int) -> float:
        n = self.acc[k.STEPS]
        return math.sqrt(self.acc[i] / n) if n > 0 else 0.0

    @property
    def strikes(self) -> int:
        """Contacts of the tub with the bump stop."""
        return int(self.acc[k.STRIKES])

    @property
    def floor_force_rms(self) -> float:
        """RMS of the dynamic floor reaction vector (N)."""
        return math.hypot(self._rms(k.SUM_FLOOR_V2), self._rms(k.SUM_FLOOR_H2))

    def floor_force_rms_over(self, steps: int) -> float:
        """The floor force RMS with the sums so far over ``steps`` physics steps: over a
        whole episode's, the RMS the episode would score if it ended now."""
        a = self.acc
        return math.hypot(math.sqrt(float(a[k.SUM_FLOOR_V2]) / steps),
                          math.sqrt(float(a[k.SUM_FLOOR_H2]) / steps))

    def score_inputs(self, steps: int) -> tuple[float, float, float]:
        """What every task's score reads of the episode so far, in its order: the floor
        force RMS over ``steps`` physics steps (:meth:`floor_force_rms_over`), the slip
        (mm) and the strike impulse (N s)."""
        return self.floor_force_rms_over(steps), 1e3 * self.slip, self.strike_impulse

    def floor_sums(self) -> tuple[float, float]:
        """The physics steps so far and the sum of the squared dynamic floor force over
        them (vertical plus horizontal)."""
        a = self.acc
        return float(a[k.STEPS]), float(a[k.SUM_FLOOR_V2] + a[k.SUM_FLOOR_H2])

    def summary(self) -> dict[str, float]:
        a = self.acc
        return {
            "floor_force_rms_n": self.floor_force_rms,
            "floor_force_v_rms_n": self._rms(k.SUM_FLOOR_V2),
            "floor_force_h_rms_n": self._rms(k.SUM_FLOOR_H2),
            "floor_force_v_peak_n": float(a[k.PEAK_FLOOR_V]),
            "floor_force_h_peak_n": float(a[k.PEAK_FLOOR_H]),
            "imu_acc_rms_ms2": self._rms(k.SUM_IMU_ACC2),
            "imu_rate_rms_dps": math.degrees(self._rms(k.SUM_IMU_RATE2)),
            "max_excursion_mm": 1e3 * self.max_excursion,
            "rms_excursion_mm": 1e3 * self._rms(k.SUM_EXCURSION2),
            "max_excursion_3d_mm": 1e3 * self.max_excursion_3d,
            "strikes": float(self.strikes),
            "strike_peak_force_n": float(a[k.STRIKE_PEAK_FORCE]),
            "strike_impulse_ns": self.strike_impulse,
            "max_penetration_mm": 1e3 * float(a[k.MAX_PENETRATION]),
            "slip_mm": 1e3 * self.slip,
            "drift_mm": 1e3 * self.drift,
            "yaw_deg": math.degrees(self.yaw),
            "lift_off_s": self.lift_off_time,
            "max_lift_off_run_s": self.max_lift_off_run,
            "max_tilt_deg": math.degrees(self.max_tilt),
        }
