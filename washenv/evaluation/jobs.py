"""The plan of an evaluation: its configuration, and the jobs (policy, load, seed, env)
it runs.

Episode i of the load set gets seed ``seed + i`` and load ``loads[i]`` (``load_names``
keeps only the named loads, each with its own seed), and every policy runs exactly that
list, so policies differ only in their actions. Each job carries the env arguments its
policy runs in: the evaluation's, except that a ``ppo:DIR`` export takes the arguments
that define what it observes and when it acts (:data:`POLICY_ENV_KEYS`) from its
model.json, so models trained in other timings are evaluated as they were trained
(:func:`policy_env`). Planning builds every policy and checks every model's input size
before any episode runs (:func:`plan_jobs`).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

BACKENDS = ("process", "ray")

#: Env arguments that fix what a policy observes and when it acts. A ``ppo:DIR`` export
#: takes these from the env recorded in its model.json (``EvalConfig.model_env``); every
#: other env argument (machine, profile, score) is the evaluation's protocol, the same
#: for every policy. Its training-only arguments (load, reward, terminate_on, ...) are
#: never used: the harness sets the load per episode and runs the whole profile.
POLICY_ENV_KEYS = ("control_period", "imu_period", "history", "raw_imu", "window_rms",
                   "per_side")


@dataclass(frozen=True)
class Job:
    policy: str
    load: dict[str, Any]  # LoadSpec.to_dict()
    seed: int
    record_trace: bool = False
    env: Mapping[str, Any] | None = None  # this job's env kwargs (None: the run's)

    @property
    def key(self) -> tuple[str, str, int]:
        return (self.policy, self.load["name"], self.seed)


@dataclass(frozen=True)
class EvalConfig:
    policies: tuple[str, ...]
    loads: str = "test"
    episodes: int | None = None  # None: one episode per load of a fixed set
    seed: int = 0
    env_kwargs: Mapping[str, Any] = field(default_factory=dict)
    workers: int = 1
    trace_seeds: int = 1  # record traces for the first N episodes' seeds of each load
    trust_model: bool = False
    backend: str = "process"  # "process" (local worker processes) or "ray"
    ray_address: str | None = None  # None: $RAY_ADDRESS, else a local Ray instance
    load_names: tuple[str, ...] = ()  # run only these loads of the set (empty: all)
    model_env: bool = True  # ppo:DIR exports observe and act as their model.json records
    max_retries: int = 2  # reruns of an episode whose worker process died

    def __post_init__(self) -> None:
        if not self.policies:
            raise ValueError("policies: give at least one --policy")
        if self.backend not in BACKENDS:
            raise ValueError(f"backend = {self.backend!r}: allowed {', '.join(BACKENDS)}")
        if self.episodes is not None and not 1 <= self.episodes <= 100000:
            raise ValueError(f"episodes = {self.episodes}: must be in [1, 100000]")
        if not 1 <= self.workers <= 256:
            raise ValueError(f"workers = {self.workers}: must be in [1, 256]")
        if not 0 <= self.max_retries <= 100:
            raise ValueError(f"max_retries = {self.max_retries}: must be in [0, 100]")


def expand_env_config(kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """Env kwargs with a ``config`` file (``configs/env/NAME.yaml`` or a path) expanded into
    its arguments; the explicit ones win, as in the env itself."""
    out = dict(kwargs)
    name = out.pop("config", None)
    if name is None:
        return out
    from washenv.envs.spin_cycle_v0 import load_env_config

    return {**load_env_config(str(name)), **out}


def recorded_env(spec: str) -> dict[str, Any] | None:
    """The env a ``ppo:DIR`` export was trained in (model.json ``env``), config expanded;
    None for any other policy."""
    if not spec.startswith("ppo:") or not Path(spec[4:]).is_dir():
        return None
    path = Path(spec[4:]) / "model.json"
    try:
        env = json.loads(path.read_text()).get("env") or {}
    except (OSError, ValueError, AttributeError) as exc:
        raise ValueError(f"policy {spec!r}: {path}: not readable ({exc})") from None
    if not isinstance(env, Mapping):
        raise ValueError(f"policy {spec!r}: {path}: 'env' must be a mapping")
    return expand_env_config(env)


def policy_env(spec: str, env_kwargs: Mapping[str, Any], *, model_env: bool = True
               ) -> dict[str, Any]:
    """The env kwargs policy ``spec`` is evaluated in: ``env_kwargs`` (its ``config``
    expanded); for a ``ppo:DIR`` export (with ``model_env``), its :data:`POLICY_ENV_KEYS`
    replaced by those recorded in its model.json."""
    env = expand_env_config(env_kwargs)
    recorded = recorded_env(spec) if model_env else None
    if recorded is None:
        return env
    env = {k: v for k, v in env.items() if k not in POLICY_ENV_KEYS}
    env.update({k: v for k, v in recorded.items() if k in POLICY_ENV_KEYS})
    return env


ENV_FLAGS_HINT = ("--env-config NAME|PATH (configs/env/: paper, rl) and/or --env KEY=VALUE "
                  "(e.g. --env history=3 --env window_rms=true)")


def observation_size(env_kwargs: Mapping[str, Any]) -> int:
    """The observation length of an env made with ``env_kwargs`` (builds one, briefly)."""
    import gymnasium as gym

    import washenv  # noqa: F401  (registers the env id)

    env = gym.make("washenv/SpinCycle-v0", **{"max_episode_steps": -1, **env_kwargs})
    try:
        shape = env.observation_space.shape
        assert shape is not None
        return int(shape[0])
    finally:
        env.close()


def check_observation_sizes(config: EvalConfig, policies: Mapping[str, Any],
                            envs: Mapping[str, Mapping[str, Any]]) -> None:
    """Refuse, before any episode runs, a policy whose input size differs from its env's
    observation size (a model trained with another history, window_rms or raw_imu)."""
    sizes: dict[str, int] = {}
    for spec, policy in policies.items():
        dim = getattr(policy, "obs_dim", None)
        if dim is None:
            continue
        env = envs[spec]
        key = json.dumps(env, sort_keys=True, default=str)
        if key not in sizes:
            sizes[key] = observation_size(env)
        if sizes[key] != dim:
            shown = ", ".join(f"{k}={v}" for k, v in sorted(env.items())
                              if k in POLICY_ENV_KEYS) or "the env's defaults"
            where = ("; its model.json 'env' records the env it was trained in"
                     if recorded_env(spec) is not None and config.model_env else "")
            raise ValueError(f"policy {spec!r} expects observations of size {dim}, but its "
                             f"env ({shown}) gives size {sizes[key]}{where}; give the env "
                             f"it was trained in with {ENV_FLAGS_HINT}")


def select_loads(loads: list[Any], names: tuple[str, ...], set_name: str
                 ) -> list[tuple[int, Any]]:
    """(episode index, load) of the loads named in ``names`` (all when empty); ValueError
    naming an unknown name and listing the known ones."""
    indexed = list(enumerate(loads))
    if not names:
        return indexed
    known = list(dict.fromkeys(spec.name for spec in loads))
    for name in names:
        if name not in known:
            raise ValueError(f"--load {name!r}: no such load in load set {set_name!r}; "
                             f"known: {', '.join(known)}")
    return [(i, spec) for i, spec in indexed if spec.name in names]


def plan_jobs(config: EvalConfig) -> list[Job]:
    from washenv.loads import load_set
    from washenv.policy import make_policy

    # Fail fast, in the parent, on a bad policy spec or a model that does not fit its env.
    made = {spec: make_policy(spec, trust_model=config.trust_model)
            for spec in config.policies}
    envs = {spec: policy_env(spec, config.env_kwargs, model_env=config.model_env)
            for spec in config.policies}
    ls = load_set(config.loads)
    loads = select_loads(ls.evaluation_loads(config.episodes, config.seed),
                         tuple(config.load_names), ls.name)
    check_observation_sizes(config, made, envs)
    jobs = []
    seen_first: set[str] = set()
    for i, spec in loads:
        record = spec.name not in seen_first
        seen_first.add(spec.name)
        for policy in config.policies:
            jobs.append(Job(policy, spec.to_dict(), config.seed + i, record, envs[policy]))
    return jobs


def config_dict(config: EvalConfig) -> dict[str, Any]:
    """config.json (and summary.json's ``config``): what the run was asked to do."""
    base = expand_env_config(config.env_kwargs)
    own = {p: env for p in config.policies
           if (env := policy_env(p, config.env_kwargs, model_env=config.model_env)) != base}
    out = {"policies": list(config.policies), "loads": config.loads,
           "episodes": config.episodes, "seed": config.seed, "env": base,
           "workers": config.workers, "backend": config.backend}
    if config.load_names:
        out["load_names"] = list(config.load_names)
    if own:
        out["policy_env"] = own  # policies that run in an env of their own (model.json)
    return out
