"""Policy spec strings -> policy objects: the names the CLI and the harness accept.

``uncontrolled`` | ``fixed:K`` | ``random`` | ``rule`` | ``rule:bin=W`` | ``resonance``
| ``resonance:margin=M`` | ``ppo:PATH``.
"""

from __future__ import annotations

from pathlib import Path

from agents.base import Policy
from agents.baselines import FixedLevel, RandomLevel, ResonanceSwitch
from agents.rule import GradientRule

SPECS = ("uncontrolled", "fixed:K", "random", "rule", "rule:bin=W", "resonance",
         "resonance:margin=M", "ppo:PATH")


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
    if kind == "fixed":
        try:
            return FixedLevel(int(arg))
        except ValueError:
            raise ValueError(f"policy {spec!r}: fixed:K needs K in 0..11") from None
    if kind == "random" and not arg:
        return RandomLevel()
    if kind == "rule":
        return GradientRule(_option(spec, arg, "bin")) if arg else GradientRule()
    if kind == "resonance":
        return ResonanceSwitch(_option(spec, arg, "margin")) if arg else ResonanceSwitch()
    if kind == "ppo":
        path = Path(arg)
        if not arg or not (path.exists() or path.with_suffix(".zip").exists()):
            raise ValueError(f"policy {spec!r}: model file {arg!r} does not exist")
        from agents.ppo import load_ppo_policy  # torch only when a PPO policy is asked for

        return load_ppo_policy(path, trust_model=trust_model, name=spec)
    raise ValueError(f"policy {spec!r}: unknown; allowed: {list(SPECS)}")
