"""Policy spec strings -> policy objects: the names the CLI and the harness accept.

``uncontrolled`` | ``fixed:K`` | ``random`` | ``rule`` | ``rule:bin=W`` | ``resonance``
| ``resonance:margin=M`` | ``schedule:L0@R1,L1@R2,...,Ln`` (level L0 below R1 rpm, L1
from R1 to R2, ..., Ln above Rn; see :class:`washenv_agents.damper_schedules.ScheduleLevel`)
| ``ppo:PATH``.

Tuned baselines, chosen on the validation split by ``washenv tune --split validation
--seed 0`` (:func:`washenv_agents.spin_cycle.cycle_tune.tune_baselines`) and read from
``configs/baselines/`` (:data:`washenv.baseline_files.BASELINES_DIR`); each keeps the
alias as its ``name``:

- ``rule:calibrated``: the Table 1 rule with ``bin_width`` from ``rule-calibrated.yaml``;
- ``fixed:best``: the fixed level ``level`` from ``fixed-best.yaml``;
- ``schedule:tuned``: the speed schedule ``schedule`` from ``schedule-tuned.yaml``.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from washenv import ENV_ID, SPIN_CONTROL_ID
from washenv.baseline_files import TUNED, read_tuned, tuned_path
from washenv.policy import Policy
from washenv_agents.damper_schedules import ScheduleLevel
from washenv_agents.spin_cycle.cycle_baselines import FixedLevel, RandomLevel, ResonanceSwitch
from washenv_agents.spin_cycle.rule import GradientRule

#: Every spec form this package's families accept -> what it means (``washenv list
#: policies`` prints them; an unknown spec's error lists them).
SPECS: dict[str, str] = {
    "uncontrolled": "level 0 (the stiffest) held",
    "fixed:K": "level K (0-11) held",
    "fixed:best": "the fixed level chosen on validation (configs/baselines/fixed-best.yaml)",
    "random": "a uniformly random level each step",
    "rule": "the paper's Table 1 gradient rule (bin width 50)",
    "rule:bin=W": "the Table 1 rule with bin width W",
    "rule:calibrated": "the Table 1 rule with the bin width chosen on validation",
    "resonance": "stiff while crossing the suspension's modal band, soft above it",
    "resonance:margin=M": "the same with a band margin M",
    "schedule:L0@R1,L1@R2,L2": "level L0 below R1 rpm, L1 from R1 to R2, L2 above",
    "schedule:tuned": "the speed schedule chosen on validation",
    "full": "SpinControl: straight to the 1,400 rpm set-point, schedule:tuned's dampers",
    "cap:R": "SpinControl: straight to set-point R rpm (93, 200, 300, ..., 1400)",
    "cap:best": "SpinControl: the single top speed chosen on spin-validation",
    "plan:K@R": "SpinControl: redistribute K times, then set-point R rpm",
    "plan:K@R/L@B": "SpinControl: the same with the dampers at level L below B rpm, 11 above",
    "plan:K<U@R": "SpinControl, privileged: redistribute while the true static unbalance "
                  "is above U kg m (at most K times), then set-point R rpm",
    "plan:K<U,C@R": "SpinControl, privileged: the same while the static unbalance is above "
                    "U or the couple above C kg m",
    "plan:K<U[,C]@R|F": "SpinControl, privileged: the same, but F rpm if the truth is still "
                        "above the thresholds",
    "firmware": "SpinControl: the industry's logic (measure the torque ripple, redistribute, "
                "cap by a threshold table), tuned on spin-validation",
    "firmware:vibration": "SpinControl: the firmware plus the industry's second sensor (the "
                          "cabinet's vibration checked on the way up: redistribute or cap), "
                          "tuned on spin-validation",
    "firmware:manual": "SpinControl: the firmware with a shipped manual's numbers (480 g, "
                       "1,030 g)",
    "firmware:KEY=V,...": "SpinControl: the firmware logic with these FirmwareParams (and "
                          "check_rpm, threshold_g, response, samples: a vibration check)",
    "ppo:DIR": "an exported PPO model (policy.pt + model.json; weights only, safe)",
    "rllib:CHECKPOINT": "an RLlib PPO checkpoint written by washenv train --engine rllib "
                        "(unpickles code: needs --trust-model); it runs in the env of its "
                        "washenv.json, through its own connectors",
    "ppo:FILE.zip": "a plain SB3 archive: PPO, or sb3-contrib's MaskablePPO or RecurrentPPO "
                    "(unpickles code: needs --trust-model); it runs in the env of its rl-zoo3 "
                    "sidecar, FILE/args.yml (env: a washenv id, env_kwargs) and "
                    "FILE/vecnormalize.pkl, or of --policy-env",
}
FAMILIES = ("uncontrolled", "fixed", "random", "rule", "resonance", "schedule", "full", "cap",
            "plan", "firmware", "ppo", "rllib")
#: Each task's policies an evaluation runs by default (``shipped``: every shipped model
#: trained on it) and its oracle's grid.
TASKS = {
    ENV_ID: (("uncontrolled", "rule", "rule:calibrated", "fixed:best", "schedule:tuned",
              "resonance", "shipped"), "washenv_agents.oracle_grids:spin_cycle_plans"),
    SPIN_CONTROL_ID: (("full", "cap:best", "firmware", "firmware:vibration",
                       "firmware:manual", "oracle", "shipped"),
                      "washenv_agents.oracle_grids:oracle_plans"),
}


def register_policies(registry: Any) -> None:
    """The ``washenv.policies`` entry point (pyproject.toml): this package's families,
    each built by :func:`make_policy`, and each task's default policies and oracle grid."""
    for family in FAMILIES:
        registry.register(family, "washenv_agents.registry:make_policy",
                          {s: what for s, what in SPECS.items()
                           if s.partition(":")[0] == family})
    for env_id, (defaults, grid) in TASKS.items():
        registry.register_task(env_id, defaults=defaults, grid=grid)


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


def _spin_baseline(spec: str, kind: str, arg: str) -> Policy:
    from washenv_agents.spin_control.control_baselines import (
        DEFAULT_DAMPERS,
        Firmware,
        FirmwareParams,
        SpinPlan,
    )

    if spec == "full":
        return _named(SpinPlan(0, 1400.0), spec)
    if spec == "cap:best":
        return _tuned(spec, lambda v: SpinPlan(0, float(v)))
    if spec == "firmware":
        return _tuned(spec, lambda v: Firmware(FirmwareParams.from_mapping(dict(v))))
    if spec == "firmware:manual":
        return _named(Firmware(), spec)
    if spec == "firmware:vibration":
        return _tuned(spec, lambda v: Firmware(FirmwareParams.from_mapping(dict(v))))
    if kind == "firmware":  # firmware:key=value,... (a tuning candidate)
        try:
            return _named(Firmware(FirmwareParams.from_pairs(arg)), spec)
        except ValueError as exc:
            raise ValueError(f"policy {spec!r}: firmware:KEY=VALUE,... needs keys of "
                             f"FirmwareParams ({exc})") from None
    if kind == "cap":
        try:
            return _named(SpinPlan(0, float(arg)), spec)
        except ValueError:
            raise ValueError(f"policy {spec!r}: cap:R needs R, a set-point of the drive "
                             "(93, 200, 300, ..., 1400 rpm), or cap:best") from None
    head, _, dampers = arg.partition("/")
    k, at, cap = head.partition("@")
    k, lt, until = k.partition("<")
    until, comma, couple = until.partition(",")
    cap, bar, fallback = cap.partition("|")
    try:
        if not at:
            raise ValueError("no '@'")
        schedule = f"schedule:{dampers},11" if dampers else DEFAULT_DAMPERS
        return _named(SpinPlan(int(k), float(cap), schedule, float(until) if lt else None,
                               float(fallback) if bar else None,
                               float(couple) if comma else None), spec)
    except ValueError as exc:
        raise ValueError(f"policy {spec!r}: plan:K[<U[,C]]@R[|F][/L@B] needs K "
                         "redistributions (0-10), optionally U the true static unbalance "
                         "(kg m) and C its couple (kg m) below which to stop redistributing, "
                         "R a set-point of the drive (93, 200, 300, ..., 1400 rpm), "
                         "optionally F the set-point to go to instead if the truth is still "
                         "above them, and, optionally, the dampers' stiff level L below B "
                         f"rpm (the softest above) ({exc})") from None


def _named(policy: Any, name: str) -> Policy:
    policy.name = name
    return policy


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
    if spec == "full" or kind in ("cap", "plan", "firmware"):
        return _spin_baseline(spec, kind, arg)
    if kind == "ppo":
        path = Path(arg)
        if not arg or not (path.exists() or path.with_suffix(".zip").exists()):
            raise ValueError(f"policy {spec!r}: model file {arg!r} does not exist")
        from washenv_agents.ppo import load_ppo_policy  # torch only when a PPO policy is asked for

        return load_ppo_policy(path, trust_model=trust_model, name=spec)
    if kind == "rllib":
        from washenv_agents.rllib.inference import load_rllib_policy

        return load_rllib_policy(Path(arg), trust_model=trust_model, name=spec)
    raise ValueError(f"policy {spec!r}: unknown; allowed: {list(SPECS)}")
