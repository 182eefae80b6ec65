"""A training env worker dies: a real SIGKILL of one SubprocVecEnv child of `washenv train`.

The trainer saves the checkpoint of the last complete rollout, names the dead worker and
how to resume on stderr and exits with 3; ``--resume`` ends on the same total timesteps
as an undisturbed run (128 = 2 rollouts: tests/integration/test_train.py checks an undisturbed run
of the tiny config ends on it).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from _support import TINY_PPO

pytest.importorskip("stable_baselines3")

from washenv_agents.training.interruption import (  # noqa: E402
    EXIT_WORKER_DIED,
    WORKER_PIDS,
    StopFlag,
)
from washenv_agents.training.run import train  # noqa: E402
from washenv_agents.training.train_config import TrainConfig  # noqa: E402

TINY = TINY_PPO
TOTAL = 128  # 2 rollouts of 32 steps x 2 envs: killed in the second


def _two_worker_config(tmp_path: Path) -> Path:
    text = TINY.read_text().replace("n_envs: 1", "n_envs: 2").replace("n_steps: 64",
                                                                      "n_steps: 32")
    text = text.replace("validation_every: 64", "validation_every: 320")
    config = tmp_path / "tiny2.yaml"
    config.write_text(text)
    return config


def _cmd(config: Path, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "washenv.cli", "train", "--config", str(config), "--seed",
            "1", "--out", str(out), "--timesteps", str(TOTAL), "--quiet", *extra]


def test_stop_flag_catches_both_signals_and_puts_the_old_handlers_back():
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    with StopFlag() as stop:
        assert signal.getsignal(signal.SIGTERM) is stop
        os.kill(os.getpid(), signal.SIGTERM)
        assert stop.signal == signal.SIGTERM  # caught into the flag: the process goes on
    assert {s: signal.getsignal(s) for s in before} == before


def _gone(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(") ", 1)[1][0] in "ZX"
    except (FileNotFoundError, ProcessLookupError):
        return True


def test_a_killed_env_worker_checkpoints_exits_3_and_resume_reaches_the_total(tmp_path):
    from stable_baselines3 import PPO

    config = _two_worker_config(tmp_path)
    run = tmp_path / "runs" / "tiny2" / "seed1"
    proc = subprocess.Popen(_cmd(config, tmp_path / "runs"), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    # the first checkpoint (64 steps) exists: the workers are stepping
    while not ((run / "checkpoint.zip").exists() and (run / WORKER_PIDS).exists()):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.1)
    pids = [int(x) for x in (run / WORKER_PIDS).read_text().split()]
    assert len(pids) == 2
    # the trainer's own children (field 4 of /proc/PID/stat is the parent's pid)
    assert all(Path(f"/proc/{pid}/stat").read_text().rsplit(") ", 1)[1].split()[1]
               == str(proc.pid) for pid in pids)
    os.kill(pids[1], signal.SIGKILL)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == EXIT_WORKER_DIED == 3, err
    assert f"env worker 1 (pid {pids[1]}, killed by SIGKILL) died" in err
    assert "--resume" in err and str(run) in err
    stopped = json.loads((run / "run.json").read_text())
    assert stopped["interrupted"] and not stopped["finished"]
    assert stopped["worker_died"].startswith(f"env worker 1 (pid {pids[1]}")
    assert 64 <= stopped["timesteps"] < TOTAL and stopped["timesteps"] % 64 == 0
    # the checkpoint on disk is the last complete rollout, consistent with run.json
    assert PPO.load(str(run / "checkpoint.zip"), device="cpu").num_timesteps == \
        stopped["timesteps"]
    episodes = (run / "episodes.csv").read_text().splitlines()[1:]
    assert all(float(line.split(",")[0]) <= stopped["timesteps"] for line in episodes)
    assert not (run / WORKER_PIDS).exists()
    time.sleep(0.5)
    assert _gone(pids[0])  # the surviving worker was stopped, not orphaned

    # the resume runs here (the CLI's --resume is this call; integration/test_train.py
    # runs it)
    summary = train(TrainConfig.from_yaml(config), 1, run, resume=True,
                    total_timesteps=TOTAL, progress=False)
    final = json.loads((run / "run.json").read_text())
    assert summary["timesteps"] == final["timesteps"]
    assert final["finished"] and "worker_died" not in final
    print(f"\nkilled worker 1 at {stopped['timesteps']} steps; resumed to "
          f"{final['timesteps']} of {TOTAL}")
    assert final["timesteps"] == final["total_timesteps"] == TOTAL
