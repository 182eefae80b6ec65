"""The plan of an evaluation: its configuration, and the jobs (policy, load, seed, env)
it runs.

Episode i of the load set gets seed ``seed + i`` and load ``loads[i]`` (``load_names``
keeps only the named loads, each with its own seed), and every policy runs exactly that
list, so policies differ only in their actions.

**Every policy runs in its own env.** The evaluation's env arguments are its *protocol*
(machine, profile, score): the same for every policy. What a policy observes and when it
acts (:data:`POLICY_ENV_KEYS`) belongs to the policy, never to the run:

- a baseline runs in the canonical env (the env's defaults: the paper's timing);
- a ``ppo:DIR`` export runs in the env its model.json records, a ``ppo:FILE.zip`` in
  the env of its rl-zoo3 style sidecar (``FILE/args.yml``), both read by the policy
  itself (its ``env`` attribute, :mod:`washenv.policy`);
- ``EvalConfig.policy_env`` binds an env file (``configs/env/`` name or YAML path) to one
  policy explicitly, for a baseline in another timing or a bare .zip.

The run's protocol may not hold a policy key: ``--env-config rl`` once changed the
baselines' timing too, and the report stated one env for all. Planning builds every
policy, checks every env and every model's input size before any episode runs
(:func:`make_plan`), and the report prints each policy's env and where it came from.
"""

from __future__ import annotations

import difflib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from washenv import ENV_ID as SPIN_CYCLE_ID
from washenv import SPIN_CONTROL_ID
from washenv.baseline_files import tuned_choices

BACKENDS = ("process", "ray")
ENV_IDS = (SPIN_CYCLE_ID, SPIN_CONTROL_ID)

#: Env arguments that fix what a policy observes and when it acts: the policy's, never the
#: run's (see the module docstring). Every other env argument (machine, profile, score) is
#: the evaluation's protocol, the same for every policy; a model's training-only
#: arguments (load, reward, terminate_on, ...) are never used: the harness sets the load
#: per episode and runs the whole profile.
POLICY_ENV_KEYS = ("control_period", "imu_period", "history", "raw_imu", "window_rms",
                   "per_side")
#: Where a policy's env came from (the report prints it): SpinCycle's defaults, and each
#: task's (:func:`canonical_source`).
CANONICAL = "canonical (the env's defaults: the paper's timing)"
CANONICAL_SPIN_CONTROL = ("canonical (the env's defaults: SpinControl-v1's 0.3 s control "
                          "and sensor period)")


def canonical_source(env_id: str) -> str:
    return CANONICAL_SPIN_CONTROL if env_id == SPIN_CONTROL_ID else CANONICAL


@dataclass(frozen=True)
class Job:
    policy: str
    load: dict[str, Any]  # LoadSpec.to_dict()
    seed: int
    record_trace: bool = False
    env: Mapping[str, Any] = field(default_factory=dict)  # gym.make's keyword arguments
    env_id: str = SPIN_CYCLE_ID
    trust_model: bool = False  # the policy may unpickle code (an SB3 .zip)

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
    max_retries: int = 2  # reruns of an episode whose worker process died
    #: policy spec -> an env file (configs/env/ name or YAML path) bound to that policy
    policy_env: Mapping[str, str] = field(default_factory=dict)
    #: the task's env id; None: from the load set (a wet set is SpinControl's)
    env_id: str | None = None
    #: the oracle's grid among the policies (washenv.evaluation.run.oracle): the summary
    #: derives the oracle from their episodes
    oracle_grid: tuple[str, ...] = ()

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
        for spec in self.policy_env:
            if spec not in self.policies:
                raise ValueError(f"--policy-env {spec!r}: not one of the policies evaluated "
                                 f"({', '.join(self.policies)})")


def expand_env_config(kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """Env kwargs with a ``config`` file (``configs/env/NAME.yaml`` or a path) expanded into
    its arguments; the explicit ones win, as in the env itself."""
    out = dict(kwargs)
    name = out.pop("config", None)
    if name is None:
        return out
    from washenv.envs.spin_cycle_v0 import load_env_config

    return {**load_env_config(str(name)), **out}


ENV_FLAGS_HINT = "--policy-env SPEC NAME|PATH (configs/env/: paper, rl, or a YAML path)"


def protocol_env(env_kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """The run's env arguments, config expanded; ValueError if they set a policy key."""
    env = expand_env_config(env_kwargs)
    own = [k for k in POLICY_ENV_KEYS if k in env]
    if own:
        raise ValueError(
            f"the evaluation's env sets {', '.join(own)}: what a policy observes and when "
            "it acts belongs to the policy, not to the run (baselines run in the canonical "
            "env, a ppo:DIR in its model.json's, a .zip in its sidecar's); bind an env to "
            "one policy with --policy-env SPEC NAME|PATH (e.g. --policy-env rule rl). The "
            "run's --env / --env-config may set the machine, profile and score only")
    return env


def timing_of(env: Mapping[str, Any] | None, source: str) -> dict[str, Any]:
    """The policy keys of an env (config expanded); ValueError naming ``source`` when it
    is not a mapping."""
    if env is None:
        return {}
    if not isinstance(env, Mapping):
        raise ValueError(f"{source}: the env must be a mapping of env arguments")
    full = expand_env_config(env)
    return {k: v for k, v in full.items() if k in POLICY_ENV_KEYS}


def bound_env(spec: str, name_or_path: str) -> dict[str, Any]:
    """The env file bound to ``spec`` (``--policy-env``): policy keys only."""
    from washenv.envs.spin_cycle_v0 import env_config_path, load_env_config

    path = env_config_path(name_or_path)
    env = load_env_config(name_or_path)
    other = sorted(set(env) - set(POLICY_ENV_KEYS) - {"config"})
    if other:
        raise ValueError(f"--policy-env {spec} {name_or_path}: {path} sets {other}: only "
                         f"{list(POLICY_ENV_KEYS)} may be bound to one policy (the machine, "
                         "profile and score are the evaluation's, the same for every policy)")
    return timing_of(env, str(path))


def policy_env(spec: str, policy: Any, env_kwargs: Mapping[str, Any],
               bound: str | None = None,
               env_id: str = SPIN_CYCLE_ID) -> tuple[dict[str, Any], str]:
    """The env kwargs policy ``spec`` runs in, and where its policy keys came from: the
    run's protocol (:func:`protocol_env`) plus the env file ``bound`` to it, else the
    env the policy records (its ``env`` attribute: a model.json's, a sidecar's), else
    nothing (the canonical env)."""
    env = protocol_env(env_kwargs)
    # How a .zip's observations are normalised (its sidecar's VecNormalize, or none).
    note = getattr(policy, "normalization", None)
    if bound is not None:
        source = f"--policy-env {bound}" + (f"; {note}" if note else "")
        return {**env, **bound_env(spec, bound)}, source
    recorded = getattr(policy, "env", None)
    if recorded is None and getattr(policy, "requires_env", False):
        raise ValueError(
            f"policy {spec!r} records no env ({getattr(policy, 'env_source', '')} not "
            "found): declare the env it was trained in with an rl-zoo3 style sidecar "
            "beside the archive, NAME/args.yml (env: a washenv id, env_kwargs: a mapping) "
            "and NAME/vecnormalize.pkl if it was trained with VecNormalize, or bind one "
            f"with {ENV_FLAGS_HINT}")
    if recorded is None:
        return env, canonical_source(env_id)
    source = str(getattr(policy, "env_source", None) or "the policy's record")
    timing = timing_of(recorded, f"policy {spec!r}: {source}")
    return {**env, **timing}, source + (f"; {note}" if note else "")


def observation_size(env_kwargs: Mapping[str, Any], env_id: str = SPIN_CYCLE_ID) -> int:
    """The observation length of an env made with ``env_kwargs`` (builds one, briefly)."""
    import gymnasium as gym

    import washenv  # noqa: F401  (registers the env id)

    env = gym.make(env_id, **{"max_episode_steps": -1, **env_kwargs})
    try:
        shape = env.observation_space.shape
        assert shape is not None
        return int(shape[0])
    finally:
        env.close()


def check_envs(policies: Mapping[str, Any], envs: Mapping[str, Mapping[str, Any]],
               sources: Mapping[str, str], env_id: str = SPIN_CYCLE_ID) -> None:
    """Refuse, before any episode runs, an env argument the env does not take (a
    one-line error naming it and the allowed ones), and a policy whose input size differs
    from its env's observation size (a model trained with another history, window_rms or
    raw_imu)."""
    sizes: dict[str, int] = {}
    for spec, policy in policies.items():
        env = envs[spec]
        key = json.dumps(env, sort_keys=True, default=str)
        if key not in sizes:
            sizes[key] = observation_size(env, env_id)
        dim = getattr(policy, "obs_dim", None)
        if dim is not None and sizes[key] != dim:
            shown = ", ".join(f"{k}={v}" for k, v in sorted(env.items())
                              if k in POLICY_ENV_KEYS) or "the env's defaults"
            raise ValueError(f"policy {spec!r} expects observations of size {dim}, but its "
                             f"env ({shown}; from {sources[spec]}) gives size {sizes[key]}; "
                             f"give the env it was trained in with {ENV_FLAGS_HINT}")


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
            close = difflib.get_close_matches(name, known, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ValueError(f"--load {name!r}: no such load in load set {set_name!r}"
                             f"{hint}; known: {', '.join(known)}")
    return [(i, spec) for i, spec in indexed if spec.name in names]


@dataclass(frozen=True)
class Plan:
    """An evaluation's jobs, and each policy's env and where it came from."""

    jobs: list[Job]
    envs: dict[str, dict[str, Any]]
    sources: dict[str, str]
    env_id: str = SPIN_CYCLE_ID


def make_plan(config: EvalConfig) -> Plan:
    """Build every policy and check every env before any episode runs."""
    from washenv.loads import load_set
    from washenv.policy import make_policy

    made = {spec: make_policy(spec, trust_model=config.trust_model)
            for spec in config.policies}
    ls = load_set(config.loads)
    env_id = task_env_id(config, ls.env_id)
    envs: dict[str, dict[str, Any]] = {}
    sources: dict[str, str] = {}
    for spec in config.policies:
        envs[spec], sources[spec] = policy_env(spec, made[spec], config.env_kwargs,
                                               config.policy_env.get(spec), env_id)
    loads = select_loads(ls.evaluation_loads(config.episodes, config.seed),
                         tuple(config.load_names), ls.name)
    check_envs(made, envs, sources, env_id)
    jobs = []
    traced: dict[str, int] = {}  # each load's episodes with a trace so far
    for i, spec in loads:
        record = traced.get(spec.name, 0) < config.trace_seeds
        traced[spec.name] = traced.get(spec.name, 0) + record
        for policy in config.policies:
            jobs.append(Job(policy, spec.to_dict(), config.seed + i, record, envs[policy],
                            env_id, config.trust_model))
    return Plan(jobs, envs, sources, env_id)


def task_env_id(config: EvalConfig, from_loads: str) -> str:
    """The env id of an evaluation: ``config.env_id``, else the load set's
    (``from_loads``: what its file declares); ValueError when the two disagree."""
    env_id = config.env_id or from_loads
    if env_id not in ENV_IDS:
        raise ValueError(f"env_id = {env_id!r}: must be one of {list(ENV_IDS)}")
    if env_id != from_loads:
        wet = "wet " if from_loads == SPIN_CONTROL_ID else ""
        raise ValueError(f"load set {config.loads!r} holds {wet}loads of {from_loads}, "
                         f"not of {env_id}")
    return env_id


def plan_jobs(config: EvalConfig) -> list[Job]:
    return make_plan(config).jobs


def config_dict(config: EvalConfig, plan: Plan) -> dict[str, Any]:
    """config.json (and summary.json's ``config``): what the run was asked to do, and
    every policy's env (``policy_env``: its env arguments and where they came from)."""
    out = {"policies": list(config.policies), "loads": config.loads,
           "episodes": config.episodes, "seed": config.seed,
           "env": protocol_env(config.env_kwargs),
           "workers": config.workers, "backend": config.backend}
    if config.load_names:
        out["load_names"] = list(config.load_names)
    out["policy_env"] = {p: {"env": plan.envs[p], "source": plan.sources[p]}
                         for p in config.policies}
    if plan.env_id != SPIN_CYCLE_ID:  # SpinCycle's config.json stays as it was
        out["env_id"] = plan.env_id
    if config.oracle_grid:
        out["oracle_grid"] = list(config.oracle_grid)
    tuned = tuned_choices(config.policies)
    if tuned:  # what each tuned alias read: a rewritten file must not mix into a resume
        out["tuned"] = tuned
    return out
