"""The evaluation harness: every policy on the same loads and seeds, the same metrics.

:func:`evaluate` plans the jobs (:mod:`~washenv.evaluation.run.jobs`), runs those not yet in
``OUT/episodes.csv`` (:mod:`~washenv.evaluation.run.execution`), writes each finished episode
at once (atomically: a temp file then ``os.replace``), so an interrupted run keeps what
it finished and ``resume`` skips it, and finally writes ``summary.json``. The figures and
report.md follow from those files (:mod:`~washenv.evaluation.pipeline`).

Faults, each tested by creating it for real (tests/integration/test_evaluation_faults.py):

- **A worker dies**: its episode is rerun within ``EvalConfig.max_retries``
  (:mod:`~washenv.evaluation.run.execution`). A job's seed fixes its episode, so episodes.csv
  is the same as an undisturbed run's except ``wall_s``; summary.json's ``retries``
  records each retried episode. An episode that exhausts the budget makes the run fail
  (``EpisodeLost``) after every other episode finished and was written; ``resume`` runs
  it again.
- **Two runs into one directory**: the second refuses at once, naming the holder's pid
  (:func:`~washenv.evaluation.run.outdir.output_lock`).
- **A full disk or a read-only directory**: the write raises OSError naming the file and
  the errno text (:func:`washenv.io.atomic_write_bytes`), no temp file is left, and the
  files already written stay as they were.
- **A corrupt episodes.csv or summary.json** (truncated, wrong header, not JSON):
  ``resume`` refuses with a ValueError naming the file, the line and what is wrong, and
  writes nothing (:func:`~washenv.evaluation.run.schema.read_episodes`,
  :func:`~washenv.evaluation.run.outdir.check_summary_file`).
- **A resume under another protocol**: another load set, seed or env, or a policy whose
  env or tuned choice (config.json's ``tuned``: what ``firmware`` or ``schedule:tuned``
  read from configs/baselines/) changed since its kept episodes were written, is refused
  before anything is written (:func:`~washenv.evaluation.run.outdir.check_resumable`).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from washenv.evaluation.run.episodes import run_episode
from washenv.evaluation.run.execution import EpisodeFn, run_jobs
from washenv.evaluation.run.jobs import EvalConfig, Job, Plan, config_dict, make_plan
from washenv.evaluation.run.outdir import (
    check_resumable,
    check_summary_file,
    output_lock,
    prepare_out_dir,
)
from washenv.evaluation.run.schema import EpisodeRow, episode_columns, read_episodes, trace_stem
from washenv.evaluation.stats.summary import write_summary
from washenv.io import atomic_write_npz, atomic_write_text, rows_to_csv


def evaluate(config: EvalConfig, out: Path, *, overwrite: bool = False, resume: bool = False,
             progress: Callable[[int, int], Any] | None = None,
             episode_fn: EpisodeFn | None = None) -> list[dict[str, Any]]:
    """Run every job not yet in ``out/episodes.csv``; write each episode, then
    ``out/summary.json`` (the figures and report: :mod:`~washenv.evaluation.pipeline`).

    ``out/.lock`` is held for the whole run (:func:`~washenv.evaluation.run.outdir.output_lock`).
    ``episode_fn`` replaces :func:`~washenv.evaluation.run.episodes.run_episode` (a job in,
    its result out; picklable) for fault-injection tests.
    """
    out = Path(out)
    plan = make_plan(config)  # validates policies, envs and loads before touching the disk
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out}: exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    with output_lock(out):
        return _evaluate_locked(config, out, plan, overwrite, resume, progress,
                                episode_fn or run_episode)


def _evaluate_locked(config: EvalConfig, out: Path, plan: Plan, overwrite: bool,
                     resume: bool, progress: Callable[[int, int], Any] | None,
                     episode_fn: EpisodeFn) -> list[dict[str, Any]]:
    jobs = plan.jobs
    prepare_out_dir(out, overwrite=overwrite, resume=resume)
    csv_path = out / "episodes.csv"
    rows = read_episodes(csv_path) if resume else []
    if resume:
        check_summary_file(out / "summary.json")  # refuse before anything is written
    done = {(r["policy"], r["load"], r["seed"]) for r in rows}
    todo = [j for j in jobs if j.key not in done]
    config_path = out / "config.json"
    if rows and config_path.is_file():
        check_resumable(config_path, config_dict(config, plan), {r["policy"] for r in rows})
    config_text = json.dumps(config_dict(config, plan), indent=2)
    if not (config_path.is_file() and config_path.read_text() == config_text):
        atomic_write_text(config_path, config_text)

    order = {j.key: i for i, j in enumerate(jobs)}

    def finish(job: Job, row: EpisodeRow, trace: dict[str, np.ndarray] | None) -> None:
        if trace is not None:
            name = f"{trace_stem(job.policy, row.load, job.seed)}.npz"
            atomic_write_npz(out / "traces" / name, trace)
        rows.append(row.columns())
        rows.sort(key=lambda r: order.get((r["policy"], r["load"], r["seed"]), len(order)))
        atomic_write_text(csv_path, rows_to_csv(rows, episode_columns(plan.env_id)))
        if progress is not None:
            progress(len(rows), len(jobs))

    retries: dict[tuple[str, str, int], int] = {}
    for job, (row, trace) in run_jobs(todo, config, retries=retries,
                                      episode_fn=episode_fn):
        finish(job, row, trace)
    write_summary(out, rows, config_dict(config, plan), retries=retry_record(retries, config))
    return rows


def retry_record(retries: Mapping[tuple[str, str, int], int], config: EvalConfig
                 ) -> dict[str, Any]:
    """summary.json's ``retries``: how many reruns of episodes whose worker died this
    invocation made (``count``), the budget, and each such episode."""
    return {"count": sum(retries.values()), "max_retries": config.max_retries,
            "episodes": [{"policy": p, "load": ld, "seed": s, "retries": n}
                         for (p, ld, s), n in retries.items()]}
