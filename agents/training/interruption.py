"""What stops a run before its total: a signal (SIGINT, SIGTERM) caught into a flag the
callbacks poll, or a dead ``SubprocVecEnv`` worker, named and cleaned up after."""

from __future__ import annotations

import signal
import time
from typing import Any


class StopFlag:
    """Set by SIGINT/SIGTERM; the StopOnSignal callback stops PPO at the next step.
    ``with StopFlag() as stop:`` catches both signals into it, and puts the handlers that
    were there back on the way out."""

    def __init__(self) -> None:
        self.signal: int | None = None
        self._previous: dict[int, Any] = {}

    def __call__(self, signum: int, _frame: Any) -> None:
        self.signal = signum

    def __enter__(self) -> StopFlag:
        self._previous = {s: signal.signal(s, self) for s in (signal.SIGINT, signal.SIGTERM)}
        return self

    def __exit__(self, *_exc: object) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous = {}


class EnvWorkerDied(RuntimeError):
    """A ``SubprocVecEnv`` worker process died while training (killed, out of memory, a
    crash in PyBullet). :func:`train` has saved the checkpoint of the last complete
    rollout before raising it; ``--resume`` continues from there (the CLI exits with
    ``EXIT_WORKER_DIED``). ``summary`` is the run.json written."""

    def __init__(self, message: str, summary: dict[str, Any]) -> None:
        super().__init__(message)
        self.summary = summary


EXIT_WORKER_DIED = 3  # `washenv train`'s exit status when an env worker died
WORKER_PIDS = "workers.pids"  # the env workers' pids, one a line in rank order, while training
# What SB3's SubprocVecEnv raises from step/reset when a worker's end of the pipe is gone.
PIPE_ERRORS = (EOFError, BrokenPipeError, ConnectionResetError)


def dead_workers(subproc: Any) -> list[str]:
    """``rank N (pid P, exit code C)`` for each dead worker of a SubprocVecEnv (waits up
    to 2 s: a worker whose pipe just broke may not have been reaped yet)."""
    deadline = time.monotonic() + 2.0
    while True:
        dead = [(rank, p) for rank, p in enumerate(subproc.processes) if not p.is_alive()]
        if dead or time.monotonic() > deadline:
            break
        time.sleep(0.05)
    out = []
    for rank, p in dead:
        code = p.exitcode
        how = (f"killed by {signal.Signals(-code).name}" if code is not None and code < 0
               else f"exit code {code}")
        out.append(f"env worker {rank} (pid {p.pid}, {how})")
    return out


def close_after_worker_death(subproc: Any) -> None:
    """Stop the surviving workers without talking to the dead one (SubprocVecEnv.close
    would wait on its pipe and raise EOFError again)."""
    for remote in subproc.remotes:
        try:
            remote.close()
        except OSError:
            pass
    for p in subproc.processes:
        if p.is_alive():
            p.terminate()
        p.join(5)
        if p.is_alive():
            p.kill()
            p.join(5)
    subproc.waiting = False
    subproc.closed = True
