"""The validated sections of the simulated machine: one frozen dataclass per part.

Frame convention (the paper's): x is the drum axis, pointing out of the door (front),
y is lateral (left), z is vertical. The machine frame has its origin on the floor at
the centre of the foot rectangle. All units SI unless a name says otherwise.

Every dataclass declares its fields' bounds beside their defaults
(:func:`~washenv.params.checks.bounded`) and validates them in ``__post_init__``, raising
``ValueError`` naming the field and the allowed range. :class:`washenv.params.machine.MachineParams`
holds one of each.
"""

from __future__ import annotations

from dataclasses import dataclass

from washenv.params.checks import bounded, check_bounds, check_choice, check_range
from washenv.params.paper import N_LEVELS, TABLE1_LEFT_N, TABLE1_RIGHT_N

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class CabinetParams:
    """The outer shell and frame, standing on four feet (no tub)."""

    mass: float = bounded(25.0, 0, 200, lo_open=True, unit="kg")
    depth: float = bounded(0.54, 0.2, 2.0, unit="m")  # x
    width: float = bounded(0.60, 0.2, 2.0, unit="m")  # y
    height: float = bounded(0.85, 0.2, 2.0, unit="m")  # z
    com_height: float = 0.40
    # Explicit principal inertia (kg m^2); None derives a thin-walled box of the outer size.
    inertia: Vec3 | None = bounded(None, 0, 100, lo_open=True, unit="kg m^2", size=3,
                                   optional=True)
    foot_half_spacing_x: float = 0.24
    foot_half_spacing_y: float = 0.26
    foot_radius: float = bounded(0.012, 0.002, 0.05, unit="m")
    foot_mu: float = bounded(0.5, 0, 3.0, lo_open=True)
    # Compliant rubber feet: stiffness per foot (N/m) and damping (N s/m). The foot bounce
    # mode sqrt(4 k / M_total) must sit well above 15 Hz (900 rpm) so that it is not excited.
    foot_stiffness: float = bounded(1.0e6, 1e4, 1e8, unit="N/m")
    foot_damping: float = bounded(3.0e3, 0, 1e6, unit="N s/m")

    def __post_init__(self) -> None:
        check_bounds(self, "cabinet")
        check_range("cabinet.com_height", self.com_height, 0.0, self.height, lo_open=True, unit="m")
        # The feet stand inside the cabinet's footprint: the bound is half the cabinet's
        # size, so the message names both fields (either override can break it).
        for spacing, size in (("foot_half_spacing_x", "depth"), ("foot_half_spacing_y", "width")):
            try:
                check_range(f"cabinet.{spacing}", getattr(self, spacing), 0.05,
                            getattr(self, size) / 2, unit="m")
            except ValueError as exc:
                raise ValueError(f"{exc} (half of cabinet.{size} = {getattr(self, size)!r} "
                                 f"m: the feet stand inside the cabinet)") from None

    def principal_inertia(self) -> Vec3:
        if self.inertia is not None:
            return tuple(float(v) for v in self.inertia)  # type: ignore[return-value]
        # Thin-walled box (sheet-metal shell): I_x = m (b^2 + c^2)... with the 5/3 factor of
        # a hollow box relative to a solid one, I = m/3 (b^2 + c^2) for half-extents b, c.
        a, b, c = self.depth / 2, self.width / 2, self.height / 2
        m = self.mass
        return (m * (b * b + c * c) / 3, m * (a * a + c * c) / 3, m * (a * a + b * b) / 3)


@dataclass(frozen=True)
class TubParams:
    """The suspended tub with counterweights and motor, without the drum."""

    mass: float = bounded(33.0, 0, 200, lo_open=True, unit="kg")
    outer_radius: float = bounded(0.27, 0.15, 0.5, unit="m")
    length: float = bounded(0.36, 0.1, 0.8, unit="m")
    # Centre of the tub (on the drum axis) in the machine frame.
    center_x: float = bounded(0.0, -0.2, 0.2, unit="m")
    center_height: float = bounded(0.45, 0.2, 1.0, unit="m")
    inertia: Vec3 = bounded((1.10, 1.15, 1.15), 0, 100, lo_open=True, unit="kg m^2", size=3)
    # Radial clearance to the cabinet: beyond it the tub meets the bump stop (a strike).
    clearance: float = bounded(0.025, 0.002, 0.2, unit="m")
    # Bump stop (a rubber stop on the cabinet's inner wall), Hunt & Crossley's
    # F = K d^n (1 + 8 (1 - e) / (5 e) d'/v-) (Flores et al. 2011) on the penetration d
    # past the clearance. K and n: a progressive (Hertzian, n = 1.5) rubber stop that
    # holds a 1 m/s strike of the 45 kg unit to about 6 mm; e: rubber, 0.3-0.6. Approach
    # speeds below bump_min_approach_speed get its damping, so that a slow, grazing
    # contact stays stable at dt = 1 ms (the damping grows as 1/v-).
    bump_stiffness: float = bounded(2.0e7, 1e3, 1e10, unit="N/m^n")
    bump_exponent: float = bounded(1.5, 1.0, 2.0)
    bump_restitution: float = bounded(0.5, 0.05, 1.0)
    bump_min_approach_speed: float = bounded(0.05, 1e-3, 1.0, unit="m/s")

    def __post_init__(self) -> None:
        check_bounds(self, "tub")


@dataclass(frozen=True)
class DrumParams:
    """The empty drum and its speed-controlled drive."""

    mass: float = bounded(7.0, 0, 50, lo_open=True, unit="kg")
    radius: float = bounded(0.24, 0.1, 0.4, unit="m")
    length: float = bounded(0.30, 0.1, 0.8, unit="m")
    # Empty drum inertia about its axis (a perforated steel shell plus the spider).
    axial_inertia: float = bounded(0.30, 0, 10, lo_open=True, unit="kg m^2")
    transverse_inertia: float = bounded(0.20, 0, 10, lo_open=True, unit="kg m^2")
    motor_torque_limit: float = bounded(40.0, 0, 1000, lo_open=True, unit="N m")  # at the drum
    # The velocity loop's gain is PyBullet's velocity motor; this only lifts its speed cap.
    max_rpm: float = bounded(1600.0, 100, 3000, unit="rpm")

    def __post_init__(self) -> None:
        check_bounds(self, "drum")


@dataclass(frozen=True)
class SpringParams:
    """Two top springs (left/right) from the cabinet top to the tub, preloaded."""

    # A V of inclined springs (about 43 deg from vertical) gives the tub lateral as well
    # as vertical stiffness; with the defaults below all six rigid-body modes of the
    # suspended unit sit between 3.1 and 6.9 Hz (see washenv/plant/linear.py).
    stiffness: float = bounded(13.0e3, 0, 1e6, lo_open=True, unit="N/m")  # each
    cabinet_anchor_y: float = bounded(0.28, 0.02, 0.5, unit="m")
    cabinet_anchor_z: float = bounded(0.80, 0.1, 2.0, unit="m")
    tub_anchor_y: float = bounded(0.15, 0.02, 0.5, unit="m")
    tub_anchor_z: float = bounded(0.66, 0.1, 2.0, unit="m")

    def __post_init__(self) -> None:
        check_bounds(self, "spring")
        if self.cabinet_anchor_z <= self.tub_anchor_z:
            raise ValueError(
                f"spring.cabinet_anchor_z = {self.cabinet_anchor_z}: must be above "
                f"spring.tub_anchor_z = {self.tub_anchor_z} (the springs hang the tub)")


@dataclass(frozen=True)
class DamperParams:
    """Two semi-active friction dampers (left/right) under the tub.

    Each element's axial force is ``-F_max(level) * tanh(v / stick_velocity)`` plus the
    polyurethane element's own stiffness. The tanh law is a regularised Coulomb friction:
    below ``stick_velocity`` the element behaves as a stiff viscous damper (it sticks,
    creeping at most ``stick_velocity * atanh(F / F_max)``), above it the force is the
    level's maximum. We chose it over a velocity-controlled prismatic joint because the
    dampers join two free bodies (cabinet, tub), which PyBullet's joint motors cannot.
    """

    angle_deg: float = bounded(55.0, 10, 90, unit="deg")  # to the floor
    tub_anchor_y: float = bounded(0.12, 0.0, 0.5, unit="m")
    tub_anchor_z: float = bounded(0.20, 0.05, 1.5, unit="m")
    cabinet_anchor_z: float = bounded(0.05, 0.0, 1.0, unit="m")
    # Axial, each (unknown in the paper).
    element_stiffness: float = bounded(1.5e3, 0, 1e6, unit="N/m")
    stick_velocity: float = bounded(0.02, 1e-4, 1.0, unit="m/s")
    left_forces: tuple[float, ...] = bounded(TABLE1_LEFT_N, 0, 5000, unit="N", size=N_LEVELS)
    right_forces: tuple[float, ...] = bounded(TABLE1_RIGHT_N, 0, 5000, unit="N", size=N_LEVELS)
    # "active" applies the level's friction; "released" removes friction (stiffness stays).
    mode: str = "active"

    def __post_init__(self) -> None:
        check_bounds(self, "damper")
        if self.cabinet_anchor_z >= self.tub_anchor_z:
            raise ValueError(
                f"damper.cabinet_anchor_z = {self.cabinet_anchor_z}: must be below "
                f"damper.tub_anchor_z = {self.tub_anchor_z} (the dampers stand under the tub)")
        check_choice("damper.mode", self.mode, ("active", "released"))


@dataclass(frozen=True)
class GasketParams:
    """Door gasket and bellows: a 6-axis elastic link between tub front and cabinet front.

    It constrains the tub's pitch and yaw (a real machine's bellows does) so that the
    spinning drum's gyroscopic coupling cannot tumble the tub.
    """

    # An equivalent element, not a bellows model: axial stiffness carries the tub along x
    # (springs and dampers act in the y-z plane); roll stiffness keeps the roll mode away
    # from the lateral one they couple with.
    # Along x, y, z (N/m), about x, y, z (N m/rad).
    translational_stiffness: Vec3 = bounded((18.0e3, 2.5e3, 1.0e3), 0, 1e7, size=3)
    rotational_stiffness: Vec3 = bounded((2500.0, 1200.0, 1200.0), 0, 1e7, size=3)
    translational_damping: float = bounded(40.0, 0, 1e5, unit="N s/m")  # each axis
    # Rubber: a loss factor of about 0.15 at the roll mode (eta k / omega). Less leaves
    # the roll mode near 400 rpm so lightly damped that a 0.5 kg load lifts a foot.
    rotational_damping: float = bounded(10.0, 0, 1e4, unit="N m s/rad")  # each axis

    def __post_init__(self) -> None:
        check_bounds(self, "gasket")


@dataclass(frozen=True)
class ActuatorParams:
    """The step motor that moves both damper bracelets one level per pulse."""

    step_rate_hz: float = bounded(20.0, 0, 10000, lo_open=True, unit="Hz")  # levels per second
    # Measurement-to-actuation delay (paper: 300 ms acquisition).
    latency_s: float = bounded(0.3, 0, 10, unit="s")
    per_side: bool = False

    def __post_init__(self) -> None:
        check_bounds(self, "actuator")
        if not isinstance(self.per_side, bool):
            raise ValueError(f"actuator.per_side = {self.per_side!r}: must be true or false")


@dataclass(frozen=True)
class ImuParams:
    """MPU-6050-like IMU on the middle of the top-front panel."""

    # Machine frame, on the cabinet.
    position: Vec3 = bounded((0.27, 0.0, 0.80), -2.0, 2.0, unit="m", size=3)
    # What the host reads (paper: 300 ms).
    sample_period: float = bounded(0.3, 1e-3, 10, unit="s")
    gyro_range_dps: float = bounded(2000.0, 100, 5000, unit="deg/s")
    accel_range_g: float = bounded(16.0, 1, 64, unit="g")
    adc_bits: int = 16
    # Datasheet orders of magnitude: 0.005 deg/s/sqrt(Hz) and 400 ug/sqrt(Hz).
    gyro_noise_density: float = bounded(0.005, 0, 1)
    accel_noise_density: float = bounded(400e-6, 0, 0.1)
    # Residual bias after a start-up calibration, drawn once per episode.
    gyro_bias_std_dps: float = bounded(0.05, 0, 50, unit="deg/s")
    accel_bias_std_g: float = bounded(0.01, 0, 1, unit="g")
    # On-chip digital low-pass (DLPF_CFG = 3).
    dlpf_hz: float = bounded(44.0, 1, 500, unit="Hz")

    def __post_init__(self) -> None:
        check_bounds(self, "imu")
        if not isinstance(self.adc_bits, int) or not 8 <= self.adc_bits <= 24:
            raise ValueError(f"imu.adc_bits = {self.adc_bits!r}: must be an integer in [8, 24]")


@dataclass(frozen=True)
class DriveSensorParams:
    """The drive's torque estimate (from the motor current), as firmware reads it: white
    noise per physics step and an ADC over +- the motor's torque limit. Orders of
    magnitude assumed, not from a datasheet: a 12-bit current ADC, 0.05 % of full scale
    of noise."""

    adc_bits: int = 12
    # Per physics step, before the ADC.
    noise_std_nm: float = bounded(0.02, 0, 10, unit="N m")
    # The longest revolution it averages over (below 30 rpm).
    max_window_s: float = bounded(2.0, 0.1, 60, unit="s")
    # A torque error at the drum's own frequency, fixed on the drum (seal and bearing
    # friction against the shaft's runout, a pulley's eccentricity): amplitude in N m at
    # the drum, zero phase at drum angle 0. The ripple alone cannot tell it from a lump,
    # so the firmware's estimate is off by up to this over m g r, by the lump's angle. No
    # calibration for it was found: off by default, a sensitivity knob for the headroom
    # trials of SpinControl-v0 (docs/spin-control.md, Version history).
    sync_error_nm: float = bounded(0.0, 0, 10, unit="N m")

    def __post_init__(self) -> None:
        if isinstance(self.adc_bits, bool) or not isinstance(self.adc_bits, int) or \
                not 8 <= self.adc_bits <= 24:
            raise ValueError(f"drive_sensor.adc_bits = {self.adc_bits!r}: must be an integer "
                             "in [8, 24]")
        check_bounds(self, "drive_sensor")


@dataclass(frozen=True)
class SimParams:
    dt: float = bounded(1e-3, 1e-5, 5e-3, unit="s")
    gravity: float = bounded(9.81, 0, 20, unit="m/s^2")
    solver_iterations: int = 50
    # Validation modes: tub welded to the cabinet; cabinet welded to the world.
    suspension_locked: bool = False
    cabinet_fixed: bool = False
    # Abort when any body speed exceeds this (m/s): the integration has blown up.
    max_body_speed: float = bounded(20.0, 0.1, 1e4, unit="m/s")

    def __post_init__(self) -> None:
        check_bounds(self, "sim")
        if not isinstance(self.solver_iterations, int) or not 10 <= self.solver_iterations <= 1000:
            raise ValueError(f"sim.solver_iterations = {self.solver_iterations!r}: must be an "
                             "integer in [10, 1000] (below 10 PyBullet's friction is wrong)")
        for n in ("suspension_locked", "cabinet_fixed"):
            if not isinstance(getattr(self, n), bool):
                raise ValueError(f"sim.{n} = {getattr(self, n)!r}: must be true or false")

