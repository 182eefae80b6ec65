"""Policy spec strings -> policy objects: the names the CLI and the harness accept.

``uncontrolled`` | ``fixed:K`` | ``random`` | ``rule`` | ``rule:bin=W`` | ``resonance``
| ``resonance:margin=M`` | ``schedule:L0@R1,L1@R2,...,Ln`` (level L0 below R1 rpm, L1
from R1 to R2, ..., Ln above Rn; see :class:`agents.baselines.ScheduleLevel`) |
``ppo:PATH``.

Tuned baselines, chosen on the validation split by ``washenv tune --split validation
--seed 0`` (:func:`agents.tune.tune_baselines`) and read from ``configs/baselines/``
(:data:`BASELINES_DIR`); each keeps the alias as its ``name``:

- ``rule:calibrated``: the Table 1 rule with ``bin_width`` from ``rule-calibrated.yaml``;
- ``fixed:best``: the fixed level ``level`` from ``fixed-best.yaml``;
- ``schedule:tuned``: the speed schedule ``schedule`` from ``schedule-tuned.yaml``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from agents.base import Policy
from agents.baselines import FixedLevel, RandomLevel, ResonanceSwitch, ScheduleLevel
from agents.rule import GradientRule
from washenv.params import CONFIG_DIR, read_yaml

SPECS = ("uncontrolled", "fixed:K", "fixed:best", "random", "rule", "rule:bin=W",
         "rule:calibrated", "resonance", "resonance:margin=M", "schedule:L0@R1,L1@R2,L2",
         "schedule:tuned", "ppo:PATH")

BASELINES_DIR = CONFIG_DIR / "baselines"
TUNE_COMMAND = "washenv tune --split validation --seed 0"

# alias -> (file stem in BASELINES_DIR, key holding the choice)
TUNED = {"rule:calibrated": ("rule-calibrated", "bin_width"),
         "fixed:best": ("fixed-best", "level"),
         "schedule:tuned": ("schedule-tuned", "schedule")}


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
                         f"`{TUNE_COMMAND}` (agents.tune.tune_baselines)")
    try:
        data = read_yaml(path)
    except ValueError as exc:
        raise ValueError(f"policy {alias!r}: {exc}") from None
    if not isinstance(data, Mapping) or key not in data:
        raise ValueError(f"policy {alias!r}: {path}: must be a mapping with key {key!r}; "
                         f"rewrite it with `{TUNE_COMMAND}`")
    return data


def _tuned(alias: str, build: Callable[[Any], Policy]) -> Policy:
    data = read_tuned(alias)
    key = TUNED[alias][1]
    try:
        policy = build(data[key])
    except (ValueError, TypeError) as exc:
        raise ValueError(f"policy {alias!r}: {tuned_path(alias)}: {key} = {data[key]!r}: "
                         f"{exc}") from None
    policy.name = alias
    return policy


def _fixed_level(value: Any) -> FixedLevel:
    return FixedLevel(value)


def _bin_width(value: Any) -> GradientRule:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError("must be a positive number")
    return GradientRule(float(value))


def _schedule(value: Any) -> ScheduleLevel:
    if not isinstance(value, str):
        raise ValueError("must be a schedule spec string such as '0@300,11'")
    return ScheduleLevel.from_spec(value)


def _option(spec: str, arg: str, key: str) -> float:
    if not arg.startswith(f"{key}="):
        raise ValueError(f"policy {spec!r}: expected '{spec.split(':')[0]}:{key}=<number>'")
    try:
        return float(arg[len(key) + 1:])
    except ValueError:
        raise ValueError(f"policy {spec!r}: {key} must be a number") from None


def make_policy(spec: str, *, trust_model: bool = False) -> Policy:
    """Build the policy a spec string names; ValueError lists what is allowed."""
    if not isinstance(spec, str) or not spec:
        raise ValueError(f"policy {spec!r}: must be one of {list(SPECS)}")
    kind, _, arg = spec.partition(":")
    if kind == "uncontrolled" and not arg:
        return FixedLevel(0)
    if spec == "fixed:best":
        return _tuned(spec, _fixed_level)
    if kind == "fixed":
        try:
            return FixedLevel(int(arg))
        except ValueError:
            raise ValueError(f"policy {spec!r}: fixed:K needs K in 0..11 "
                             "(or fixed:best)") from None
    if kind == "random" and not arg:
        return RandomLevel()
    if spec == "rule:calibrated":
        return _tuned(spec, _bin_width)
    if kind == "rule":
        return GradientRule(_option(spec, arg, "bin")) if arg else GradientRule()
    if kind == "resonance":
        return ResonanceSwitch(_option(spec, arg, "margin")) if arg else ResonanceSwitch()
    if spec == "schedule:tuned":
        return _tuned(spec, _schedule)
    if kind == "schedule":
        return ScheduleLevel.from_spec(spec)
    if kind == "ppo":
        path = Path(arg)
        if not arg or not (path.exists() or path.with_suffix(".zip").exists()):
            raise ValueError(f"policy {spec!r}: model file {arg!r} does not exist")
        from agents.ppo import load_ppo_policy  # torch only when a PPO policy is asked for

        return load_ppo_policy(path, trust_model=trust_model, name=spec)
    raise ValueError(f"policy {spec!r}: unknown; allowed: {list(SPECS)}")
