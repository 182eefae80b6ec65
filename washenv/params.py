"""Typed, frozen parameters of the simulated machine, its presets and YAML overrides.

Frame convention (the paper's): x is the drum axis, pointing out of the door (front),
y is lateral (left), z is vertical. The machine frame has its origin on the floor at
the centre of the foot rectangle. All units SI unless a name says otherwise.

Every dataclass validates its own fields in ``__post_init__`` and raises ``ValueError``
naming the field and the allowed range. ``MachineParams.from_preset`` resolves a preset
(``configs/presets/<name>.yaml``) plus user overrides into one inspectable object.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, is_dataclass, replace
from importlib import resources
from pathlib import Path
from typing import Any

import yaml


def package_data_dir(package: str, source_folder: str) -> Path:
    """The folder of a data package (``washenv.configs`` = the repo's ``configs/``,
    ``washenv.models`` = ``models/``; pyproject.toml maps them) as a real directory.

    Read through :mod:`importlib.resources`, so one path serves a wheel install
    (``site-packages/washenv/configs``) and an editable one (the checkout's ``configs/``).
    Assumes the package is installed as files on disk, as pip does, not inside a zip:
    then ``files()`` is a directory and ``Path(str(...))`` names it. Run straight from a
    source tree that is not installed, the checkout's folder is used."""
    try:
        found = Path(str(resources.files(package)))
    except ModuleNotFoundError:
        found = Path(__file__).resolve().parent.parent / source_folder
    if not found.is_dir():
        raise RuntimeError(f"{package}: package data folder {found} is not a directory "
                           "(installed inside a zip? install washenv with pip)")
    return found


# Where the shipped YAML files live: presets, env, loads, ppo, score and baselines
# (``washenv tune`` writes baselines and score calibrations here too; that only makes sense
# in a source checkout, whose editable install resolves this to the repo's configs/).
CONFIG_DIR: Path = package_data_dir("washenv.configs", "configs")
PRESET_DIR = CONFIG_DIR / "presets"

Vec3 = tuple[float, float, float]

# Table 1 of Yalcin & Erol (2015): maximum force (N) of the left and right semi-active
# elements at each of the 12 levels. Level 0 is the stiffest (the "uncontrolled" machine).
TABLE1_LEFT_N: tuple[float, ...] = (120, 105, 95, 86, 76, 65, 55, 39, 28, 21, 18, 16)
TABLE1_RIGHT_N: tuple[float, ...] = (112, 105, 90, 81, 72, 61, 51, 39, 28, 19, 13, 11)
N_LEVELS = len(TABLE1_LEFT_N)


def check_range(name: str, value: float, lo: float, hi: float, *, lo_open: bool = False,
                unit: str = "") -> None:
    """Raise ValueError naming ``name`` unless lo (<|<=) value <= hi and value is finite."""
    ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        ok = (value > lo if lo_open else value >= lo) and value <= hi
    if not ok:
        bracket = "(" if lo_open else "["
        suffix = f" {unit}" if unit else ""
        raise ValueError(f"{name} = {value!r}: must be a number in {bracket}{lo}, {hi}]{suffix}")


class StrictYAMLLoader(yaml.SafeLoader):
    """PyYAML's SafeLoader, except that a mapping with the same key twice is an error.

    (``yaml.safe_load`` silently keeps the last of two equal keys, so a config that sets
    ``n_steps`` twice would train with whichever comes last.) Merge keys (``<<``) keep
    their meaning: an explicit key may override a merged one.
    """

    source = "<yaml>"


def _construct_strict_mapping(loader: StrictYAMLLoader, node: yaml.MappingNode,
                              deep: bool = False) -> dict[Any, Any]:
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue
        key = loader.construct_object(key_node, deep=True)
        line = key_node.start_mark.line + 1
        try:
            first = seen.get(key)
        except TypeError:  # an unhashable key: construct_mapping says so below
            continue
        if first is not None:
            raise ValueError(f"{loader.source}: duplicate key {key!r} at lines {first} and "
                             f"{line} (YAML would silently keep only the last; remove one)")
        seen[key] = line
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


StrictYAMLLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
                                 _construct_strict_mapping)


def load_yaml_text(text: str, source: str) -> Any:
    """One YAML document, parsed with :class:`StrictYAMLLoader` (safe: plain data only;
    duplicate keys refused); any error is a ValueError naming ``source``."""
    loader = StrictYAMLLoader(text)
    loader.source = source
    try:
        return loader.get_single_data()
    except yaml.YAMLError as exc:
        raise ValueError(f"{source}: not valid YAML ({exc})") from None
    finally:
        loader.dispose()


def read_yaml(path: Path) -> Any:
    """The YAML document in ``path``: the project's one YAML file reader (every config,
    preset, load set and tuned-choice file is read through it). Unreadable files,
    invalid YAML and duplicate keys raise ValueError naming the file (and the key and
    both lines for a duplicate)."""
    try:
        text = Path(path).read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: cannot be read ({exc})") from None
    return load_yaml_text(text, str(path))


def read_yaml_mapping(path: Path, what: str) -> dict[str, Any]:
    """The mapping a YAML file holds (empty file: {}) via :func:`read_yaml`; ValueError
    naming the file when it is unreadable, not YAML, has a duplicate key or is not a
    mapping."""
    data = read_yaml(path) or {}
    if not isinstance(data, dict):
        raise ValueError(f"{path}: must hold a mapping of {what}")
    return data


def config_file(name_or_path: str | Path, directory: Path, field: str) -> Path:
    """``directory/<name>.yaml`` for a bare name, else the path as given; ValueError
    naming ``field`` and the names ``directory`` knows when there is no such file."""
    if isinstance(name_or_path, Path):
        path = name_or_path
    elif isinstance(name_or_path, str) and name_or_path:
        looks_like_path = name_or_path.endswith((".yaml", ".yml")) or "/" in name_or_path \
            or "\\" in name_or_path
        path = Path(name_or_path) if looks_like_path else directory / f"{name_or_path}.yaml"
    else:
        raise ValueError(f"{field} = {name_or_path!r}: must be a name or a path")
    if not path.is_file():
        known = sorted(p.stem for p in directory.glob("*.yaml"))
        raise ValueError(f"{field} = {str(name_or_path)!r}: no such file; "
                         f"known {field}s: {known}")
    return path


def check_choice(name: str, value: Any, allowed: tuple[Any, ...]) -> None:
    if value not in allowed:
        raise ValueError(f"{name} = {value!r}: must be one of {list(allowed)}")


def check_vec3(name: str, value: Any, bound: float) -> None:
    if not (isinstance(value, tuple | list) and len(value) == 3):
        raise ValueError(f"{name} = {value!r}: must be a list of 3 numbers")
    for i, v in enumerate(value):
        check_range(f"{name}[{i}]", v, -bound, bound, unit="m")


@dataclass(frozen=True)
class CabinetParams:
    """The outer shell and frame, standing on four feet (no tub)."""

    mass: float = 25.0
    depth: float = 0.54  # x
    width: float = 0.60  # y
    height: float = 0.85  # z
    com_height: float = 0.40
    # Explicit principal inertia (kg m^2); None derives a thin-walled box of the outer size.
    inertia: Vec3 | None = None
    foot_half_spacing_x: float = 0.24
    foot_half_spacing_y: float = 0.26
    foot_radius: float = 0.012
    foot_mu: float = 0.5
    # Compliant rubber feet: stiffness per foot (N/m) and damping (N s/m). The foot bounce
    # mode sqrt(4 k / M_total) must sit well above 15 Hz (900 rpm) so that it is not excited.
    foot_stiffness: float = 1.0e6
    foot_damping: float = 3.0e3

    def __post_init__(self) -> None:
        check_range("cabinet.mass", self.mass, 0, 200, lo_open=True, unit="kg")
        for n in ("depth", "width", "height"):
            check_range(f"cabinet.{n}", getattr(self, n), 0.2, 2.0, unit="m")
        check_range("cabinet.com_height", self.com_height, 0.0, self.height, lo_open=True, unit="m")
        if self.inertia is not None:
            if not (isinstance(self.inertia, tuple | list) and len(self.inertia) == 3):
                raise ValueError(f"cabinet.inertia = {self.inertia!r}: must be 3 numbers or null")
            for i, v in enumerate(self.inertia):
                check_range(f"cabinet.inertia[{i}]", v, 0, 100, lo_open=True, unit="kg m^2")
        # The feet stand inside the cabinet's footprint: the bound is half the cabinet's
        # size, so the message names both fields (either override can break it).
        for spacing, size in (("foot_half_spacing_x", "depth"), ("foot_half_spacing_y", "width")):
            try:
                check_range(f"cabinet.{spacing}", getattr(self, spacing), 0.05,
                            getattr(self, size) / 2, unit="m")
            except ValueError as exc:
                raise ValueError(f"{exc} (half of cabinet.{size} = {getattr(self, size)!r} "
                                 f"m: the feet stand inside the cabinet)") from None
        check_range("cabinet.foot_radius", self.foot_radius, 0.002, 0.05, unit="m")
        check_range("cabinet.foot_mu", self.foot_mu, 0, 3.0, lo_open=True)
        check_range("cabinet.foot_stiffness", self.foot_stiffness, 1e4, 1e8, unit="N/m")
        check_range("cabinet.foot_damping", self.foot_damping, 0, 1e6, unit="N s/m")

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

    mass: float = 33.0
    outer_radius: float = 0.27
    length: float = 0.36
    # Centre of the tub (on the drum axis) in the machine frame.
    center_x: float = 0.0
    center_height: float = 0.45
    inertia: Vec3 = (1.10, 1.15, 1.15)
    # Radial clearance to the cabinet: beyond it the tub meets the bump stop (a strike).
    clearance: float = 0.025
    # Bump stop (a rubber stop on the cabinet's inner wall), Hunt & Crossley's
    # F = K d^n (1 + 8 (1 - e) / (5 e) d'/v-) (Flores et al. 2011) on the penetration d
    # past the clearance. K and n: a progressive (Hertzian, n = 1.5) rubber stop that
    # holds a 1 m/s strike of the 45 kg unit to about 6 mm; e: rubber, 0.3-0.6. Approach
    # speeds below bump_min_approach_speed get its damping, so that a slow, grazing
    # contact stays stable at dt = 1 ms (the damping grows as 1/v-).
    bump_stiffness: float = 2.0e7  # N/m^n
    bump_exponent: float = 1.5
    bump_restitution: float = 0.5
    bump_min_approach_speed: float = 0.05  # m/s

    def __post_init__(self) -> None:
        check_range("tub.mass", self.mass, 0, 200, lo_open=True, unit="kg")
        check_range("tub.outer_radius", self.outer_radius, 0.15, 0.5, unit="m")
        check_range("tub.length", self.length, 0.1, 0.8, unit="m")
        check_range("tub.center_x", self.center_x, -0.2, 0.2, unit="m")
        check_range("tub.center_height", self.center_height, 0.2, 1.0, unit="m")
        if not (isinstance(self.inertia, tuple | list) and len(self.inertia) == 3):
            raise ValueError(f"tub.inertia = {self.inertia!r}: must be 3 numbers")
        for i, v in enumerate(self.inertia):
            check_range(f"tub.inertia[{i}]", v, 0, 100, lo_open=True, unit="kg m^2")
        check_range("tub.clearance", self.clearance, 0.002, 0.2, unit="m")
        check_range("tub.bump_stiffness", self.bump_stiffness, 1e3, 1e10, unit="N/m^n")
        check_range("tub.bump_exponent", self.bump_exponent, 1.0, 2.0)
        check_range("tub.bump_restitution", self.bump_restitution, 0.05, 1.0)
        check_range("tub.bump_min_approach_speed", self.bump_min_approach_speed, 1e-3, 1.0,
                    unit="m/s")


@dataclass(frozen=True)
class DrumParams:
    """The empty drum and its speed-controlled drive."""

    mass: float = 7.0
    radius: float = 0.24
    length: float = 0.30
    # Empty drum inertia about its axis (a perforated steel shell plus the spider).
    axial_inertia: float = 0.30
    transverse_inertia: float = 0.20
    motor_torque_limit: float = 40.0  # N m at the drum
    # The velocity loop's gain is PyBullet's velocity motor; this only lifts its speed cap.
    max_rpm: float = 1600.0

    def __post_init__(self) -> None:
        check_range("drum.mass", self.mass, 0, 50, lo_open=True, unit="kg")
        check_range("drum.radius", self.radius, 0.1, 0.4, unit="m")
        check_range("drum.length", self.length, 0.1, 0.8, unit="m")
        check_range("drum.axial_inertia", self.axial_inertia, 0, 10, lo_open=True, unit="kg m^2")
        check_range("drum.transverse_inertia", self.transverse_inertia, 0, 10, lo_open=True,
                    unit="kg m^2")
        check_range("drum.motor_torque_limit", self.motor_torque_limit, 0, 1000, lo_open=True,
                    unit="N m")
        check_range("drum.max_rpm", self.max_rpm, 100, 3000, unit="rpm")


@dataclass(frozen=True)
class SpringParams:
    """Two top springs (left/right) from the cabinet top to the tub, preloaded."""

    # A V of inclined springs (about 43 deg from vertical) gives the tub lateral as well
    # as vertical stiffness; with the defaults below all six rigid-body modes of the
    # suspended unit sit between 3.1 and 6.9 Hz (see washenv/plant/linear.py).
    stiffness: float = 13.0e3  # N/m, each
    cabinet_anchor_y: float = 0.28
    cabinet_anchor_z: float = 0.80
    tub_anchor_y: float = 0.15
    tub_anchor_z: float = 0.66

    def __post_init__(self) -> None:
        check_range("spring.stiffness", self.stiffness, 0, 1e6, lo_open=True, unit="N/m")
        check_range("spring.cabinet_anchor_y", self.cabinet_anchor_y, 0.02, 0.5, unit="m")
        check_range("spring.cabinet_anchor_z", self.cabinet_anchor_z, 0.1, 2.0, unit="m")
        check_range("spring.tub_anchor_y", self.tub_anchor_y, 0.02, 0.5, unit="m")
        check_range("spring.tub_anchor_z", self.tub_anchor_z, 0.1, 2.0, unit="m")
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

    angle_deg: float = 55.0  # to the floor
    tub_anchor_y: float = 0.12
    tub_anchor_z: float = 0.20
    cabinet_anchor_z: float = 0.05
    element_stiffness: float = 1.5e3  # N/m, axial, each (unknown in the paper)
    stick_velocity: float = 0.02  # m/s
    left_forces: tuple[float, ...] = TABLE1_LEFT_N
    right_forces: tuple[float, ...] = TABLE1_RIGHT_N
    # "active" applies the level's friction; "released" removes friction (stiffness stays).
    mode: str = "active"

    def __post_init__(self) -> None:
        check_range("damper.angle_deg", self.angle_deg, 10, 90, unit="deg")
        check_range("damper.tub_anchor_y", self.tub_anchor_y, 0.0, 0.5, unit="m")
        check_range("damper.tub_anchor_z", self.tub_anchor_z, 0.05, 1.5, unit="m")
        check_range("damper.cabinet_anchor_z", self.cabinet_anchor_z, 0.0, 1.0, unit="m")
        if self.cabinet_anchor_z >= self.tub_anchor_z:
            raise ValueError(
                f"damper.cabinet_anchor_z = {self.cabinet_anchor_z}: must be below "
                f"damper.tub_anchor_z = {self.tub_anchor_z} (the dampers stand under the tub)")
        check_range("damper.element_stiffness", self.element_stiffness, 0, 1e6, unit="N/m")
        check_range("damper.stick_velocity", self.stick_velocity, 1e-4, 1.0, unit="m/s")
        for side in ("left_forces", "right_forces"):
            forces = getattr(self, side)
            if not (isinstance(forces, tuple | list) and len(forces) == N_LEVELS):
                raise ValueError(f"damper.{side}: must be a list of {N_LEVELS} forces (N)")
            for i, f in enumerate(forces):
                check_range(f"damper.{side}[{i}]", f, 0, 5000, unit="N")
        check_choice("damper.mode", self.mode, ("active", "released"))

    def force_limits(self, level_left: int, level_right: int) -> tuple[float, float]:
        if self.mode == "released":
            return 0.0, 0.0
        return float(self.left_forces[level_left]), float(self.right_forces[level_right])


@dataclass(frozen=True)
class GasketParams:
    """Door gasket and bellows: a 6-axis elastic link between tub front and cabinet front.

    It constrains the tub's pitch and yaw (a real machine's bellows does) so that the
    spinning drum's gyroscopic coupling cannot tumble the tub.
    """

    # An equivalent element, not a bellows model: axial stiffness carries the tub along x
    # (springs and dampers act in the y-z plane); roll stiffness keeps the roll mode away
    # from the lateral one they couple with.
    translational_stiffness: Vec3 = (18.0e3, 2.5e3, 1.0e3)  # N/m, along x, y, z
    rotational_stiffness: Vec3 = (2500.0, 1200.0, 1200.0)  # N m/rad about x, y, z
    translational_damping: float = 40.0  # N s/m, each axis
    # Rubber: a loss factor of about 0.15 at the roll mode (eta k / omega). Less leaves
    # the roll mode near 400 rpm so lightly damped that a 0.5 kg load lifts a foot.
    rotational_damping: float = 10.0  # N m s/rad, each axis

    def __post_init__(self) -> None:
        for name in ("translational_stiffness", "rotational_stiffness"):
            v = getattr(self, name)
            if not (isinstance(v, tuple | list) and len(v) == 3):
                raise ValueError(f"gasket.{name} = {v!r}: must be 3 numbers")
            for i, k in enumerate(v):
                check_range(f"gasket.{name}[{i}]", k, 0, 1e7)
        check_range("gasket.translational_damping", self.translational_damping, 0, 1e5,
                    unit="N s/m")
        check_range("gasket.rotational_damping", self.rotational_damping, 0, 1e4,
                    unit="N m s/rad")


@dataclass(frozen=True)
class ActuatorParams:
    """The step motor that moves both damper bracelets one level per pulse."""

    step_rate_hz: float = 20.0  # levels per second
    latency_s: float = 0.3  # measurement-to-actuation delay (paper: 300 ms acquisition)
    per_side: bool = False

    def __post_init__(self) -> None:
        check_range("actuator.step_rate_hz", self.step_rate_hz, 0, 10000, lo_open=True, unit="Hz")
        check_range("actuator.latency_s", self.latency_s, 0, 10, unit="s")
        if not isinstance(self.per_side, bool):
            raise ValueError(f"actuator.per_side = {self.per_side!r}: must be true or false")


@dataclass(frozen=True)
class ImuParams:
    """MPU-6050-like IMU on the middle of the top-front panel."""

    position: Vec3 = (0.27, 0.0, 0.80)  # machine frame, on the cabinet
    sample_period: float = 0.3  # s, what the host reads (paper: 300 ms)
    gyro_range_dps: float = 2000.0
    accel_range_g: float = 16.0
    adc_bits: int = 16
    # Datasheet orders of magnitude: 0.005 deg/s/sqrt(Hz) and 400 ug/sqrt(Hz).
    gyro_noise_density: float = 0.005
    accel_noise_density: float = 400e-6
    # Residual bias after a start-up calibration, drawn once per episode.
    gyro_bias_std_dps: float = 0.05
    accel_bias_std_g: float = 0.01
    dlpf_hz: float = 44.0  # on-chip digital low-pass (DLPF_CFG = 3)

    def __post_init__(self) -> None:
        check_vec3("imu.position", self.position, 2.0)
        check_range("imu.sample_period", self.sample_period, 1e-3, 10, unit="s")
        check_range("imu.gyro_range_dps", self.gyro_range_dps, 100, 5000, unit="deg/s")
        check_range("imu.accel_range_g", self.accel_range_g, 1, 64, unit="g")
        if not isinstance(self.adc_bits, int) or not 8 <= self.adc_bits <= 24:
            raise ValueError(f"imu.adc_bits = {self.adc_bits!r}: must be an integer in [8, 24]")
        check_range("imu.gyro_noise_density", self.gyro_noise_density, 0, 1)
        check_range("imu.accel_noise_density", self.accel_noise_density, 0, 0.1)
        check_range("imu.gyro_bias_std_dps", self.gyro_bias_std_dps, 0, 50, unit="deg/s")
        check_range("imu.accel_bias_std_g", self.accel_bias_std_g, 0, 1, unit="g")
        check_range("imu.dlpf_hz", self.dlpf_hz, 1, 500, unit="Hz")


@dataclass(frozen=True)
class SimParams:
    dt: float = 1e-3
    gravity: float = 9.81
    solver_iterations: int = 50
    # Validation modes: tub welded to the cabinet; cabinet welded to the world.
    suspension_locked: bool = False
    cabinet_fixed: bool = False
    # Abort when any body speed exceeds this (m/s): the integration has blown up.
    max_body_speed: float = 20.0

    def __post_init__(self) -> None:
        check_range("sim.dt", self.dt, 1e-5, 5e-3, unit="s")
        check_range("sim.gravity", self.gravity, 0, 20, unit="m/s^2")
        if not isinstance(self.solver_iterations, int) or not 10 <= self.solver_iterations <= 1000:
            raise ValueError(f"sim.solver_iterations = {self.solver_iterations!r}: must be an "
                             "integer in [10, 1000] (below 10 PyBullet's friction is wrong)")
        for n in ("suspension_locked", "cabinet_fixed"):
            if not isinstance(getattr(self, n), bool):
                raise ValueError(f"sim.{n} = {getattr(self, n)!r}: must be true or false")
        check_range("sim.max_body_speed", self.max_body_speed, 0.1, 1e4, unit="m/s")


@dataclass(frozen=True)
class PaperIndexParams:
    """Table 2 of the paper: the inputs of its walking index (eq. 19), not a plant."""

    foot_spacing_d: float = 0.54
    x1: float = 0.2
    x2: float = 0.34
    machine_mass: float = 67.0
    friction_n: float = 5.0
    passive_stiffness: float = 250.0  # k3 = k4, N/m
    passive_amplitude: float = 0.1  # p3 = p4 = 0.1 sin(5 t), m
    passive_omega: float = 5.0  # rad/s
    unbalance_radius: float = 0.2
    unbalance_mass: float = 10.0
    beta_deg: float = 55.0

    def __post_init__(self) -> None:
        for f in fields(self):
            check_range(f"paper_index.{f.name}", getattr(self, f.name), 0, 1e4)


@dataclass(frozen=True)
class MachineParams:
    """Everything that defines the simulated machine, resolved."""

    preset: str = "realistic"
    cabinet: CabinetParams = field(default_factory=CabinetParams)
    tub: TubParams = field(default_factory=TubParams)
    drum: DrumParams = field(default_factory=DrumParams)
    spring: SpringParams = field(default_factory=SpringParams)
    damper: DamperParams = field(default_factory=DamperParams)
    gasket: GasketParams = field(default_factory=GasketParams)
    actuator: ActuatorParams = field(default_factory=ActuatorParams)
    imu: ImuParams = field(default_factory=ImuParams)
    sim: SimParams = field(default_factory=SimParams)
    paper_index: PaperIndexParams = field(default_factory=PaperIndexParams)

    @classmethod
    def from_preset(cls, preset: str = "realistic",
                    overrides: Mapping[str, Any] | None = None) -> MachineParams:
        """Resolve ``configs/presets/<preset>.yaml`` and then ``overrides`` (nested or dotted)."""
        path = PRESET_DIR / f"{preset}.yaml"
        if not path.is_file():
            known = sorted(p.stem for p in PRESET_DIR.glob("*.yaml"))
            raise ValueError(f"preset = {preset!r}: must be one of {known}")
        data = read_yaml_mapping(path, "parameter sections")
        params = apply_overrides(cls(preset=preset), data, source=str(path))
        if overrides:
            params = apply_overrides(params, overrides, source="overrides")
        return params

    @classmethod
    def from_yaml(cls, path: str | Path, preset: str = "realistic") -> MachineParams:
        p = Path(path)
        if not p.is_file():
            raise ValueError(f"params file {str(p)!r}: no such file")
        data = read_yaml_mapping(p, "parameter sections")
        return cls.from_preset(preset, data)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    # Derived quantities used by the plant, the metrics and the tests.
    def suspended_mass(self, laundry_mass: float) -> float:
        """Tub + drum + laundry: the mass M of the mass-ratio limit (no unbalance)."""
        return self.tub.mass + self.drum.mass + laundry_mass


def _nest(overrides: Mapping[str, Any]) -> dict[str, Any]:
    """Turn dotted keys ("damper.angle_deg") into nested dicts."""
    nested: dict[str, Any] = {}
    for key, value in overrides.items():
        if not isinstance(key, str):
            raise ValueError(f"override key {key!r}: must be a string")
        parts = key.split(".")
        node = nested
        for p in parts[:-1]:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise ValueError(f"override {key!r}: conflicts with another override")
        if isinstance(value, Mapping) and isinstance(node.get(parts[-1]), dict):
            node[parts[-1]].update(value)
        else:
            node[parts[-1]] = dict(value) if isinstance(value, Mapping) else value
    return nested


def apply_overrides(obj: Any, overrides: Mapping[str, Any], *, source: str = "overrides",
                    prefix: str = "") -> Any:
    """Return a copy of the frozen dataclass ``obj`` with ``overrides`` applied recursively.

    Unknown keys raise ValueError naming the key and the allowed ones; the dataclasses'
    own validation names out-of-range values.
    """
    if not isinstance(overrides, Mapping):
        raise ValueError(f"{source}: {prefix or 'overrides'} must be a mapping, "
                         f"got {type(overrides).__name__}")
    allowed = {f.name: f for f in fields(obj) if f.name != "preset"}
    changes: dict[str, Any] = {}
    for key, value in _nest(overrides).items():
        name = f"{prefix}{key}"
        if key not in allowed:
            raise ValueError(f"{source}: unknown parameter {name!r}; allowed under "
                             f"{prefix.rstrip('.') or 'top level'}: {sorted(allowed)}")
        current = getattr(obj, key)
        if is_dataclass(current):
            changes[key] = apply_overrides(current, value, source=source, prefix=f"{name}.")
        else:
            if isinstance(value, list):
                value = tuple(value)
            changes[key] = value
    return replace(obj, **changes)
