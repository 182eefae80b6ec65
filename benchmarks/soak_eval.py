"""Soak of the evaluation harness: 2,000 episodes on the process backend, then an
in-process run, measuring memory (RSS) and PyBullet client slots.

    .venv/bin/python benchmarks/soak_eval.py [--episodes 1000] [--out benchmarks/soak-eval.json]

Phase 1 (process backend): ``evaluate(EvalConfig(policies=("uncontrolled", "random"),
loads="train", episodes=N, workers=2, ...))``: 2 x N episodes. The parent's RSS and each
pool worker's RSS (VmRSS of /proc/<pid>/status) are sampled every 100 finished episodes
from the progress callback (the pool is still alive then); growth is the last sample
minus the first sample taken after ``--warm`` episodes (imports, numba and the first
world builds are done by then).

Phase 2 (in-process, workers=1): a warm-up evaluation, then ``--inproc-episodes`` loads
x 2 policies in this process; its RSS growth and the lowest free PyBullet client id
(``pybullet.connect(DIRECT)``, disconnected at once) before and after.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import pybullet as pb  # noqa: E402

from washenv.bench import rss_mb  # noqa: E402
from washenv.evaluation.harness import evaluate  # noqa: E402
from washenv.evaluation.run.jobs import EvalConfig  # noqa: E402

ENV_KWARGS = {"profile": {"ramp": {"duration": 2.0}}}
POLICIES = ("uncontrolled", "random")


def vm_rss_mb(pid: int) -> float | None:
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def pool_workers() -> list[int]:
    """Pids of this process's multiprocessing (spawn) pool workers."""
    me, pids = os.getpid(), []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            if ppid != me:
                continue
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
        except (OSError, IndexError, ValueError):
            continue
        if "spawn_main" in cmd and "resource_tracker" not in cmd:
            pids.append(int(entry))
    return sorted(pids)


def fresh_client_id() -> int:
    client = pb.connect(pb.DIRECT)
    pb.disconnect(physicsClientId=client)
    return client


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=1000, help="loads (x 2 policies)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--warm", type=int, default=100, help="episodes before the RSS baseline")
    ap.add_argument("--inproc-episodes", type=int, default=150, help="loads, phase 2")
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "soak-eval.json")
    args = ap.parse_args(argv)

    work = Path(tempfile.mkdtemp(prefix="soak-eval-"))
    result: dict[str, Any] = {
        "command": "python benchmarks/soak_eval.py " + " ".join(argv or sys.argv[1:]),
        "config": {"policies": list(POLICIES), "loads": "train", "episodes": args.episodes,
                   "workers": args.workers, "env_kwargs": ENV_KWARGS, "backend": "process"},
        "cpus": os.cpu_count(),
    }
    # ---------------------------------------------------------------- phase 1
    samples: list[dict[str, Any]] = []
    parent_start = rss_mb()

    def progress(done: int, total: int) -> None:
        if done % 100 == 0 or done == total or done == args.warm:
            samples.append({"done": done, "parent_mb": round(rss_mb(), 2),
                            "workers_mb": {str(p): vm_rss_mb(p) for p in pool_workers()},
                            "t_s": round(time.perf_counter() - t0, 1)})

    t0 = time.perf_counter()
    rows = evaluate(EvalConfig(policies=POLICIES, loads="train", episodes=args.episodes,
                               workers=args.workers, env_kwargs=ENV_KWARGS),
                    work / "process", overwrite=True, progress=progress)
    wall = time.perf_counter() - t0
    base = next(s for s in samples if s["done"] >= args.warm)
    last = samples[-1]
    workers = {}
    for pid, end in last["workers_mb"].items():
        start = base["workers_mb"].get(pid)
        peak = max((s["workers_mb"].get(pid) or 0.0) for s in samples)
        workers[pid] = {"rss_at_warm_mb": start, "rss_end_mb": end, "rss_peak_mb": peak,
                        "growth_mb": None if start is None or end is None
                        else round(end - start, 2),
                        # Peak after warm-up minus the warm sample: the growth a leak would show
                        # even when the last sample happens to fall after a free.
                        "peak_growth_mb": None if start is None else round(peak - start, 2)}
    growths = [w["peak_growth_mb"] for w in workers.values() if w["peak_growth_mb"] is not None]
    result["process_backend"] = {
        "episodes": len(rows), "unstable": sum(1 for r in rows if r["unstable"]),
        "wall_s": round(wall, 1), "episodes_per_s": round(len(rows) / wall, 2),
        "parent_rss_start_mb": round(parent_start, 2), "parent_rss_at_warm_mb": base["parent_mb"],
        "parent_rss_end_mb": last["parent_mb"],
        "parent_growth_mb": round(last["parent_mb"] - base["parent_mb"], 2),
        "parent_growth_from_start_mb": round(last["parent_mb"] - parent_start, 2),
        "workers": workers, "max_worker_peak_growth_mb": max(growths) if growths else None,
        "workers_left_after": pool_workers(),
        "samples": samples,
    }
    print(json.dumps({k: v for k, v in result["process_backend"].items() if k != "samples"},
                     indent=1), flush=True)
    # ---------------------------------------------------------------- phase 2
    client0 = fresh_client_id()
    evaluate(EvalConfig(policies=POLICIES, loads="train", episodes=10, workers=1,
                        env_kwargs=ENV_KWARGS), work / "warm", overwrite=True)
    gc.collect()
    rss0 = rss_mb()
    t1 = time.perf_counter()
    rows2 = evaluate(EvalConfig(policies=POLICIES, loads="train", episodes=args.inproc_episodes,
                                workers=1, env_kwargs=ENV_KWARGS), work / "inproc",
                     overwrite=True)
    wall2 = time.perf_counter() - t1
    gc.collect()
    rss1 = rss_mb()
    client1 = fresh_client_id()
    result["in_process"] = {
        "episodes": len(rows2), "wall_s": round(wall2, 1),
        "rss_before_mb": round(rss0, 2), "rss_after_mb": round(rss1, 2),
        "rss_growth_mb": round(rss1 - rss0, 2),
        "pybullet_client_id_before": client0, "pybullet_client_id_after": client1,
        "clients_back_to_baseline": client1 <= client0,
    }
    pb_ok = result["process_backend"]
    result["total_episodes"] = len(rows) + len(rows2) + 2 * 10
    result["pass"] = bool(
        pb_ok["episodes"] >= 2000 and pb_ok["parent_growth_mb"] < 20
        and (pb_ok["max_worker_peak_growth_mb"] or 0.0) < 20
        and result["in_process"]["rss_growth_mb"] < 20 and client1 <= client0)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps(result["in_process"], indent=1))
    print(f"pass: {result['pass']}  ->  {args.out}")
    shutil.rmtree(work, ignore_errors=True)
    return 0 if result["pass"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
