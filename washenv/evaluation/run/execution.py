"""Where an evaluation's episodes run, and what happens when a worker dies.

Results do not depend on the backend: a job's seed fixes its episode whichever process
or machine runs it. With ``workers`` = 1 episodes run in the calling process; else in a
pool of worker processes, or as Ray tasks (``backend="ray"``).

**A worker dies** (SIGKILL, OOM, segfault) on the process backend (``workers`` > 1) or on
Ray: its episode is run again, at most ``EvalConfig.max_retries`` times (default 2); a
broken ``ProcessPoolExecutor`` is replaced by a fresh pool for the jobs not yet finished,
and the episodes that were running beside the dead one are rerun without being charged.
An episode that exhausts the budget makes the run fail (:class:`EpisodeLost`, naming it
and the budget) after every other episode finished. With ``workers`` = 1 nothing is left
to retry. An exception raised by the episode itself is not retried (it would fail again).
"""

from __future__ import annotations

import os
import signal
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import get_context
from typing import Any

import numpy as np

from washenv.evaluation.run.episodes import BuiltPolicies, run_episode
from washenv.evaluation.run.jobs import EvalConfig, Job
from washenv.evaluation.run.schema import EpisodeRow


class EpisodeLost(RuntimeError):
    """An episode whose worker died more often than ``EvalConfig.max_retries`` allows."""


#: An episode's row of episodes.csv and its trace (None unless the job records one).
Result = tuple[EpisodeRow, dict[str, np.ndarray] | None]
#: :func:`~washenv.evaluation.run.episodes.run_episode` or a stand-in: a job and the
#: worker's built policies in (None: none kept), its result out.
EpisodeFn = Callable[[Job, BuiltPolicies | None], Result]


def run_jobs(jobs: list[Job], config: EvalConfig, *,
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
        yield from _run_on_ray(jobs, config, counts, fn)
    elif config.workers == 1:
        built: BuiltPolicies = {}
        for job in jobs:
            yield job, fn(job, built)
    else:
        yield from _run_in_processes(jobs, config, counts, fn)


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


# In a pool worker: the shared arrays (job index -> pid of the worker that took it; job
# index -> 1 when its worker ended by SIGTERM), the job it runs now and the policies it
# has built. A shared array reaches a worker only through the pool's initializer (it
# cannot be pickled into a task), so each worker process keeps its handles here; the
# parent never sets them. A pool lives for one run_jobs call, and its policies with it.
_STARTED: Any = None
_TERMINATED: Any = None
_CURRENT: int | None = None
_BUILT: BuiltPolicies | None = None


def _init_worker(started: Any, terminated: Any) -> None:
    global _STARTED, _TERMINATED, _BUILT
    _STARTED, _TERMINATED, _BUILT = started, terminated, {}
    # After one worker dies the executor terminates the others (SIGTERM): each marks the
    # job it was running, so the parent tells the dead worker's job from the bystanders'.
    signal.signal(signal.SIGTERM, _on_terminate)


def _on_terminate(signum: int, frame: Any) -> None:
    if _CURRENT is not None:
        _TERMINATED[_CURRENT] = 1
    os._exit(128 + signum)


def _tracked(fn: EpisodeFn, index: int, job: Job) -> Result:
    global _CURRENT
    _CURRENT = index
    _STARTED[index] = os.getpid()
    try:
        return fn(job, _BUILT)
    finally:
        _CURRENT = None


def _run_in_processes(jobs: list[Job], config: EvalConfig,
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
        terminated = ctx.Array("b", len(jobs), lock=False)
        finished: set[int] = set()
        broken = False
        with ProcessPoolExecutor(min(config.workers, len(todo)), mp_context=ctx,
                                 initializer=_init_worker,
                                 initargs=(started, terminated)) as pool:
            futures = {pool.submit(_tracked, fn, i, jobs[i]): i for i in todo}
            try:
                for fut in as_completed(futures):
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
        # The executor SIGTERMs the survivors after a death: the dead worker's job is the
        # one whose worker did not mark it on SIGTERM (all running jobs are suspects when
        # every one was marked).
        dead = [i for i in running if not terminated[i]]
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


def _run_on_ray(jobs: list[Job], config: EvalConfig,
                counts: dict[tuple[str, str, int], int], fn: EpisodeFn
                ) -> Iterator[tuple[Job, Result]]:
    """One Ray task per job (Ray's own retries off); a task whose worker crashed is
    submitted again within ``config.max_retries``."""
    ray = connect_ray(config.ray_address, config.workers)
    from ray.exceptions import NodeDiedError, OutOfMemoryError, WorkerCrashedError

    remote = ray.remote(num_cpus=1, max_retries=0)(_call)

    def submit(job: Job) -> Any:
        return remote.remote(fn, job)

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


def _call(fn: EpisodeFn, job: Job) -> Result:
    # A Ray worker outlives the run (and may serve another's): it keeps no policies.
    return fn(job, None)
