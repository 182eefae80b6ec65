"""Typed, frozen parameters of the simulated machine, its presets and YAML overrides.

The package, one job a module:

- :mod:`~washenv.params.checks`: the field validators (``check_range`` and friends).
- :mod:`~washenv.params.files`: the shipped config folders (``CONFIG_DIR``,
  ``PRESET_DIR``) and the strict YAML reader every config goes through.
- :mod:`~washenv.params.paper`: the paper's Table 1 force levels and Table 2 inputs.
- :mod:`~washenv.params.parts`: one validated dataclass per part of the machine.
- :mod:`~washenv.params.overrides`: dotted or nested overrides onto frozen dataclasses.
- :mod:`~washenv.params.machine`: ``MachineParams``, a preset plus overrides, resolved.

Import from the package (``from washenv.params import MachineParams``); the modules'
layout is not part of the interface.
"""

from __future__ import annotations

from washenv.params.checks import (
    bounded,
    check_bounds,
    check_choice,
    check_keys,
    check_range,
    check_section,
    is_finite_number,
    required,
)
from washenv.params.files import (
    CONFIG_DIR,
    PRESET_DIR,
    StrictYAMLLoader,
    config_file,
    load_yaml_text,
    package_data_dir,
    read_yaml,
    read_yaml_mapping,
)
from washenv.params.machine import MachineParams
from washenv.params.overrides import apply_overrides
from washenv.params.paper import N_LEVELS, TABLE1_LEFT_N, TABLE1_RIGHT_N, PaperIndexParams
from washenv.params.parts import (
    ActuatorParams,
    CabinetParams,
    DamperParams,
    DriveSensorParams,
    DrumParams,
    GasketParams,
    ImuParams,
    SimParams,
    SpringParams,
    TubParams,
    Vec3,
)

__all__ = [
    "CONFIG_DIR",
    "N_LEVELS",
    "PRESET_DIR",
    "TABLE1_LEFT_N",
    "TABLE1_RIGHT_N",
    "ActuatorParams",
    "CabinetParams",
    "DamperParams",
    "DrumParams",
    "GasketParams",
    "DriveSensorParams",
    "ImuParams",
    "MachineParams",
    "PaperIndexParams",
    "SimParams",
    "SpringParams",
    "StrictYAMLLoader",
    "TubParams",
    "Vec3",
    "apply_overrides",
    "bounded",
    "check_bounds",
    "check_choice",
    "check_keys",
    "check_range",
    "check_section",
    "required",
    "config_file",
    "is_finite_number",
    "load_yaml_text",
    "package_data_dir",
    "read_yaml",
    "read_yaml_mapping",
]
