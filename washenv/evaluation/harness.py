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

Faults (issue 17):

- **A worker dies** (SIGKILL, OOM, segfault) on the process backend (``workers`` > 1) or
  on Ray: its episode is run again, at most ``EvalConfig.max_retries`` times (default 2);
  a broken ``ProcessPoolExecutor`` is replaced by a fresh pool for the jobs not yet
  finished, and the episodes that were running beside the dead one are rerun without
  being charged. A job's seed fixes its episode, so episodes.csv is the same as an
  undisturbed run's except ``wall_s``; summary.json's ``retries`` records each retried
  episode. An episode that exhausts the budget makes the run fail
  (:class:`EpisodeLost`, naming it and the budget) after every other episode finished
  and was written; ``resume`` runs it again. With ``workers`` = 1 episodes run in the
  calling process: nothing is left to retry. An exception raised by the episode itself
  is not retried (it would fail again).
- **Two runs into one directory**: ``OUT/.lock`` is held (``fcntl.flock``) for the whole
  run; a second run refuses at once, naming the holder's pid (:func:`output_lock`).
- **A full disk or a read-only directory**: the write raises OSError naming the file and
  the errno text (:func:`washenv.io.atomic_write_bytes`), no temp file is left, and the
  files already written stay as they were.
- **A corrupt episodes.csv or summary.json** (truncated, wrong header, not JSON):
  ``resume`` refuses with a ValueError naming the file, the line and what is wrong, and
  writes nothing (:func:`read_episodes`, :func:`check_summary_file`).
"""

from __future__ import annotations

import contextlib
import csv
import errno
import fcntl
import io
import json
import os
import shutil
import signal
import time
from collections.abc import Callable, Iterable, Iterator, Mapping
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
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


class EpisodeLost(RuntimeError):
    """An episode whose worker died more often than ``EvalConfig.max_retries`` allows."""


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
    """The rows of an episodes.csv written by :func:`evaluate`; [] if it is absent.

    ValueError naming the file (and the line) for a file this harness did not write or
    that was cut short: other columns, a row with too few or too many fields (truncated
    mid-row), a seed or metric that is not a number. The file is only read.
    """
    if not path.is_file():
        return []
    hint = "fix or remove it, or rerun with --overwrite"
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        if tuple(reader.fieldnames or ()) != EPISODE_COLUMNS:
            raise ValueError(f"{path}: not an episodes.csv of this harness (columns differ: "
                             f"{len(reader.fieldnames or ())} columns, expected "
                             f"{len(EPISODE_COLUMNS)} starting {','.join(EPISODE_COLUMNS[:3])})"
                             f"; {hint}")
        rows = []
        for r in reader:
            where = f"{path}: line {reader.line_num}"
            extra, missing = r.get(None), [k for k, v in r.items() if v is None]
            if extra or missing:
                n = len(EPISODE_COLUMNS) + len(extra or ()) - len(missing)
                raise ValueError(f"{where}: {n} fields, expected {len(EPISODE_COLUMNS)} "
                                 f"(a truncated or damaged row); {hint}")
            r = dict(r)
            try:
                r["seed"] = int(r["seed"])
                r["unstable"] = {"True": True, "False": False}[r["unstable"]]
                for c in METRIC_COLUMNS:
                    r[c] = float(r[c]) if r[c] != "" else float("nan")
            except (ValueError, KeyError) as exc:
                raise ValueError(f"{where}: not a row of numbers ({exc}); {hint}") from None
            rows.append(r)
        return rows


def check_summary_file(path: Path) -> None:
    """ValueError naming ``path`` when it exists but is not a JSON object (truncated or
    damaged): it is left as it is for inspection, and is rebuilt once removed."""
    if not path.is_file():
        return
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: not valid JSON ({exc}); left as it is: it is rebuilt "
                         "from episodes.csv once you remove it") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: not a JSON object; left as it is: it is rebuilt from "
                         "episodes.csv once you remove it")


LOCK_NAME = ".lock"


@contextlib.contextmanager
def output_lock(out: Path) -> Iterator[None]:
    """Hold ``out/.lock`` (an exclusive ``fcntl.flock``) for the block; ValueError naming
    the holder's pid when another process holds it. The file is never removed (removing
    a lock file lets two processes lock different files); it holds the last pid."""
    path = out / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        writable = True
    except OSError as exc:  # a read-only directory: lock an existing file for reading
        if exc.errno not in (errno.EROFS, errno.EACCES, errno.EPERM) or not path.is_file():
            raise OSError(exc.errno, exc.strerror, str(path)) from exc
        fd, writable = os.open(path, os.O_RDONLY), False
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
            raise ValueError(f"--out {out}: another evaluation (pid {holder}) is writing to "
                             f"this directory ({path} is locked); wait for it to finish or "
                             "give another --out") from None
        if writable:
            with contextlib.suppress(OSError):  # the pid is for messages only
                os.ftruncate(fd, 0)
                os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        os.close(fd)


def prepare_out_dir(out: Path, *, overwrite: bool, resume: bool) -> None:
    """Check (and with ``overwrite`` empty) ``out``; the caller holds its lock, which is
    not counted as content and is kept."""
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out}: exists and is not a directory")
    contents = [p for p in out.iterdir() if p.name != LOCK_NAME] if out.is_dir() else []
    if contents and not (overwrite or resume):
        raise ValueError(f"--out {out}: directory exists and is not empty; pass --overwrite to "
                         "replace it or --resume to continue an interrupted run")
    if overwrite:
        for p in contents:
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p)
            else:
                p.unlink()
    out.mkdir(parents=True, exist_ok=True)


EpisodeFn = Callable[..., "Result"]


def evaluate(config: EvalConfig, out: Path, *, overwrite: bool = False, resume: bool = False,
             progress: Callable[[int, int], Any] | None = None,
             episode_fn: EpisodeFn | None = None) -> list[dict[str, Any]]:
    """Run every job not yet in ``out/episodes.csv``; write summary, report, figures.

    ``out/.lock`` is held for the whole run (:func:`output_lock`). ``episode_fn`` replaces
    :func:`run_episode` (same arguments; picklable) for fault-injection tests.
    """
    from washenv.evaluation.summary import write_summary

    out = Path(out)
    jobs = plan_jobs(config)  # validates policies and loads before touching the disk
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out}: exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    with output_lock(out):
        return _evaluate_locked(config, out, jobs, overwrite, resume, progress,
                                episode_fn or run_episode, write_summary)


def _evaluate_locked(config: EvalConfig, out: Path, jobs: list[Job], overwrite: bool,
                     resume: bool, progress: Callable[[int, int], Any] | None,
                     episode_fn: EpisodeFn, write_summary: Callable[..., Any]
                     ) -> list[dict[str, Any]]:
    prepare_out_dir(out, overwrite=overwrite, resume=resume)
    csv_path = out / "episodes.csv"
    rows = read_episodes(csv_path) if resume else []
    if resume:
        check_summary_file(out / "summary.json")  # refuse before anything is written
    done = {(r["policy"], r["load"], r["seed"]) for r in rows}
    todo = [j for j in jobs if j.key not in done]
    env_kwargs = dict(config.env_kwargs)
    config_text = json.dumps(_config_dict(config), indent=2)
    config_path = out / "config.json"
    if not (config_path.is_file() and config_path.read_text() == config_text):
        atomic_write_text(config_path, config_text)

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

    retries: dict[tuple[str, str, int], int] = {}
    for job, (row, trace) in run_jobs(todo, env_kwargs, config, retries=retries,
                                      episode_fn=episode_fn):
        finish(job, row, trace)
    write_summary(out, rows, _config_dict(config), retries=retry_record(retries, config))
    return rows


def retry_record(retries: Mapping[tuple[str, str, int], int], config: EvalConfig
                 ) -> dict[str, Any]:
    """summary.json's ``retries``: how many reruns of episodes whose worker died this
    invocation made (``count``), the budget, and each such episode."""
    return {"count": sum(retries.values()), "max_retries": config.max_retries,
            "episodes": [{"policy": p, "load": ld, "seed": s, "retries": n}
                         for (p, ld, s), n in retries.items()]}


Result = tuple[dict[str, Any], dict[str, np.ndarray] | None]


def run_jobs(jobs: list[Job], env_kwargs: Mapping[str, Any], config: EvalConfig, *,
             retries: dict[tuple[str, str, int], int] | None = None,
             episode_fn: EpisodeFn | None = None) -> Iterator[tuple[Job, Result]]:
    """Run the jobs on the configured backend, yielding each as it finishes.

    Results do not depend on the backend: a job's seed fixes its episode whichever
    process or machine runs it. A job whose worker died is rerun up to
    ``config.max_retries`` times (counted in ``retries``, by job key); one that dies
    more often raises :class:`EpisodeLost` once every other job has been yielded.
    """
    fn = episode_fn or run_episode
    counts: dict[tuple[str, str, int], int] = {} if retries is None else retries
    if config.backend == "ray":
        yield from _run_on_ray(jobs, env_kwargs, config, counts, fn)
    elif config.workers == 1:
        for job in jobs:
            yield job, fn(job, env_kwargs, config.trust_model)
    else:
        yield from _run_in_processes(jobs, env_kwargs, config, counts, fn)


def _lost(job: Job, config: EvalConfig, lost: list[Job], how: str) -> EpisodeLost:
    names = ", ".join(f"{j.policy} on {j.key[1]} seed {j.seed}" for j in lost)
    return EpisodeLost(f"episode {names}: its worker {how} {config.max_retries + 1} times "
                       f"(--max-retries {config.max_retries}); the other episodes are "
                       "written; rerun with --resume to run it again")


def _charge(job: Job, config: EvalConfig, counts: dict[tuple[str, str, int], int],
            lost: list[Job]) -> bool:
    """Count one more death of ``job``'s worker; True when it may run again."""
    if counts.get(job.key, 0) >= config.max_retries:
        lost.append(job)
        return False
    counts[job.key] = counts.get(job.key, 0) + 1
    return True


_STARTED: Any = None  # in a pool worker: job index -> pid of the worker that took it


def _init_worker(started: Any) -> None:
    global _STARTED
    _STARTED = started


def _tracked(fn: EpisodeFn, index: int, job: Job, env_kwargs: Mapping[str, Any],
             trust_model: bool) -> Result:
    _STARTED[index] = os.getpid()
    return fn(job, env_kwargs, trust_model)


def _run_in_processes(jobs: list[Job], env_kwargs: Mapping[str, Any], config: EvalConfig,
                      counts: dict[tuple[str, str, int], int], fn: EpisodeFn
                      ) -> Iterator[tuple[Job, Result]]:
    """A pool of ``config.workers`` processes; when one dies the pool breaks, the job
    that ran on the dead worker is charged a retry (those running beside it are not),
    and a fresh pool runs every job not yet finished. A pool whose workers die before
    taking any job (they cannot start) is retried as often, then :class:`EpisodeLost`."""
    ctx = get_context("spawn")
    todo = list(range(len(jobs)))
    lost: list[Job] = []
    idle_breaks = 0  # pools that broke before any worker took a job
    while todo:
        started = ctx.Array("i", len(jobs), lock=False)
        finished: set[int] = set()
        broken = False
        with ProcessPoolExecutor(min(config.workers, len(todo)), mp_context=ctx,
                                 initializer=_init_worker, initargs=(started,)) as pool:
            futures = {pool.submit(_tracked, fn, i, jobs[i], env_kwargs, config.trust_model): i
                       for i in todo}
            procs = dict(getattr(pool, "_processes", None) or {})
            try:
                for fut in as_completed(futures):
                    procs.update(getattr(pool, "_processes", None) or {})
                    i = futures[fut]
                    try:
                        result = fut.result()
                    except BrokenProcessPool:
                        broken = True
                        continue
                    finished.add(i)
                    yield jobs[i], result
            except BaseException:
                for f in futures:
                    f.cancel()
                raise
        todo = [i for i in todo if i not in finished]
        if not broken:
            break
        running = [i for i in todo if started[i]]
        if not running:
            idle_breaks += 1
            if idle_breaks > config.max_retries:
                raise EpisodeLost(f"worker processes died before running any episode, "
                                  f"{idle_breaks} times (--max-retries "
                                  f"{config.max_retries}); {len(todo)} episodes not run; "
                                  "rerun with --resume to run them")
            continue
        # The executor SIGTERMs the survivors after a death: the dead worker is the one
        # that did not end by SIGTERM (all running jobs are suspects when none is known).
        dead = [i for i in running if (p := procs.get(started[i])) is not None
                and p.exitcode not in (None, -signal.SIGTERM)]
        for i in dead or running:
            if not _charge(jobs[i], config, counts, lost):
                todo.remove(i)
    if lost:
        raise _lost(lost[0], config, lost, "died")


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


def _run_on_ray(jobs: list[Job], env_kwargs: Mapping[str, Any], config: EvalConfig,
                counts: dict[tuple[str, str, int], int], fn: EpisodeFn
                ) -> Iterator[tuple[Job, Result]]:
    """One Ray task per job (Ray's own retries off); a task whose worker crashed is
    submitted again within ``config.max_retries``."""
    ray = connect_ray(config.ray_address, config.workers)
    from ray.exceptions import NodeDiedError, OutOfMemoryError, WorkerCrashedError

    remote = ray.remote(num_cpus=1, max_retries=0)(_call)
    kwargs = dict(env_kwargs)

    def submit(job: Job) -> Any:
        return remote.remote(fn, job, kwargs, config.trust_model)

    pending = {submit(job): job for job in jobs}
    lost: list[Job] = []
    try:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                job = pending.pop(ref)
                try:
                    result = ray.get(ref)
                except (WorkerCrashedError, NodeDiedError, OutOfMemoryError):
                    if _charge(job, config, counts, lost):
                        pending[submit(job)] = job
                    continue
                yield job, result
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
    if lost:
        raise _lost(lost[0], config, lost, "crashed")


def _call(fn: EpisodeFn, job: Job, env_kwargs: Mapping[str, Any], trust_model: bool
          ) -> Result:
    return fn(job, env_kwargs, trust_model)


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
