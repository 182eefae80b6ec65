"""SpinControl's drum command: what an action's drum part does to the speed the drive is
told to follow, step by step.

In the ``run`` mode "faster" ramps the target up at ``accel_rpm_s`` (to ``max_rpm``),
"slower" down at ``decel_rpm_s`` (to the plateau), "hold" keeps it. "redistribute"
starts a sequence that runs by itself, whatever the next actions say:
``down`` (decelerate to ``tumble_rpm``: the laundry falls off the wall and its lumps
dissolve), ``tumble`` (``tumble_s`` at that speed), ``up`` (back to the plateau: the
laundry plasters in new lumps), then ``run`` again. Each step's command is a linear ramp
from the target at its start to the one at its end, which the drive's velocity motor
follows within its torque limit.
"""

from __future__ import annotations

from dataclasses import dataclass

from washenv.envs.spin_control.control_config import DRUM_COMMANDS, DrumDrive

RUN, DOWN, TUMBLE, UP = "run", "down", "tumble", "up"
MODES = (RUN, DOWN, TUMBLE, UP)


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
        self.reset()

    def reset(self) -> None:
        self.target = self.drive.plateau_rpm
        self.mode = RUN
        self.top_rpm = self.target
        self.redistributions = 0
        self._tumble_left = 0.0

    @property
    def allowed(self) -> tuple[bool, ...]:
        """Which drum commands can apply now (an action mask): none while a
        redistribution runs; not faster at top speed, not slower at the plateau."""
        if self.mode != RUN:
            return (True, False, False, False)  # ignored anyway: "hold" stands for it
        d = self.drive
        return (True, self.target < d.max_rpm, self.target > d.plateau_rpm, True)

    def step(self, command: int) -> Segment:
        """The segment of the next control step under drum command ``command``."""
        if not 0 <= command < len(DRUM_COMMANDS):
            raise ValueError(f"drum command = {command!r}: must be in "
                             f"[0, {len(DRUM_COMMANDS) - 1}] ({', '.join(DRUM_COMMANDS)})")
        d, t = self.drive, self.period
        start = self.target
        started = replastered = False
        if self.mode == RUN:
            name = DRUM_COMMANDS[command]
            if name == "faster":
                self.target = min(start + d.accel_rpm_s * t, d.max_rpm)
            elif name == "slower":
                self.target = max(start - d.decel_rpm_s * t, d.plateau_rpm)
            elif name == "redistribute":
                self.mode = DOWN
                self.redistributions += 1
        if self.mode == DOWN:
            self.target = max(self.target - d.decel_rpm_s * t, d.tumble_rpm)
            if self.target <= d.tumble_rpm:
                self.mode, self._tumble_left, started = TUMBLE, d.tumble_s, True
        elif self.mode == TUMBLE:
            self._tumble_left -= t
            if self._tumble_left <= 1e-9:
                self.mode, replastered = UP, True
        elif self.mode == UP:
            self.target = min(self.target + d.accel_rpm_s * t, d.plateau_rpm)
            if self.target >= d.plateau_rpm:
                self.mode = RUN
        self.top_rpm = max(self.top_rpm, self.target)
        return Segment(start, self.target, started, replastered)
