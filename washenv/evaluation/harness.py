"""The evaluation harness: every policy on the same loads and seeds, the same metrics.

:func:`evaluate` plans the jobs (:mod:`~washenv.evaluation.run.jobs`), runs those not yet in
``OUT/episodes.csv`` (:mod:`~washenv.evaluation.run.execution`), appends each finished
episode's row at once (one write, cut back to whole lines if it fails:
:func:`washenv.io.append_text`), so an interrupted run keeps what it finished and
``resume`` skips it; at the end it writes the file again in the plan's order (atomically:
a temp file then ``os.replace``), then ``summary.json`` and, with ``report``,
the figures and report.md (and per_seed.md): the files in the order they are made.
``washenv evaluate`` is ``evaluate(..., report=True)``; ``washenv report`` is
:func:`rebuild` (summary.json again from episodes.csv and config.json, then the figures
and report). :func:`outputs` names what a finished directory holds.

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

import contextlib
import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from washenv.evaluation.report.document import write_report
from washenv.evaluation.report.figures import write_figures
from washenv.evaluation.run.episodes import run_episode
from washenv.evaluation.run.execution import EpisodeFn, run_jobs
from washenv.evaluation.run.jobs import EvalConfig, config_dict, make_plan
from washenv.evaluation.run.outdir import (
    check_resumable,
    check_summary_file,
    output_lock,
    prepare_out_dir,
)
from washenv.evaluation.run.schema import episode_columns, read_episodes, trace_stem
from washenv.evaluation.stats.summary import write_summary
from washenv.io import append_text, atomic_write_npz, atomic_write_text, rows_to_csv


@dataclass(frozen=True)
class Outputs:
    """What a finished evaluation directory holds, as the console prints it."""

    summary: dict[str, Any]  # summary.json, as the figures and the report read it
    report: Path  # report.md
    per_seed: Path | None  # per_seed.md, when the directory has one (groups of models)
    figures: list[Path]  # the figures it holds


def evaluate(config: EvalConfig, out: Path, *, overwrite: bool = False, resume: bool = False,
             progress: Callable[[int, int], Any] | None = None,
             episode_fn: EpisodeFn | None = None, report: bool = False,
             after_episodes: Callable[[], None] | None = None) -> list[dict[str, Any]]:
    """Run every job not yet in ``out/episodes.csv``; write each episode, then
    ``out/summary.json``, then (``report``) the figures and report.md. Returns the rows.

    ``out/.lock`` is held while the episodes run
    (:func:`~washenv.evaluation.run.outdir.output_lock`). ``after_episodes`` is called
    once every episode and summary.json are written, before the figures: a caller closes
    its progress display there, and stops treating an interrupt as one that left
    episodes to resume. ``episode_fn`` replaces
    :func:`~washenv.evaluation.run.episodes.run_episode` (a job and the worker's built
    policies in, its result out; picklable) for fault-injection tests.
    """
    out = Path(out)
    plan = make_plan(config)  # validates policies, envs and loads before touching the disk
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out}: exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    with output_lock(out):
        jobs = plan.jobs
        prepare_out_dir(out, overwrite=overwrite, resume=resume)
        csv_path = out / "episodes.csv"
        rows = read_episodes(csv_path) if resume else []
        if resume:
            check_summary_file(out / "summary.json")  # refuse before anything is written
        done = {(r["policy"], r["load"], r["seed"]) for r in rows}
        todo = [j for j in jobs if j.key not in done]
        config_path = out / "config.json"
        protocol = config_dict(config, plan)
        if rows and config_path.is_file():
            check_resumable(config_path, protocol, {r["policy"] for r in rows})
        config_text = json.dumps(protocol, indent=2)
        if not (config_path.is_file() and config_path.read_text() == config_text):
            atomic_write_text(config_path, config_text)
        order = {j.key: i for i, j in enumerate(jobs)}
        columns = episode_columns(plan.env_id)
        retries: dict[tuple[str, str, int], int] = {}
        kept = len(rows)

        def write_in_plan_order() -> None:
            # Once, at the end: the rows were appended as they came.
            rows.sort(key=lambda r: order.get((r["policy"], r["load"], r["seed"]),
                                              len(order)))
            atomic_write_text(csv_path, rows_to_csv(rows, columns))

        try:
            for job, (row, trace) in run_jobs(todo, config, retries=retries,
                                              episode_fn=episode_fn or run_episode):
                if trace is not None:
                    name = f"{trace_stem(job.policy, row.load, job.seed)}.npz"
                    atomic_write_npz(out / "traces" / name, trace)
                new = row.columns()
                if not rows:  # the file, with its header, comes with its first row
                    atomic_write_text(csv_path, rows_to_csv([new], columns))
                else:
                    append_text(csv_path, rows_to_csv([new], columns, header=False))
                rows.append(new)  # once written: len(rows) > kept means the file grew
                if progress is not None:
                    progress(len(rows), len(jobs))
        except BaseException:
            # A failed run keeps its episodes in the plan's order too; a write that fails
            # now leaves the appended file and never hides the error that stopped the run.
            if len(rows) > kept:
                with contextlib.suppress(OSError):
                    write_in_plan_order()
            raise
        if len(rows) > kept:
            write_in_plan_order()
        write_summary(out, rows, protocol, retries=retry_record(retries, config))
    if after_episodes is not None:
        after_episodes()
    if report:
        write_figures(out)
        write_report(out)
    return rows


def outputs(out: Path) -> Outputs:
    """The summary, report, per_seed.md and figures of a finished directory."""
    per_seed = out / "per_seed.md"
    return Outputs(summary=json.loads((out / "summary.json").read_text()),
                   report=out / "report.md",
                   per_seed=per_seed if per_seed.is_file() else None,
                   figures=sorted((out / "figures").glob("*.png")))


def rebuild(out: Path) -> Outputs:
    """summary.json, figures and report.md of a finished evaluation, again from its
    episodes.csv (and config.json). ValueError for a damaged episodes.csv or summary.json
    (a damaged summary.json is left for inspection) or a run without episodes."""
    rows = read_episodes(out / "episodes.csv")
    previous = check_summary_file(out / "summary.json")  # a damaged one is left as it is
    if not rows:
        raise ValueError(f"{out / 'episodes.csv'}: no such file or no episodes in it")
    config_path = out / "config.json"
    config = json.loads(config_path.read_text()) if config_path.is_file() else {}
    # The retries happened while the episodes ran; rebuilding from them keeps the record.
    retries = previous.get("retries") if previous is not None else None
    write_summary(out, rows, config, retries=retries)
    write_figures(out)
    write_report(out)
    return outputs(out)


def retry_record(retries: Mapping[tuple[str, str, int], int], config: EvalConfig
                 ) -> dict[str, Any]:
    """summary.json's ``retries``: how many reruns of episodes whose worker died this
    invocation made (``count``), the budget, and each such episode."""
    return {"count": sum(retries.values()), "max_retries": config.max_retries,
            "episodes": [{"policy": p, "load": ld, "seed": s, "retries": n}
                         for (p, ld, s), n in retries.items()]}
