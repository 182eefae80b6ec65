"""The tuned baselines' choices: one YAML file each in ``configs/baselines/``.

``washenv tune --split validation --seed 0`` (washenv_agents.spin_cycle.cycle_tune) writes
them; the policy aliases ``rule:calibrated``, ``fixed:best`` and ``schedule:tuned`` read them, and
``washenv list policies`` shows them. Reading lives here, beside the other config files,
so that listing them needs no policy code.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from washenv.params import CONFIG_DIR, read_yaml

BASELINES_DIR = CONFIG_DIR / "baselines"
TUNE_COMMAND = "washenv tune --split validation --seed 0"

#: alias -> (file stem in BASELINES_DIR, key holding the choice)
TUNED = {"rule:calibrated": ("rule-calibrated", "bin_width"),
         "fixed:best": ("fixed-best", "level"),
         "schedule:tuned": ("schedule-tuned", "schedule"),
         # SpinControl's, written by `washenv tune --task spin`
         # (washenv_agents.spin_control.control_tune)
         "cap:best": ("spin-cap-best", "cap_rpm"),
         "firmware": ("spin-firmware", "params"),
         "firmware:vibration": ("spin-firmware-vibration", "params")}


SPIN_TUNE_COMMAND = "washenv tune --task spin --split spin-validation --seed 0"
SPIN_ALIASES = ("cap:best", "firmware", "firmware:vibration")


def _command(alias: str) -> str:
    return SPIN_TUNE_COMMAND if alias in SPIN_ALIASES else TUNE_COMMAND


def tuned_path(alias: str) -> Path:
    """The YAML file a tuned alias reads (under :data:`BASELINES_DIR`, looked up at call
    time so tests can point it elsewhere)."""
    return BASELINES_DIR / f"{TUNED[alias][0]}.yaml"


def read_tuned(alias: str) -> Mapping[str, Any]:
    """The tuned choice's YAML mapping; ValueError naming the file (and, when it is
    missing, the command that writes it)."""
    path = tuned_path(alias)
    key = TUNED[alias][1]
    if not path.is_file():
        raise ValueError(f"policy {alias!r}: {path} does not exist; it is written by "
                         f"`{_command(alias)}`")
    try:
        data = read_yaml(path)
    except ValueError as exc:
        raise ValueError(f"policy {alias!r}: {exc}") from None
    if not isinstance(data, Mapping) or key not in data:
        raise ValueError(f"policy {alias!r}: {path}: must be a mapping with key {key!r}; "
                         f"rewrite it with `{_command(alias)}`")
    return data


def tuned_choices(policies: Iterable[str]) -> dict[str, Any]:
    """What each tuned alias among ``policies`` reads now (its file's choice key); an
    evaluation's config.json records it."""
    return {p: read_tuned(p)[TUNED[p][1]] for p in policies if p in TUNED}
