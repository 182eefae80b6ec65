"""Fault injection for the evaluation tests: a real SIGKILL of the worker process that
runs a chosen episode, the first ``times`` times it starts (counted in a marker file)."""

from __future__ import annotations

import os
import signal
from pathlib import Path
from typing import Any

from washenv.evaluation.run.episodes import run_episode
from washenv.evaluation.run.jobs import Job


class KillWorker:
    """An ``episode_fn`` for :func:`washenv.evaluation.harness.evaluate`: SIGKILLs its own
    process when it starts ``policy`` on ``seed``, the first ``times`` times; otherwise
    runs the episode as :func:`run_episode` does."""

    def __init__(self, policy: str, seed: int, marker: Path, times: int = 1) -> None:
        self.policy, self.seed, self.marker, self.times = policy, seed, str(marker), times

    def kills(self) -> list[int]:
        """The pids killed so far."""
        path = Path(self.marker)
        return [int(x) for x in path.read_text().split()] if path.is_file() else []

    def __call__(self, job: Job, built: Any = None) -> Any:
        if (job.policy, job.seed) == (self.policy, self.seed) and len(self.kills()) < self.times:
            with open(self.marker, "a") as f:
                f.write(f"{os.getpid()}\n")
            os.kill(os.getpid(), signal.SIGKILL)
        return run_episode(job, built)
