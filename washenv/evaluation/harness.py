"""The evaluation harness: every policy on the same loads and seeds, the same metrics.

A run is a list of jobs (policy, load, seed). Episode i of the load set gets seed
``seed + i`` and load ``loads[i]``, and every policy runs exactly that list, so policies
differ only in their actions. Episodes run in worker processes; each finished episode
is written at once (atomically: a temp file then ``os.replace``), so an interrupted run
keeps what it finished and ``resume`` skips it. Unstable episodes are recorded as
unstable with empty metrics: the statistics exclude them and say how many there were.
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


@dataclass(frozen=True)
class Job:
    policy: str
    load: dict[str, Any]  # LoadSpec.to_dict()
    seed: int
    record_trace: bool = False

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


def plan_jobs(config: EvalConfig) -> list[Job]:
    from agents.registry import make_policy
    from washenv.loads import load_set

    for policy_spec in config.policies:  # fail fast, in the parent, on a bad policy spec
        make_policy(policy_spec, trust_model=config.trust_model)
    ls = load_set(config.loads)
    n = config.episodes if config.episodes is not None else (
        len(ls) if ls.kind == "fixed" else 10)
    loads = ls.loads_for(n, config.seed)
    jobs = []
    seen_first: set[str] = set()
    for i, spec in enumerate(loads):
        record = spec.name not in seen_first
        seen_first.add(spec.name)
        for policy in config.policies:
            jobs.append(Job(policy, spec.to_dict(), config.seed + i, record))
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
    env = gym.make("washenv/SpinCycle-v0", **dict(env_kwargs))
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
    ep = info["episode"]
    row: dict[str, Any] = {"policy": job.policy, "load": load.name, "seed": job.seed}
    for col in METRIC_COLUMNS:  # no headline in an env built with score=None
        row[col] = "" if ep["unstable"] else ep.get(col, float("nan"))
    row.update(unstable=bool(ep["unstable"]), termination=";".join(info.get("termination", [])),
               steps=steps, wall_s=round(time.perf_counter() - t0, 3))
    if ep["unstable"]:
        row["termination"] = "unstable"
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
    return {"policies": list(config.policies), "loads": config.loads,
            "episodes": config.episodes, "seed": config.seed, "env": dict(config.env_kwargs),
            "workers": config.workers, "backend": config.backend}
