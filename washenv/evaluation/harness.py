"""The evaluation harness: every policy on the same loads and seeds, the same metrics.

A run is a list of jobs (policy, load, seed, env). Episode i of the load set gets seed
``seed + i`` and load ``loads[i]`` (``load_names`` keeps only the named loads, each with
its own seed), and every policy runs exactly that list, so policies differ only in their
actions. Each job carries the env arguments its policy runs in: the evaluation's, except
that a ``ppo:DIR`` export takes the arguments that define what it observes and when it
acts (:data:`POLICY_ENV_KEYS`) from its model.json, so models trained in other timings
are evaluated as they were trained (:func:`policy_env`). Episodes run in worker
processes; each finished episode is written at once (atomically: a temp file then
``os.replace``), so an interrupted run keeps what it finished and ``resume`` skips it.
Unstable episodes are recorded as unstable with empty metrics: the statistics exclude
them and say how many there were.
"""

from __future__ import annotations

import csv
import io
import json
import os
import shutil
import time
from collections.abc import Callable, Iterable, Iterator, Mapping
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path
from typing import Any

import numpy as np

from washenv import metrics
from washenv.io import atomic_write_npz, atomic_write_text

#: The simulator's ground truth over the whole episode (GroundTruth.summary()).
GROUND_TRUTH_COLUMNS = (
    "floor_force_rms_n", "floor_force_v_rms_n", "floor_force_h_rms_n",
    "floor_force_v_peak_n", "floor_force_h_peak_n", "imu_acc_rms_ms2", "imu_rate_rms_dps",
    "max_excursion_mm", "rms_excursion_mm", "max_penetration_mm", "strikes",
    "strike_peak_force_n", "strike_impulse_ns", "slip_mm", "drift_mm", "yaw_deg",
    "lift_off_s", "max_tilt_deg")
EPISODE_COLUMNS = (
    "policy", "load", "seed", "headline", "J_omega_paper_rpm", "J_omega_measured_rpm",
    *(f"J_v_{s}" for s in metrics.SIGNALS), *GROUND_TRUTH_COLUMNS,
    "unstable", "termination", "steps", "wall_s")
METRIC_COLUMNS = EPISODE_COLUMNS[3:-4]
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

    def __post_init__(self) -> None:
        if not self.policies:
            raise ValueError("policies: give at least one --policy")
        if self.backend not in BACKENDS:
            raise ValueError(f"backend = {self.backend!r}: allowed {', '.join(BACKENDS)}")
        if self.episodes is not None and not 1 <= self.episodes <= 100000:
            raise ValueError(f"episodes = {self.episodes}: must be in [1, 100000]")
        if not 1 <= self.workers <= 256:
            raise ValueError(f"workers = {self.workers}: must be in [1, 256]")


def slug(policy: str) -> str:
    return policy.replace(":", "_").replace("/", "_").replace("=", "-")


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
    from agents.registry import make_policy
    from washenv.loads import load_set

    # Fail fast, in the parent, on a bad policy spec or a model that does not fit its env.
    made = {spec: make_policy(spec, trust_model=config.trust_model)
            for spec in config.policies}
    envs = {spec: policy_env(spec, config.env_kwargs, model_env=config.model_env)
            for spec in config.policies}
    ls = load_set(config.loads)
    n = config.episodes if config.episodes is not None else (
        len(ls) if ls.kind == "fixed" else 10)
    loads = select_loads(ls.loads_for(n, config.seed), tuple(config.load_names), ls.name)
    check_observation_sizes(config, made, envs)
    jobs = []
    seen_first: set[str] = set()
    for i, spec in loads:
        record = spec.name not in seen_first
        seen_first.add(spec.name)
        for policy in config.policies:
            jobs.append(Job(policy, spec.to_dict(), config.seed + i, record, envs[policy]))
    return jobs


def run_episode(job: Job, env_kwargs: Mapping[str, Any], trust_model: bool = False
                ) -> tuple[dict[str, Any], dict[str, np.ndarray] | None]:
    """Run one episode and return its CSV row (and its trace, if asked for)."""
    import gymnasium as gym

    from agents.base import PolicyContext
    from agents.registry import make_policy
    from washenv.loads import LoadSpec

    t0 = time.perf_counter()
    policy = make_policy(job.policy, trust_model=trust_model)
    # No TimeLimit: the env ends every episode at its profile's end itself, and other
    # profiles or control periods than the registered default have other lengths.
    env = gym.make("washenv/SpinCycle-v0", **{"max_episode_steps": -1,
                                              **(job.env if job.env is not None
                                                 else env_kwargs)})
    load = LoadSpec.from_dict(job.load)
    obs, info = env.reset(seed=job.seed, options={"load": load})
    policy.reset(job.seed, PolicyContext.from_env(env))
    trace: dict[str, list] = {k: [] for k in ("t", "level", "drum_rpm", "theta_deg",
                                               "alpha_dps2", "omega_walk_paper_rpm",
                                               "omega_walk_measured_rpm", "slip_mm")}
    steps = 0
    while True:
        obs, _, term, trunc, info = env.step(policy.act(obs, info))
        steps += 1
        if job.record_trace and not info.get("unstable"):
            for k in trace:
                trace[k].append(info[k])
        if term or trunc:
            break
    env.close()
    ep = info["episode_summary"]
    row: dict[str, Any] = {"policy": job.policy, "load": load.name, "seed": job.seed}
    for col in METRIC_COLUMNS:  # no headline in an env built with score=None
        row[col] = "" if ep["unstable"] else ep.get(col, float("nan"))
    row.update(unstable=bool(ep["unstable"]), termination=";".join(info.get("termination", [])),
               steps=steps, wall_s=round(time.perf_counter() - t0, 3))
    if ep["unstable"]:
        row["termination"] = "unstable"
    # Not a column of episodes.csv: how and when the episode ended, for the console.
    row["detail"] = {"unstable_reason": str(info.get("unstable_reason") or ""),
                     "t_end_s": float(info.get("t", float("nan"))),
                     "profile_s": float(getattr(getattr(env.unwrapped, "profile", None),
                                                "duration", float("nan")))}
    out = None
    if job.record_trace:
        out = {k: np.asarray(v, dtype=float) for k, v in trace.items()}
        out["policy"] = np.asarray(job.policy)
        out["load"] = np.asarray(load.name)
    return row, out


# ---------------------------------------------------------------- files
def rows_to_csv(rows: Iterable[Mapping[str, Any]],
                columns: Iterable[str] = EPISODE_COLUMNS) -> str:
    columns = list(columns)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: r[k] for k in columns})
    return buf.getvalue()


def read_episodes(path: Path) -> list[dict[str, Any]]:
    if not path.is_file():
        return []
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        if tuple(reader.fieldnames or ()) != EPISODE_COLUMNS:
            raise ValueError(f"{path}: not an episodes.csv of this harness (columns differ)")
        rows = []
        for r in reader:
            r = dict(r)
            r["seed"] = int(r["seed"])
            r["unstable"] = r["unstable"] == "True"
            for c in METRIC_COLUMNS:
                r[c] = float(r[c]) if r[c] != "" else float("nan")
            rows.append(r)
        return rows


def prepare_out_dir(out: Path, *, overwrite: bool, resume: bool) -> None:
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out}: exists and is not a directory")
    if out.exists() and any(out.iterdir()) and not (overwrite or resume):
        raise ValueError(f"--out {out}: directory exists and is not empty; pass --overwrite to "
                         "replace it or --resume to continue an interrupted run")
    if overwrite and out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True, exist_ok=True)


def evaluate(config: EvalConfig, out: Path, *, overwrite: bool = False, resume: bool = False,
             progress: Callable[[int, int], Any] | None = None) -> list[dict[str, Any]]:
    """Run every job not yet in ``out/episodes.csv``; write summary, report, figures."""
    from washenv.evaluation.summary import write_summary

    out = Path(out)
    jobs = plan_jobs(config)  # validates policies and loads before touching the disk
    prepare_out_dir(out, overwrite=overwrite, resume=resume)
    csv_path = out / "episodes.csv"
    rows = read_episodes(csv_path) if resume else []
    done = {(r["policy"], r["load"], r["seed"]) for r in rows}
    todo = [j for j in jobs if j.key not in done]
    env_kwargs = dict(config.env_kwargs)
    atomic_write_text(out / "config.json", json.dumps(_config_dict(config), indent=2))

    order = {j.key: i for i, j in enumerate(jobs)}

    def finish(job: Job, row: dict[str, Any], trace: dict[str, np.ndarray] | None) -> None:
        if trace is not None:
            atomic_write_npz(out / "traces" / f"{slug(job.policy)}__{row['load']}__{job.seed}.npz",
                             trace)
        rows.append(row)
        rows.sort(key=lambda r: order.get((r["policy"], r["load"], r["seed"]), len(order)))
        atomic_write_text(csv_path, rows_to_csv(rows))
        if progress is not None:
            progress(len(rows), len(jobs))

    for job, (row, trace) in run_jobs(todo, env_kwargs, config):
        finish(job, row, trace)
    write_summary(out, rows, _config_dict(config))
    return rows


Result = tuple[dict[str, Any], dict[str, np.ndarray] | None]


def run_jobs(jobs: list[Job], env_kwargs: Mapping[str, Any], config: EvalConfig
             ) -> Iterator[tuple[Job, Result]]:
    """Run the jobs on the configured backend, yielding each as it finishes.

    Results do not depend on the backend: a job's seed fixes its episode whichever
    process or machine runs it.
    """
    if config.backend == "ray":
        yield from _run_on_ray(jobs, env_kwargs, config)
    elif config.workers == 1:
        for job in jobs:
            yield job, run_episode(job, env_kwargs, config.trust_model)
    else:
        with ProcessPoolExecutor(config.workers, mp_context=get_context("spawn")) as pool:
            futures = {pool.submit(run_episode, job, env_kwargs, config.trust_model): job
                       for job in jobs}
            try:
                for fut in as_completed(futures):
                    yield futures[fut], fut.result()
            except BaseException:
                for f in futures:
                    f.cancel()
                raise


def connect_ray(address: str | None, num_cpus: int | None = None) -> Any:
    """The ``ray`` module, connected: an existing connection, ``address``, $RAY_ADDRESS, or
    a new local instance with ``num_cpus`` CPUs."""
    try:
        import ray
    except ImportError as exc:
        raise ValueError("backend 'ray' needs Ray: pip install -c constraints.txt "
                         "'washenv[ray]'") from exc
    if not ray.is_initialized():
        address = address or os.environ.get("RAY_ADDRESS") or None
        if address is None:
            ray.init(num_cpus=num_cpus, include_dashboard=False, log_to_driver=False)
        else:
            ray.init(address=address, log_to_driver=False)
    return ray


def _run_on_ray(jobs: list[Job], env_kwargs: Mapping[str, Any], config: EvalConfig
                ) -> Iterator[tuple[Job, Result]]:
    ray = connect_ray(config.ray_address, config.workers)
    remote = ray.remote(num_cpus=1, max_retries=0)(run_episode)
    pending = {remote.remote(job, dict(env_kwargs), config.trust_model): job for job in jobs}
    try:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                yield pending.pop(ref), ray.get(ref)
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise


def _config_dict(config: EvalConfig) -> dict[str, Any]:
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
