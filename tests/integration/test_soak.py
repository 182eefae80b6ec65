"""Soak: thousands of episodes in one process leak neither PyBullet clients nor memory."""

from __future__ import annotations

import gc
import signal
import subprocess
import sys
import time

import pybullet as pb
import pytest

from washenv.bench import rss_mb
from washenv.envs.spin_cycle_v0 import SpinCycleEnv
from washenv.evaluation.run.schema import read_episodes
from washenv.loads import LoadSpec, UnbalanceLump

# One 0.1 s control step per episode: the soak is about resets, builds and closes.
TINY = {"profile": {"breakpoints": [[0.0, 300.0], [0.1, 310.0]]}, "config": "rl"}


def _fresh_client_id() -> int:
    client = pb.connect(pb.DIRECT)
    pb.disconnect(physicsClientId=client)
    return client


@pytest.mark.slow
def test_two_thousand_episodes_leak_no_clients_and_little_memory():
    baseline_client = _fresh_client_id()
    env = SpinCycleEnv(**TINY)
    loads = [LoadSpec(lumps=(UnbalanceLump(mass=m),), name=f"m{m}") for m in (0.4, 0.6)]
    for warm in range(50):
        env.reset(seed=warm)
        env.step(0)
    rss0 = rss_mb()
    episodes = 0
    for i in range(2000):
        # Every 100th episode changes the load: the world is rebuilt (a new client).
        options = {"load": loads[(i // 100) % 2]} if i % 100 == 0 else None
        env.reset(seed=i, options=options)
        _, _, term, trunc, _ = env.step(i % 12)
        episodes += bool(term or trunc)
    growth = rss_mb() - rss0
    client = env.plant.client
    env.close()
    assert not pb.isConnected(physicsClientId=client)
    assert episodes == 2000
    print(f"\nsoak: 2000 episodes, RSS growth {growth:+.1f} MB")
    assert growth < 20.0
    # Built, closed and garbage-collected envs hand their client slots back.
    for k in range(30):
        e = SpinCycleEnv(**TINY)
        e.reset(seed=k)
        if k % 2:
            e.close()
        del e
        gc.collect()
    assert _fresh_client_id() <= baseline_client + 1


def test_sigint_during_evaluate_keeps_finished_episodes_and_resume_skips_them(tmp_path):
    out = tmp_path / "ev"
    cmd = [sys.executable, "-m", "washenv.cli", "evaluate", "--policy", "uncontrolled",
           "--policy", "fixed:6", "--loads", "test", "--episodes", "12", "--workers", "1",
           "--profile-duration", "3.0", "--out", str(out), "--quiet"]
    # Started with SIGINT ignored, as a background job would be: the CLI must still react.
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    deadline = time.monotonic() + 120
    while len(read_episodes(out / "episodes.csv")) < 2:
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    kept = read_episodes(out / "episodes.csv")
    assert proc.returncode == 130, (len(kept), err)
    assert 2 <= len(kept) < 24 and "--resume" in err
    assert not list(out.rglob("*.tmp"))  # nothing half-written
    done = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    rows = read_episodes(out / "episodes.csv")
    assert len(rows) == 24
    by_key = {(r["policy"], r["load"], r["seed"]): r for r in rows}
    for r in kept:  # the finished episodes were kept as they were, not run again
        assert by_key[(r["policy"], r["load"], r["seed"])]["wall_s"] == r["wall_s"]
