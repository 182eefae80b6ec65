"""The env arguments every env-running command shares: ``--env-config``, ``--env K=V``
and the explicit flags, and how they become gym.make keyword arguments."""

from __future__ import annotations

import argparse
from collections.abc import Sequence


def _yaml_numbers(value: object) -> object:
    """YAML 1.1 reads ``1e7`` as a string; a number is meant."""
    import re

    if isinstance(value, str) and re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+",
                                               value.strip()):
        return float(value)
    if isinstance(value, list):
        return [_yaml_numbers(v) for v in value]
    if isinstance(value, dict):
        return {k: _yaml_numbers(v) for k, v in value.items()}
    return value


def parse_env_pairs(pairs: Sequence[str]) -> dict:
    """``--env KEY=VALUE`` pairs as env kwargs; each VALUE is YAML (``history=3``,
    ``window_rms=true``, ``terminate_on=[walked]``). A dotted key nests
    (``profile.ramp.duration=3``), except below ``overrides``, which takes dotted plant
    parameter names itself (``overrides.cabinet.foot_mu=0.4``)."""
    from washenv.params import load_yaml_text

    out: dict = {}
    for pair in pairs:
        key, sep, text = pair.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ValueError(f"--env {pair!r}: expected KEY=VALUE (e.g. --env history=3)")
        # the project's one YAML parser: a duplicate key in a flow mapping is refused too
        value = _yaml_numbers(load_yaml_text(text, f"--env {pair!r}: VALUE"))
        head, _, rest = key.partition(".")
        parts = [head, rest] if head == "overrides" and rest else key.split(".")
        node = out
        for part in parts[:-1]:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ValueError(f"--env {pair!r}: {part!r} was already given a value")
            node = child
        node[parts[-1]] = value
    return out


def env_kwargs(args: argparse.Namespace) -> dict:
    """The run's env arguments on the command line: ``--env-config``'s file, then
    ``--env`` pairs, then the explicit flags (each later one wins). Evaluation has one
    protocol: the whole profile (the env's default); walking, lift-off and strikes are
    measured, never ended on."""
    kw: dict = {}
    if getattr(args, "env_config", None):
        from washenv.envs.spin_cycle_v0 import load_env_config

        kw.update(load_env_config(args.env_config))
    kw.update(parse_env_pairs(getattr(args, "env", None) or ()))
    if args.preset is not None:
        kw["preset"] = args.preset
    if args.profile_duration is not None:
        kw["profile"] = {"ramp": {"duration": args.profile_duration}}
    return kw


def policy_env_bindings(args: argparse.Namespace) -> dict[str, str]:
    """``--policy-env SPEC NAME|PATH`` pairs: spec -> env file; ValueError on a spec
    bound twice."""
    out: dict[str, str] = {}
    for spec, env in getattr(args, "policy_env", None) or ():
        if spec in out:
            raise ValueError(f"--policy-env {spec}: bound twice ({out[spec]}, {env})")
        out[spec] = env
    return out


def add_env_args(p: argparse.ArgumentParser) -> None:
    from washenv.envs.spin_cycle.cycle_config import SpinCycleConfig

    ramp = SpinCycleConfig().profile
    p.add_argument("--env-config", default=None, metavar="NAME|PATH",
                   help="a file of the run's env keyword arguments, the same for every "
                        "policy (the machine, profile and score; a policy's timing is its "
                        "own: --policy-env): a name in configs/env/ or a YAML path")
    p.add_argument("--env", action="append", default=None, metavar="KEY=VALUE",
                   help="repeatable: one env keyword argument of the run, VALUE parsed as "
                        "YAML, over --env-config (e.g. --env overrides.cabinet.foot_mu=0.4, "
                        "--env profile.ramp.end_rpm=1000)")
    p.add_argument("--policy-env", nargs=2, action="append", default=None,
                   metavar=("SPEC", "NAME|PATH"),
                   help="repeatable: bind an env file (configs/env/ name or YAML path: "
                        "control_period, imu_period, history, raw_imu, window_rms, per_side) "
                        "to one policy. Without it a baseline runs in the canonical env (the "
                        "paper's timing), a ppo:DIR in its model.json's, a .zip in its "
                        "sidecar's (NAME/args.yml)")
    p.add_argument("--preset", default=None,
                   help=f"plant preset (default: {SpinCycleConfig.preset})")
    p.add_argument("--profile-duration", type=float, default=None,
                   help=f"length of the {ramp.rpm_at(0.0):g} -> {ramp.rpm_at(ramp.duration):g} "
                        f"rpm ramp (s); default {ramp.duration:g}")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--trust-model", action="store_true",
                   help="allow loading pickled SB3 model files (ppo:FILE.zip and its sidecar's "
                        "vecnormalize.pkl; they can run code)")
