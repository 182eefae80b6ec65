"""``washenv bench``: the env's throughput against PyBullet's own stepping cost.

All figures come from one run on one machine, so their ratios are meaningful even on a
shared machine whose absolute times drift. Every measurement runs the default env
(``gym.make("washenv/SpinCycle-v0")``: 1 ms physics, full suspension, IMU) holding damper
level 0, after one warm-up reset so that the compiled kernels are loaded.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager, nullcontext
from dataclasses import asdict, dataclass
from multiprocessing import get_context
from pathlib import Path
from typing import Any

IMPORT_SCRIPT = (
    "import sys, time; t = time.perf_counter(); import washenv; "
    "print(time.perf_counter() - t, 'torch' in sys.modules, 'pybullet' in sys.modules)"
)


@dataclass(frozen=True)
class BenchConfig:
    sim_seconds: float = 20.0  # simulated time per throughput measurement
    resets: int = 1000  # resets for the reset time and the RSS growth
    workers: int = 2

    def __post_init__(self) -> None:
        if not 1.0 <= self.sim_seconds <= 600.0:
            raise ValueError(f"sim_seconds = {self.sim_seconds}: allowed 1 to 600 s")
        if not 10 <= self.resets <= 100_000:
            raise ValueError(f"resets = {self.resets}: allowed 10 to 100000")
        if not 1 <= self.workers <= 64:
            raise ValueError(f"workers = {self.workers}: allowed 1 to 64")


def rss_mb() -> float:
    """Resident set size of this process (MB), from /proc (Linux)."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def _make_env(**kwargs: Any):
    import gymnasium as gym

    import washenv  # noqa: F401  (registers the env)

    return gym.make("washenv/SpinCycle-v0", **kwargs)


@contextmanager
def _timed_step_simulation(total: list[float]):
    """Accumulate the wall time spent inside ``pybullet.stepSimulation``.

    The plant binds the function when ``advance`` starts, so patching the module
    attribute for the duration of a run times exactly the calls that run made.
    """
    import pybullet as pb

    real = pb.stepSimulation

    def timed(*args: Any, **kwargs: Any) -> Any:
        t0 = time.perf_counter()
        try:
            return real(*args, **kwargs)
        finally:
            total[0] += time.perf_counter() - t0

    pb.stepSimulation = timed
    try:
        yield
    finally:
        pb.stepSimulation = real


def run_env(sim_seconds: float, *, time_steps: bool = False, **env_kwargs: Any) -> dict:
    """Run the env for ``sim_seconds`` simulated seconds (episodes back to back)."""
    env = _make_env(**env_kwargs)
    try:
        env.reset(seed=0)
        plant = env.unwrapped.plant
        physics_steps = agent_steps = 0
        step_time = [0.0]
        episode = 0
        wall = 0.0
        while physics_steps * plant.dt < sim_seconds:
            t0 = time.perf_counter()
            with _timed_step_simulation(step_time) if time_steps else nullcontext():
                steps0 = plant.step_count
                _, _, terminated, truncated, _ = env.step(0)
                physics_steps += plant.step_count - steps0
            agent_steps += 1
            wall += time.perf_counter() - t0
            if terminated or truncated:
                episode += 1
                env.reset(seed=episode)
                plant = env.unwrapped.plant
        result = {"physics_steps": physics_steps, "agent_steps": agent_steps, "wall_s": wall,
                  "dt": plant.dt}
        if time_steps:
            result["step_simulation_s"] = step_time[0]
        return result
    finally:
        env.close()


def bare_step_us(n: int = 5000) -> float:
    """``stepSimulation`` alone on the default world, just after reset (us a step)."""
    import pybullet as pb

    env = _make_env()
    try:
        env.reset(seed=0)
        client = env.unwrapped.plant.client
        for _ in range(200):  # warm caches
            pb.stepSimulation(physicsClientId=client)
        t0 = time.perf_counter()
        for _ in range(n):
            pb.stepSimulation(physicsClientId=client)
        return (time.perf_counter() - t0) / n * 1e6
    finally:
        env.close()


def reset_figures(resets: int) -> dict:
    """Reset time with the same load (state restore) and a new load (world rebuild),
    and the process RSS before and after ``resets`` resets."""
    from washenv.loads import LoadSpec, UnbalanceLump

    env = _make_env()
    try:
        env.reset(seed=0)
        rss_start = rss_mb()
        t0 = time.perf_counter()
        for i in range(resets):
            env.reset(seed=i)
        same = (time.perf_counter() - t0) / resets
        rss_end = rss_mb()
        rebuild = []
        for i in range(3):
            load = LoadSpec(lumps=(UnbalanceLump(mass=0.3 + 0.1 * i),))
            t0 = time.perf_counter()
            env.reset(seed=i, options={"load": load})
            rebuild.append(time.perf_counter() - t0)
        return {"reset_same_load_ms": 1e3 * same, "reset_new_load_ms": 1e3 * min(rebuild),
                "rss_env_mb": rss_start, "rss_growth_mb": rss_end - rss_start,
                "resets": resets}
    finally:
        env.close()


def _worker(sim_seconds: float) -> dict:
    run_env(1.0)  # warm-up: kernels loaded, first world built
    return run_env(sim_seconds)


def parallel_throughput(workers: int, sim_seconds: float) -> float:
    """Physics steps/s summed over ``workers`` processes running at once."""
    with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
        results = list(pool.map(_worker, [sim_seconds] * workers))
    return sum(r["physics_steps"] for r in results) / max(r["wall_s"] for r in results)


def import_time() -> dict:
    out = subprocess.run([sys.executable, "-c", IMPORT_SCRIPT], check=True,
                         capture_output=True, text=True).stdout.split()
    return {"import_s": float(out[0]), "import_pulls_torch": out[1] == "True",
            "import_pulls_pybullet": out[2] == "True"}


def run_benchmark(config: BenchConfig, log: Callable[[str], None] = print) -> dict:
    figures: dict[str, Any] = {"config": asdict(config), "python": sys.version.split()[0],
                               "cpus": os.cpu_count()}
    log("import washenv ...")
    figures.update(import_time())
    log("bare stepSimulation ...")
    _worker(1.0)  # load the compiled kernels in this process before timing anything
    figures["bare_step_us"] = bare_step_us()
    log(f"full env, {config.sim_seconds:g} s simulated ...")
    full = run_env(config.sim_seconds)
    steps = full["physics_steps"]
    figures["full_step_us"] = full["wall_s"] / steps * 1e6
    # A second run with stepSimulation timed (the timer's own overhead stays out of the
    # figures above): how much of the step PyBullet itself takes inside the loop.
    timed = run_env(config.sim_seconds, time_steps=True)
    figures["in_loop_step_simulation_us"] = (timed["step_simulation_s"]
                                             / timed["physics_steps"] * 1e6)
    figures["full_over_bare"] = figures["full_step_us"] / figures["bare_step_us"]
    figures["real_time_factor"] = steps * full["dt"] / full["wall_s"]
    figures["physics_steps_per_s"] = steps / full["wall_s"]
    figures["agent_steps_per_s_paper_0.6s"] = full["agent_steps"] / full["wall_s"]
    rl = run_env(config.sim_seconds, config="rl")
    figures["agent_steps_per_s_rl_0.1s"] = rl["agent_steps"] / rl["wall_s"]
    log(f"{config.resets} resets ...")
    figures.update(reset_figures(config.resets))
    log(f"1 and {config.workers} worker processes ...")
    one = parallel_throughput(1, config.sim_seconds)
    many = parallel_throughput(config.workers, config.sim_seconds)
    figures["workers_1_steps_per_s"] = one
    figures[f"workers_{config.workers}_steps_per_s"] = many
    figures["worker_scaling"] = many / one
    return figures


TARGETS = {  # issue 5's targets: (figure, comparison, bound)
    "full_over_bare": ("<=", 1.5),
    "real_time_factor": (">=", 60.0),
    "reset_same_load_ms": ("<=", 5.0),
    "worker_scaling": (">=", 1.7),
    "rss_env_mb": ("<=", 300.0),
    "rss_growth_mb": ("<", 10.0),
    "import_s": ("<=", 0.5),
}


def format_figures(f: dict) -> str:
    w = f["config"]["workers"]
    rows = [
        ("import washenv", f"{f['import_s']:.3f} s (torch imported: {f['import_pulls_torch']}, "
                           f"pybullet: {f['import_pulls_pybullet']})"),
        ("bare stepSimulation", f"{f['bare_step_us']:.1f} us/step"),
        ("stepSimulation inside the env loop", f"{f['in_loop_step_simulation_us']:.1f} us/step"),
        ("full env", f"{f['full_step_us']:.1f} us/physics step"),
        ("full / bare", f"{f['full_over_bare']:.2f}x"),
        ("real-time factor", f"{f['real_time_factor']:.1f}x "
                             f"({f['physics_steps_per_s']:,.0f} physics steps/s)"),
        ("agent steps/s", f"{f['agent_steps_per_s_paper_0.6s']:.1f} (paper, 0.6 s), "
                          f"{f['agent_steps_per_s_rl_0.1s']:.1f} (rl, 0.1 s)"),
        ("reset, same load", f"{f['reset_same_load_ms']:.2f} ms"),
        ("reset, new load (rebuild + settle)", f"{f['reset_new_load_ms']:.0f} ms"),
        ("RSS, process with one env", f"{f['rss_env_mb']:.0f} MB"),
        (f"RSS growth over {f['resets']} resets", f"{f['rss_growth_mb']:+.2f} MB"),
        ("throughput, 1 worker", f"{f['workers_1_steps_per_s']:,.0f} physics steps/s"),
        (f"throughput, {w} workers", f"{f[f'workers_{w}_steps_per_s']:,.0f} physics steps/s "
                                     f"({f['worker_scaling']:.2f}x)"),
    ]
    width = max(len(r[0]) for r in rows)
    lines = [f"{name:<{width}}  {value}" for name, value in rows]
    lines.append("")
    lines.append("targets (issue 5):")
    for key, (op, bound) in TARGETS.items():
        value = f[key]
        ok = value <= bound if op == "<=" else value >= bound if op == ">=" else value < bound
        lines.append(f"  {key:<20} {value:10.3f} {op} {bound:<6g} {'met' if ok else 'NOT met'}")
    return "\n".join(lines)


def write_json(figures: dict, path: Path) -> None:
    from washenv.io import atomic_write_text

    atomic_write_text(path, json.dumps(figures, indent=2, sort_keys=True) + "\n")
