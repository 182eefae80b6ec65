"""What SpinCycle is made with: ``SpinCycleConfig``, the one source of the env's
defaults, and the files of defaults in ``configs/env/``.

Light on purpose (no PyBullet, no numba): the command line reads the defaults from here.
The checking that turns arguments into a config is in arguments.py.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path
from typing import Any

from washenv.loads import LoadSpec
from washenv.params import CONFIG_DIR, config_file, read_yaml_mapping
from washenv.profiles import SpinProfile
from washenv.score import DEFAULT_SCORE

#: What ``terminate_on`` may name: walking past ``max_walk``, a foot off the floor longer
#: than ``max_lift_off``, and the first tub strike.
TERMINATIONS = ("walked", "lift_off", "tub_strike")


@dataclass(frozen=True)
class SpinCycleConfig:
    """Everything the env was made with, resolved (``env.unwrapped.config``)."""

    preset: str = "realistic"
    load: LoadSpec | str = "default"
    profile: SpinProfile = field(default_factory=SpinProfile.ramp)
    control_period: float = 0.6
    imu_period: float = 0.3
    reward: dict[str, float] = field(default_factory=lambda: {"j_v": 1.0})
    per_side: bool = False
    history: int = 2
    raw_imu: bool = False
    max_walk: float = 0.05  # m of cabinet drift
    max_lift_off: float = 0.5  # s of continuous lift-off
    overrides: Mapping[str, Any] = field(default_factory=dict)
    terminate_on: tuple[str, ...] = ()
    max_tilt_deg: float = 30.0
    window_rms: bool = False
    score: str | None = DEFAULT_SCORE


#: The config's fields, in their order: the env's keyword arguments besides ``config``,
#: ``step_loop`` and ``render_mode``.
CONFIG_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(SpinCycleConfig))


def default_arguments() -> dict[str, Any]:
    """Each field's default, fresh (the mutable ones from their factories)."""
    out: dict[str, Any] = {}
    for f in fields(SpinCycleConfig):
        if f.default_factory is not MISSING:
            out[f.name] = f.default_factory()
        else:
            out[f.name] = f.default
    return out


ENV_CONFIG_DIR = CONFIG_DIR / "env"


def env_config_path(name_or_path: str) -> Path:
    """The file of ``configs/env/<name>.yaml`` (or a YAML path); ValueError if none."""
    return config_file(name_or_path, ENV_CONFIG_DIR, "config")


def load_env_config(name_or_path: str) -> dict[str, Any]:
    """Keyword defaults from ``configs/env/<name>.yaml`` (or a YAML path)."""
    return read_yaml_mapping(env_config_path(name_or_path), "env arguments")
