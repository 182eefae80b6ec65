"""What SpinCycle is made with: ``SpinCycleConfig``, the one source of the env's defaults,
the files of defaults in ``configs/env/``, the keyword arguments checked and resolved into
an :class:`EnvSetup`, where its loads come from, and its action space.

Light on purpose (no PyBullet, no numba): the command line reads the defaults from here.

The allowed names and their defaults come from ``SpinCycleConfig``'s fields plus the run
arguments (``step_loop``, ``render_mode``: ``washenv.envs.core.env_arguments``, which
splits them off for both tasks). Every error starts with the argument's name
(``history = 2.5: ...``), so that a bad value from an env config file is reported with the
file's path.

Loads come from one fixed load, or a load set drawn at each reset
(``washenv.envs.core.env_arguments.draw_load``; ``reset(options={"load": spec})`` fixes the
next load instead).

The action space: one damper level for both sides, or one per side (Table 1's levels,
0 = stiffest; ``envs.core.base.integer_action`` checks an action).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path
from typing import Any

from gymnasium import spaces

from washenv.envs.core.env_arguments import RUN_ARGUMENTS, check_history, split_arguments
from washenv.loads import LoadSet, LoadSpec, load_set
from washenv.params import CONFIG_DIR, N_LEVELS, MachineParams, config_file, read_yaml_mapping
from washenv.rewards import resolve_weights
from washenv.score import DEFAULT_SCORE, HeadlineScore
from washenv.spin_profiles import SpinProfile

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


#: Every keyword SpinCycleEnv takes, ``config`` (a file of defaults) first.
ARGUMENTS = ("config", *CONFIG_FIELDS, *RUN_ARGUMENTS)
# (name, upper bound): numbers in (0, bound].
_BOUNDED = (("max_walk", 10.0), ("max_lift_off", 3600.0), ("max_tilt_deg", 90.0))
_FLAGS = ("window_rms", "raw_imu", "per_side")


@dataclass(frozen=True)
class EnvSetup:
    """What an env is built from: its config and what the config resolved to."""

    config: SpinCycleConfig
    params: MachineParams
    score: HeadlineScore | None
    load_source: LoadSource
    step_loop: str
    render_mode: str | None


def from_arguments(config: str | None, kwargs: Mapping[str, Any],
                   render_modes: Sequence[str]) -> EnvSetup:
    """``kwargs`` over the file of defaults ``config`` (if any), resolved; an error in a
    value that came from the file names the file."""
    if config is None:
        return resolve(kwargs, render_modes)
    path = env_config_path(config)
    from_file = read_yaml_mapping(path, "env arguments")
    try:
        return resolve({**from_file, **kwargs}, render_modes)
    except (ValueError, TypeError) as exc:
        # A bad value that came from the file (``history: 2.5``): name the file.
        name = str(exc).split(" ", 1)[0].split(".", 1)[0].split("[", 1)[0]
        if name in set(from_file) - set(kwargs):
            raise ValueError(f"{path}: {exc}") from None
        raise


def resolve(kwargs: Mapping[str, Any], render_modes: Sequence[str]) -> EnvSetup:
    """Check every argument (defaults: SpinCycleConfig's) and resolve them, in a fixed
    order, so that the first bad one is the one reported."""
    given, run = split_arguments(kwargs, CONFIG_FIELDS, render_modes, listed=ARGUMENTS)
    a = {**default_arguments(), **given}
    control_period, imu_period, history = a["control_period"], a["imu_period"], a["history"]
    all_overrides = dict(a["overrides"] or {})
    all_overrides["imu.sample_period"] = imu_period
    if a["per_side"]:
        all_overrides["actuator.per_side"] = True
    params = MachineParams.from_preset(a["preset"], all_overrides)
    dt = params.sim.dt
    steps = control_period / dt
    if not (control_period >= imu_period and abs(steps - round(steps)) < 1e-6):
        raise ValueError(f"control_period = {control_period!r}: must be a whole number of "
                         f"physics steps (sim.dt = {dt}) and at least imu_period = "
                         f"{imu_period}")
    check_history(history)
    for name, hi in _BOUNDED:
        v = a[name]
        if isinstance(v, bool) or not isinstance(v, int | float) or not 0 < v <= hi:
            raise ValueError(f"{name} = {v!r}: must be a number in (0, {hi}]")
    terminate_on = a["terminate_on"]
    if isinstance(terminate_on, str) or not isinstance(terminate_on, list | tuple) or \
            any(t not in TERMINATIONS for t in terminate_on):
        raise ValueError(f"terminate_on = {terminate_on!r}: must be a list of names from "
                         f"{list(TERMINATIONS)} (empty: run the whole profile)")
    for name in _FLAGS:
        if not isinstance(a[name], bool):
            raise ValueError(f"{name} = {a[name]!r}: must be true or false")
    score = None if a["score"] is None else HeadlineScore.load(a["score"])
    # Imported here: the rest of this module stays free of PyBullet and numba.
    from washenv.plant.plant import resolve_step_loop

    step_loop = resolve_step_loop(run.step_loop)
    profile = SpinProfile.from_spec(a["profile"])
    load = a["load"]
    load_source = resolve_load_source(load)
    config = SpinCycleConfig(
        preset=a["preset"],
        load=load if isinstance(load, LoadSpec | str) else LoadSpec.from_dict(load),
        profile=profile, control_period=control_period, imu_period=imu_period,
        reward=resolve_weights(a["reward"]), per_side=a["per_side"], history=history,
        raw_imu=a["raw_imu"], max_walk=float(a["max_walk"]),
        max_lift_off=float(a["max_lift_off"]), overrides=all_overrides,
        terminate_on=tuple(dict.fromkeys(terminate_on)),
        max_tilt_deg=float(a["max_tilt_deg"]), window_rms=a["window_rms"],
        score=None if score is None else score.name)
    if "headline" in config.reward and score is None:
        raise ValueError("reward 'headline' needs a score; score = None was given")
    return EnvSetup(config, params, score, load_source, step_loop, run.render_mode)


LoadSource = LoadSpec | LoadSet


def resolve_load_source(load: Any) -> LoadSource:
    """The ``load`` argument: a LoadSpec, a mapping, "default" or a load set's name."""
    if isinstance(load, LoadSpec):
        return load
    if isinstance(load, Mapping):
        return LoadSpec.from_dict(load)
    if isinstance(load, str):
        if load == "default":
            return LoadSpec()
        return load_set(load)
    raise ValueError(f"load = {load!r}: must be a LoadSpec, a mapping, 'default' or the "
                     "name of a load set in configs/loads/")


def action_space(per_side: bool) -> spaces.Space:
    return spaces.MultiDiscrete([N_LEVELS, N_LEVELS]) if per_side else spaces.Discrete(N_LEVELS)
