"""``washenv bench``: the env's throughput against the physics engine's own cost.

All figures come from one run on one machine, labelled with its CPU model and the date,
so their ratios are meaningful even on a shared machine whose absolute times drift, and
figures from different machines are never compared unlabelled. Every measurement runs
the default env (``gym.make("washenv/SpinCycle-v0")``: 1 ms physics, full suspension,
bump stop, IMU) holding damper level 0, after a warm-up so that the compiled code is
loaded.

The reference for the step's overhead is ``engine_step_us``: the time of Bullet's step
command alone, measured inside the compiled loop itself (a monotonic clock read around
the one C call, on the same world in the same state), so ``full_over_engine`` is the
cost of everything else the env does per physics step (force laws, bump stop, motor,
state and contact reads, ground truth, IMU, the Gymnasium step). The interpreted loop
(pybullet's Python API) is measured in the same run for the speed-up.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager, nullcontext
from dataclasses import asdict, dataclass
from multiprocessing import get_context
from typing import Any

from washenv import ENV_ID as SPIN_CYCLE_ID
from washenv import SPIN_CONTROL_ID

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


#: SpinControl's bench load: spin-validation's lightest (it never walks under `full`, so
#: every episode runs its whole budget).
SPIN_BENCH_LOAD = "spin-validation-02"


def rss_mb() -> float:
    """Resident set size of this process (MB), from /proc (Linux)."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def _make_env(env_id: str = SPIN_CYCLE_ID, **kwargs: Any):
    import gymnasium as gym

    import washenv  # noqa: F401  (registers the env)

    return gym.make(env_id, **{"max_episode_steps": -1, **kwargs})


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


def _start_engine_clock(plant: Any) -> None:
    from washenv.plant.stepper import clock_gettime_address

    if plant.loop is not None:
        plant.loop.time_engine(clock_gettime_address())


def run_env(sim_seconds: float, *, time_steps: bool = False, step_loop: str = "compiled",
            state_stream: bool = True, env_id: str = SPIN_CYCLE_ID,
            **env_kwargs: Any) -> dict:
    """Run the env for ``sim_seconds`` simulated seconds (episodes back to back).

    ``time_steps``: also time the engine's step command alone (in the compiled loop
    with a C clock around the call; in the interpreted loop by wrapping
    ``pybullet.stepSimulation``). ``state_stream=False``: the compiled loop takes the
    C API's processed answers (capi.stream_layout), for the bench's comparison.
    ``env_id`` SpinControl-v1 runs its ``full`` baseline's action (softest level, the
    1,400 rpm set-point) on :data:`SPIN_BENCH_LOAD`.
    """
    from unittest.mock import patch

    from washenv.plant.plant import STEP_LOOP_ENV, STREAM_ENV

    # For the whole run: the env builds its plant in reset, and again for each new load.
    with patch.dict(os.environ, {STEP_LOOP_ENV: step_loop,
                                 STREAM_ENV: "1" if state_stream else "0"}):
        return _run_env(sim_seconds, time_steps, env_id, env_kwargs)


def _run_env(sim_seconds: float, time_steps: bool, env_id: str,
             env_kwargs: dict[str, Any]) -> dict:
    import numpy as np

    env = _make_env(env_id, **env_kwargs)
    spin = env_id == SPIN_CONTROL_ID
    action = np.array([11, env.unwrapped.drum_commands.index("to:1400")]) if spin else 0
    options = {"load": _spin_bench_load()} if spin else None
    try:
        env.reset(seed=0, options=options)
        plant = env.unwrapped.plant
        if time_steps:
            _start_engine_clock(plant)
        physics_steps = agent_steps = 0
        step_time = [0.0]
        engine_ns = 0.0
        episode = 0
        wall = 0.0
        python_timer = time_steps and plant.step_loop == "python"
        while physics_steps * plant.dt < sim_seconds:
            t0 = time.perf_counter()
            with _timed_step_simulation(step_time) if python_timer else nullcontext():
                steps0 = plant.step_count
                _, _, terminated, truncated, _ = env.step(action)
                physics_steps += plant.step_count - steps0
            agent_steps += 1
            wall += time.perf_counter() - t0
            if terminated or truncated:
                episode += 1
                if time_steps and plant.step_loop == "compiled":
                    engine_ns += plant.loop.engine_time_ns
                env.reset(seed=episode, options=options)
                plant = env.unwrapped.plant
                if time_steps:
                    _start_engine_clock(plant)
        if time_steps and plant.step_loop == "compiled":
            engine_ns += plant.loop.engine_time_ns
            step_time[0] = engine_ns * 1e-9
        result = {"physics_steps": physics_steps, "agent_steps": agent_steps, "wall_s": wall,
                  "dt": plant.dt, "step_loop": plant.step_loop,
                  "state_reads": plant.state_reads}
        if time_steps:
            result["step_simulation_s"] = step_time[0]
        return result
    finally:
        env.close()


def _spin_bench_load() -> Any:
    from washenv.loads import load_set

    return next(ld for ld in load_set("spin-validation").loads if ld.name == SPIN_BENCH_LOAD)


def episode_seconds(env_id: str, episodes: int = 3) -> float:
    """Wall seconds of one whole episode, its reset included (same load: no rebuild;
    SpinControl's warm-up is in its reset): SpinCycle holding level 0 through its ramp,
    SpinControl `full`'s action on :data:`SPIN_BENCH_LOAD`. The fastest of ``episodes``."""
    import numpy as np

    env = _make_env(env_id)
    spin = env_id == SPIN_CONTROL_ID
    action = np.array([11, env.unwrapped.drum_commands.index("to:1400")]) if spin else 0
    options = {"load": _spin_bench_load()} if spin else None
    best = float("inf")
    try:
        env.reset(seed=0, options=options)  # the world built before the clock starts
        for episode in range(episodes):
            t0 = time.perf_counter()
            env.reset(seed=episode, options=options)
            while True:
                _, _, terminated, truncated, _ = env.step(action)
                if terminated or truncated:
                    break
            best = min(best, time.perf_counter() - t0)
        return best
    finally:
        env.close()


def cpu_model() -> str:
    """The CPU's model name (Linux /proc/cpuinfo), else the platform's processor."""
    import platform

    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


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
    import datetime

    figures: dict[str, Any] = {
        "config": asdict(config), "python": sys.version.split()[0], "cpus": os.cpu_count(),
        "cpu_model": cpu_model(),
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")}
    log("import washenv ...")
    figures.update(import_time())
    _worker(1.0)  # load the compiled code in this process before timing anything
    log(f"full env, {config.sim_seconds:g} s simulated ...")
    full = run_env(config.sim_seconds)
    steps = full["physics_steps"]
    figures["step_loop"] = full["step_loop"]
    figures["state_reads"] = full["state_reads"]
    figures["full_step_us"] = full["wall_s"] / steps * 1e6
    # A second run with the engine step timed (the clock's own cost stays out of the
    # figures above): how much of the step the engine itself takes inside the loop.
    timed = run_env(config.sim_seconds, time_steps=True)
    figures["engine_step_us"] = timed["step_simulation_s"] / timed["physics_steps"] * 1e6
    # The ratio from that one run (both times from the same steps), so machine drift
    # between runs cannot enter it; the clock reads add about 0.05 us a step.
    figures["full_over_engine"] = timed["wall_s"] / timed["step_simulation_s"]
    log("the same env on the interpreted loop ...")
    interpreted = run_env(config.sim_seconds, step_loop="python")
    figures["python_loop_step_us"] = interpreted["wall_s"] / interpreted["physics_steps"] * 1e6
    figures["compiled_speedup"] = figures["python_loop_step_us"] / figures["full_step_us"]
    # Where the compiled loop is unavailable (its warning says why) there is nothing to
    # compare: the figures say step_loop "python" and have no processed run.
    if full["step_loop"] == "compiled":
        log("the compiled loop on the C API's processed state answers ...")
        processed = run_env(config.sim_seconds, state_stream=False)
        if processed["state_reads"] != "processed":
            raise RuntimeError("the bench's processed run read states as "
                               f"{processed['state_reads']!r}, not 'processed'")
        figures["processed_reads_step_us"] = (processed["wall_s"] / processed["physics_steps"]
                                              * 1e6)
        figures["stream_speedup"] = figures["processed_reads_step_us"] / figures["full_step_us"]
    figures["real_time_factor"] = steps * full["dt"] / full["wall_s"]
    figures["physics_steps_per_s"] = steps / full["wall_s"]
    figures["agent_steps_per_s_paper_0.6s"] = full["agent_steps"] / full["wall_s"]
    rl = run_env(config.sim_seconds, config="rl")
    figures["agent_steps_per_s_rl_0.1s"] = rl["agent_steps"] / rl["wall_s"]
    log("SpinControl-v1 (full: straight to 1,400 rpm, softest dampers) ...")
    spin = run_env(config.sim_seconds, time_steps=True, env_id=SPIN_CONTROL_ID)
    figures["spin_step_us"] = spin["wall_s"] / spin["physics_steps"] * 1e6
    figures["spin_engine_step_us"] = spin["step_simulation_s"] / spin["physics_steps"] * 1e6
    figures["spin_full_over_engine"] = spin["wall_s"] / spin["step_simulation_s"]
    # SpinControl's multibody against SpinCycle's, engine step against engine step.
    figures["spin_engine_over_cycle_engine"] = (figures["spin_engine_step_us"]
                                                / figures["engine_step_us"])
    # A whole episode of each, resets included, in this run: SpinControl's 60 s budget
    # (and its 1.5 s warm-up) against SpinCycle's 60 s ramp.
    log("a whole episode of each ...")
    figures["spin_episode_s"] = episode_seconds(SPIN_CONTROL_ID)
    figures["cycle_episode_s"] = episode_seconds(SPIN_CYCLE_ID)
    figures["spin_episode_over_cycle"] = figures["spin_episode_s"] / figures["cycle_episode_s"]
    log(f"{config.resets} resets ...")
    figures.update(reset_figures(config.resets))
    log(f"1 and {config.workers} worker processes ...")
    one = parallel_throughput(1, config.sim_seconds)
    many = parallel_throughput(config.workers, config.sim_seconds)
    figures["workers_1_steps_per_s"] = one
    figures[f"workers_{config.workers}_steps_per_s"] = many
    figures["worker_scaling"] = many / one
    return figures
