"""SpinControl's interface: what a policy's drum command does, and what it observes.

**The drum command**: what an action's drum part does to the speed the drive is told
to follow, step by step.

The drive keeps a *set-point* and ramps the speed it commands towards it, up at
``accel_rpm_s`` and down at ``decel_rpm_s``, as washer drives take speed set-points.
In the ``run`` mode a drum command either sets a new set-point (``to:RPM``, one of the
drive's ``set_points_rpm``), or holds: the set-point becomes the speed commanded now, so
a ramp stops where it is. "redistribute" starts a sequence that runs by itself, whatever
the next actions say: ``down`` (decelerate to ``tumble_rpm``: the laundry falls off the
wall and its lumps dissolve), ``tumble`` (``tumble_s`` at that speed), ``up`` (back to
the plateau: the laundry plasters in new lumps), then ``run`` again with the plateau as
its set-point. Each step's command is a linear ramp from the speed commanded at its
start to the one at its end, which the drive's velocity motor follows within its torque
limit.

**The observation**: what a washer's firmware has, never the load.

Per IMU sample (the last ``history``, oldest first): theta and alpha as in SpinCycle, and
the window RMS of each gyro and accelerometer axis over its host period. Per drive sample
(the last ``history``): the torque's mean over the host period and its ripple RMS over
the last whole drum revolution (:mod:`washenv.sensors.drive`). Then the measured drum
speed, the speed the drive commands now, its set-point, the damper level, whether a
redistribution is running, how many were done, and the fraction of the time budget left.
Physical value = observation x scale.

**Every slot is a real reading.** The window starts empty at reset; the env's warm-up
(the drum turning at the plateau before the episode starts) fills it, and
:meth:`SpinObservation.build` refuses a window that is not full, or a drive sample whose
ripple covers less than a whole revolution (``DriveSample.complete``), rather than hand
out a placeholder.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

from washenv.envs.core.signals import OBS_CLIP, finish, sample_names, sample_values
from washenv.envs.spin_control.control_config import DrumDrive, drum_commands
from washenv.params import N_LEVELS
from washenv.sensors import DriveSample, ImuSample

RUN, DOWN, TUMBLE, UP = "run", "down", "tumble", "up"
MODES = (RUN, DOWN, TUMBLE, UP)
HOLD = 0  # the drum command index of "hold"; the set-points follow, "redistribute" last


@dataclass(frozen=True)
class Segment:
    """One control step's speed command, and what it started or finished."""

    rpm_start: float
    rpm_end: float
    tumble_started: bool = False  # the laundry fell: the lumps dissolve now
    replastered: bool = False  # back above plastering: new lumps form now


class DrumCommand:
    def __init__(self, drive: DrumDrive, period: float) -> None:
        self.drive = drive
        self.period = period
        self.names = drum_commands(drive)
        self.redistribute = len(self.names) - 1
        self.reset()

    def reset(self) -> None:
        self.commanded = self.drive.plateau_rpm  # the speed the drive follows now
        self.set_point = self.drive.plateau_rpm  # where its ramp goes
        self.mode = RUN
        self.top_rpm = self.commanded
        self.redistributions = 0
        self._tumble_left = 0.0

    @property
    def allowed(self) -> tuple[bool, ...]:
        """Which drum commands can apply now (an action mask): every one in the ``run``
        mode; only "hold" (which stands for all, as they are ignored) while a
        redistribution runs."""
        if self.mode != RUN:
            return (True,) + (False,) * (len(self.names) - 1)
        return (True,) * len(self.names)

    def step(self, command: int) -> Segment:
        """The segment of the next control step under drum command ``command``."""
        if isinstance(command, bool) or not 0 <= command < len(self.names):
            raise ValueError(f"drum command = {command!r}: must be in "
                             f"[0, {len(self.names) - 1}] ({', '.join(self.names)})")
        d, t = self.drive, self.period
        start = self.commanded
        started = replastered = False
        if self.mode == RUN:
            if command == HOLD:
                self.set_point = start
            elif command == self.redistribute:
                self.mode = DOWN
                self.redistributions += 1
            else:
                self.set_point = d.set_points_rpm[command - 1]
        if self.mode == RUN:
            if self.set_point > start:
                self.commanded = min(start + d.accel_rpm_s * t, self.set_point)
            else:
                self.commanded = max(start - d.decel_rpm_s * t, self.set_point)
        elif self.mode == DOWN:
            self.commanded = max(start - d.decel_rpm_s * t, d.tumble_rpm)
            if self.commanded <= d.tumble_rpm:
                self.mode, self._tumble_left, started = TUMBLE, d.tumble_s, True
        elif self.mode == TUMBLE:
            self._tumble_left -= t
            if self._tumble_left <= 1e-9:
                self.mode, replastered = UP, True
        elif self.mode == UP:
            self.commanded = min(start + d.accel_rpm_s * t, d.plateau_rpm)
            if self.commanded >= d.plateau_rpm:
                self.mode, self.set_point = RUN, d.plateau_rpm
        if self.mode != RUN:
            self.set_point = self.commanded
        self.top_rpm = max(self.top_rpm, self.commanded)
        return Segment(start, self.commanded, started, replastered)


TORQUE_SCALE = 10.0  # N m: the drive's mean torque
RIPPLE_SCALE = 2.0  # N m: 1.3 N m RMS is 0.9 kg at 0.21 m
RPM_SCALE = 1000.0
MAX_REDISTRIBUTIONS_SCALE = 3.0
DRIVE_SIGNALS = ("torque_mean", "torque_ripple_rms")
STATE_SIGNALS = ("drum_rpm", "commanded_rpm", "set_point_rpm", "level", "redistributing",
                 "redistributions", "time_left")


def observation_names(history: int) -> list[str]:
    names = sample_names(history, raw_imu=False, window_rms=True)
    for k in range(history):
        lag = history - 1 - k
        names += [f"{s}[t-{lag}]" if lag else s for s in DRIVE_SIGNALS]
    return names + list(STATE_SIGNALS)


class SpinObservation:
    """The last samples of both sensors and the observation built from them."""

    def __init__(self, history: int) -> None:
        self.history = history
        self.names = observation_names(history)
        self.space = spaces.Box(-OBS_CLIP, OBS_CLIP, (len(self.names),), np.float32)
        self.samples: list[ImuSample] = []
        self.drive: list[DriveSample] = []

    def reset(self) -> None:
        """An empty window: the warm-up's samples fill it."""
        self.samples = []
        self.drive = []

    def push(self, sample: ImuSample) -> None:
        """Called by the simulation for each new IMU sample of the policy's period."""
        self.samples = (self.samples + [sample])[-self.history:]

    def push_drive(self, sample: DriveSample) -> None:
        """Called by the simulation for each new drive sample (the policy's period too)."""
        self.drive = (self.drive + [sample])[-self.history:]

    @property
    def full(self) -> bool:
        """Whether every slot holds a reading, each drive sample of a whole revolution."""
        return (len(self.samples) == self.history and len(self.drive) == self.history
                and all(d.complete for d in self.drive))

    def build(self, drum_rpm: float, commanded_rpm: float, set_point_rpm: float, level: int,
              redistributing: bool, redistributions: int, time_left: float) -> np.ndarray:
        if not self.full:
            raise RuntimeError(
                f"the observation's window holds {len(self.samples)} IMU and "
                f"{len(self.drive)} drive samples ({sum(d.complete for d in self.drive)} of "
                "whole revolutions), not {self.history} of each: the warm-up is too "
                "short to give every slot a real reading")
        vals = sample_values(self.samples, raw_imu=False, window_rms=True)
        for d in self.drive:
            vals += [d.period_mean_nm / TORQUE_SCALE, d.ripple_rms_nm / RIPPLE_SCALE]
        vals += [drum_rpm / RPM_SCALE, commanded_rpm / RPM_SCALE, set_point_rpm / RPM_SCALE,
                 level / (N_LEVELS - 1), float(redistributing),
                 redistributions / MAX_REDISTRIBUTIONS_SCALE, time_left]
        return finish(vals)
