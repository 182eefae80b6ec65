"""The whole simulated machine: :class:`MachineParams`, resolved from a preset.

``MachineParams.from_preset`` reads ``configs/presets/<name>.yaml`` and applies user
overrides (nested or dotted keys) on top, into one inspectable, frozen object.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from washenv.params import parts
from washenv.params.files import PRESET_DIR, read_yaml_mapping
from washenv.params.overrides import apply_overrides
from washenv.params.paper import PaperIndexParams


@dataclass(frozen=True)
class MachineParams:
    """Everything that defines the simulated machine, resolved."""

    preset: str = "realistic"
    cabinet: parts.CabinetParams = field(default_factory=parts.CabinetParams)
    tub: parts.TubParams = field(default_factory=parts.TubParams)
    drum: parts.DrumParams = field(default_factory=parts.DrumParams)
    spring: parts.SpringParams = field(default_factory=parts.SpringParams)
    damper: parts.DamperParams = field(default_factory=parts.DamperParams)
    gasket: parts.GasketParams = field(default_factory=parts.GasketParams)
    actuator: parts.ActuatorParams = field(default_factory=parts.ActuatorParams)
    imu: parts.ImuParams = field(default_factory=parts.ImuParams)
    drive_sensor: parts.DriveSensorParams = field(default_factory=parts.DriveSensorParams)
    sim: parts.SimParams = field(default_factory=parts.SimParams)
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
