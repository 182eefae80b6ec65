"""Training PPO agents (stable-baselines3) on washenv/SpinCycle-v0.

A run is one (config, seed): ``configs/ppo/<name>.yaml`` holds the env arguments, the
PPO hyperparameters and the schedule; the seed drives the envs, the network's
initialisation and PPO's sampling. A run directory holds:

- ``checkpoint.zip`` + ``checkpoint_vecnormalize.pkl``: the latest state, written
  atomically every ``checkpoint_every`` steps and when the run is interrupted (SIGINT or
  SIGTERM); ``--resume`` continues from it to the same total timesteps;
- ``workers.pids``: while training with ``n_envs > 1``, the env worker processes' pids
  (one a line, in rank order); removed when the run ends. If a worker dies, the
  checkpoint of the last complete rollout is saved and ``washenv train`` exits with 3
  (EXIT_WORKER_DIED), naming the worker; ``--resume`` finishes the run;
- ``best/``: the model with the best validation score, exported weights-only
  (``policy.pt`` + ``model.json``, see agents/ppo.py);
- ``final/``: the same export at the end of the run;
- ``validation.csv``, ``episodes.csv``, ``curves.png`` and TensorBoard logs in ``tb/``;
- ``run.json``: the config as run (its ``total_timesteps`` is the total given, by
  ``--timesteps`` or the file), ``total_timesteps`` (the same) and ``timesteps``, the steps
  actually trained: PPO trains whole rollouts (n_steps * n_envs), so a total that is not
  a multiple of one ends on the next multiple; a total below one rollout is refused.

Validation runs the deterministic policy on the first ``validation.episodes`` loads of
the validation split (fixed draws from the training distribution, never the test set).
"""

from __future__ import annotations

import json
import os
import signal
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

from agents.ppo import ACTIVATIONS, activation_class
from washenv.io import atomic_write_text
from washenv.params import CONFIG_DIR, check_range, config_file, read_yaml_mapping

PPO_CONFIG_DIR = CONFIG_DIR / "ppo"
# PPO hyperparameters a config may set, with their allowed ranges (lo, hi, lo excluded?).
PPO_RANGES: dict[str, tuple[float, float, bool]] = {
    "learning_rate": (0.0, 1.0, True), "gamma": (0.0, 1.0, True),
    "gae_lambda": (0.0, 1.0, False), "clip_range": (0.0, 10.0, True),
    "ent_coef": (0.0, 10.0, False), "vf_coef": (0.0, 10.0, False),
    "max_grad_norm": (0.0, 1e6, True),
}
PPO_INTS = {"n_steps": (2, 10**6), "batch_size": (2, 10**6), "n_epochs": (1, 1000)}
PPO_KEYS = set(PPO_RANGES) | set(PPO_INTS)
SB3_DEFAULT_N_STEPS = 2048  # stable_baselines3.PPO's n_steps when a config sets none


@dataclass(frozen=True)
class TrainConfig:
    """One training configuration (``configs/ppo/<name>.yaml``)."""

    name: str
    env: Mapping[str, Any] = field(default_factory=dict)  # gym.make keyword arguments
    total_timesteps: int = 20_000
    n_envs: int = 2
    normalize_obs: bool = True
    normalize_reward: bool = True
    ppo: Mapping[str, Any] = field(default_factory=dict)
    net_arch: tuple[int, ...] = (64, 64)
    activation: str = "tanh"
    validation_loads: str = "validation"
    validation_episodes: int = 4
    validation_every: int = 5_000  # timesteps
    checkpoint_every: int = 2_000  # timesteps
    # What validation ranks checkpoints by for best/: "return" (the training reward's
    # episode return, higher is better), "j_v" (J_v summed) or "headline" (the headline
    # score), both lower is better; see agents.callbacks.SELECTION.
    select_on: str = "return"

    def __post_init__(self) -> None:
        _check_int("total_timesteps", self.total_timesteps, 1, 10**8)
        _check_int("n_envs", self.n_envs, 1, 64)
        _check_int("validation_episodes", self.validation_episodes, 1, 1000)
        _check_int("validation_every", self.validation_every, 1, 10**8)
        _check_int("checkpoint_every", self.checkpoint_every, 1, 10**8)
        unknown = set(self.ppo) - PPO_KEYS
        if unknown:
            raise ValueError(f"ppo: unknown hyperparameters {sorted(unknown)}; allowed: "
                             f"{sorted(PPO_KEYS)}")
        for key, value in self.ppo.items():
            if key in PPO_INTS:
                _check_int(f"ppo.{key}", value, *PPO_INTS[key])
            else:
                lo, hi, lo_open = PPO_RANGES[key]
                check_range(f"ppo.{key}", value, lo, hi, lo_open=lo_open)
        if not self.net_arch or any(not isinstance(n, int) or not 1 <= n <= 4096
                                    for n in self.net_arch):
            raise ValueError(f"net_arch = {list(self.net_arch)}: a list of layer widths in "
                             "[1, 4096]")
        if self.select_on not in ("return", "j_v", "headline"):
            raise ValueError(f"select_on = {self.select_on!r}: allowed 'return', 'j_v', "
                             "'headline'")
        if self.activation not in ACTIVATIONS:
            raise ValueError(f"activation = {self.activation!r}: allowed {list(ACTIVATIONS)}")
        if "load" in self.env and self.env["load"] in ("test",):
            raise ValueError("env.load = 'test': the test set is held out, never trained on")
        check_total_timesteps(self, self.total_timesteps, "total_timesteps")

    @property
    def rollout_steps(self) -> int:
        """Steps of one PPO rollout, n_steps * n_envs: PPO trains whole rollouts only."""
        return int(self.ppo.get("n_steps", SB3_DEFAULT_N_STEPS)) * self.n_envs

    @classmethod
    def from_yaml(cls, name_or_path: str | Path) -> TrainConfig:
        path = config_file(name_or_path, PPO_CONFIG_DIR, "config")
        data = dict(read_yaml_mapping(path, "PPO config"))
        allowed = {f for f in cls.__dataclass_fields__ if f != "name"}
        unknown = set(data) - allowed
        if unknown:
            raise ValueError(f"{path}: unknown keys {sorted(unknown)}; allowed: {sorted(allowed)}")
        for key in ("env", "ppo"):
            if key in data and not isinstance(data[key], Mapping):
                raise ValueError(f"{path}: {key} = {data[key]!r}: must be a mapping")
        if "net_arch" in data:
            if not isinstance(data["net_arch"], list):
                raise ValueError(f"{path}: net_arch = {data['net_arch']!r}: a list of layer "
                                 "widths in [1, 4096]")
            data["net_arch"] = tuple(data["net_arch"])
        try:
            return cls(name=path.stem, **data)
        except ValueError as exc:  # a wrong type or range (``n_steps: "many"``): name the file
            raise ValueError(f"{path}: {exc}") from None

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["env"], d["ppo"], d["net_arch"] = dict(self.env), dict(self.ppo), list(self.net_arch)
        return d


def check_total_timesteps(config: TrainConfig, total: Any, name: str) -> None:
    """Refuse a total below one rollout (PPO would silently train a whole one)."""
    _check_int(name, total, 1, 10**8)
    n_steps = int(config.ppo.get("n_steps", SB3_DEFAULT_N_STEPS))
    if total < config.rollout_steps:
        raise ValueError(
            f"{name} = {total}: must be at least one PPO rollout, n_steps * n_envs = "
            f"{n_steps} * {config.n_envs} = {config.rollout_steps} steps (PPO trains whole "
            "rollouts: a smaller total would train a whole one anyway); pass --timesteps "
            f">= {config.rollout_steps}")


def _check_int(name: str, value: Any, lo: int, hi: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise ValueError(f"{name} = {value!r}: must be an integer in [{lo}, {hi}]")


# ---------------------------------------------------------------- interruption
class StopFlag:
    """Set by SIGINT/SIGTERM; the training callback stops PPO at the next step."""

    def __init__(self) -> None:
        self.signal: int | None = None

    def __call__(self, signum: int, _frame: Any) -> None:
        self.signal = signum

    def install(self) -> dict[int, Any]:
        return {s: signal.signal(s, self) for s in (signal.SIGINT, signal.SIGTERM)}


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


def _dead_workers(subproc: Any) -> list[str]:
    """``rank N (pid P, exit code C)`` for each dead worker of a SubprocVecEnv (waits up
    to 2 s: a worker whose pipe just broke may not have been reaped yet)."""
    import time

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


def _close_after_worker_death(subproc: Any) -> None:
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


def _load_checkpoint(out: Path, vec: Any) -> tuple[Any, float]:
    """The checkpoint's model (on a VecNormalize over ``vec``) and the wall time so far.

    A truncated or corrupt ``checkpoint.zip``, ``checkpoint_vecnormalize.pkl`` or
    ``run.json`` raises ValueError naming the file and the problem; nothing is written
    before every file has been read, so a failed resume leaves the run as it was.
    """
    import zipfile

    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    checkpoint = out / "checkpoint.zip"
    stats = out / "checkpoint_vecnormalize.pkl"
    hint = "; the run directory is left as it was: restore the file or train afresh"
    try:
        with zipfile.ZipFile(checkpoint) as z:
            bad = z.testzip()
            missing = {"data", "policy.pth"} - set(z.namelist())
        if bad is not None:
            raise zipfile.BadZipFile(f"member {bad!r} fails its CRC check")
        if missing:  # cut inside policy.pth, the inner zip's directory can pass for ours
            raise zipfile.BadZipFile(f"members {sorted(missing)} missing")
    except (OSError, zipfile.BadZipFile, EOFError) as exc:
        raise ValueError(f"--resume: {checkpoint} is not a complete SB3 checkpoint "
                         f"(truncated or corrupt: {type(exc).__name__}: {exc}){hint}") from None
    try:
        venv = VecNormalize.load(str(stats), vec)
    except Exception as exc:  # UnpicklingError, EOFError, AttributeError...: all corrupt
        raise ValueError(f"--resume: {stats} cannot be read (truncated or corrupt: "
                         f"{type(exc).__name__}: {exc}){hint}") from None
    try:
        model = PPO.load(str(checkpoint), env=venv, device="cpu")
    except Exception as exc:
        raise ValueError(f"--resume: {checkpoint} cannot be loaded as an SB3 PPO checkpoint "
                         f"(truncated or corrupt? {type(exc).__name__}: {exc}){hint}") from None
    try:
        previous = json.loads((out / "run.json").read_text())
        wall_before = float(previous.get("wall_s", 0.0))
    except (OSError, UnicodeDecodeError, ValueError, TypeError, AttributeError) as exc:
        raise ValueError(f"--resume: {out / 'run.json'} cannot be read "
                         f"({type(exc).__name__}: {exc}){hint}") from None
    return model, wall_before


# ---------------------------------------------------------------- the run
def make_env(env_kwargs: Mapping[str, Any]) -> Any:
    """The training env: gym.make's kwargs; no TimeLimit unless the config names one (the
    env truncates at its profile's end, whatever its control period)."""
    import gymnasium as gym

    return gym.make("washenv:washenv/SpinCycle-v0", **{"max_episode_steps": -1,
                                                        **dict(env_kwargs)})


def make_env_fn(env_kwargs: Mapping[str, Any], rank: int, seed: int) -> Callable[[], Any]:
    def thunk() -> Any:
        import multiprocessing

        if multiprocessing.parent_process() is not None:
            # An env worker: Ctrl-C reaches the whole process group, but only the trainer
            # should react (checkpoint, then close the workers).
            signal.signal(signal.SIGINT, signal.SIG_IGN)

        env = make_env(env_kwargs)
        env.reset(seed=seed + 1000 * rank)
        env.action_space.seed(seed + 1000 * rank)
        return env

    return thunk


def train(config: TrainConfig, seed: int, out: Path, *, resume: bool = False,
          total_timesteps: int | None = None, progress: bool = True,
          stop: StopFlag | None = None) -> dict[str, Any]:
    """Train one run; returns its summary (also in ``out/run.json``).

    Interrupted by ``stop`` (a signal), it saves a checkpoint and returns with
    ``summary["interrupted"]`` set; rerun with ``resume=True`` to finish.

    If an env worker process dies (``SubprocVecEnv`` raises EOFError, BrokenPipeError or
    ConnectionResetError), the checkpoint of the last complete rollout is saved (the
    weights as last trained, the normalisation statistics as they were at that rollout
    boundary, the partial rollout's steps and episodes dropped), run.json records
    ``interrupted`` and ``worker_died``, and :class:`EnvWorkerDied` is raised naming the
    worker; ``resume=True`` then reaches the same total. While the workers run, their
    pids are in ``out/workers.pids`` (one a line, in rank order; removed at the end).

    With ``resume=True`` a truncated or corrupt checkpoint raises ValueError naming the
    file before anything in ``out`` is written.
    """
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import (
        DummyVecEnv,
        SubprocVecEnv,
        VecEnv,
        VecMonitor,
        VecNormalize,
    )

    from agents.callbacks import TrainingCallback

    out = Path(out)
    total = total_timesteps if total_timesteps is not None else config.total_timesteps
    check_total_timesteps(config, total, "--timesteps" if total_timesteps is not None
                          else "total_timesteps")
    # run.json and the exports record the total this run was given, not the file's.
    config = replace(config, total_timesteps=total)
    checkpoint = out / "checkpoint.zip"
    if resume and not checkpoint.exists():
        raise ValueError(f"--resume: no checkpoint in {out}")
    if not resume and out.exists() and any(out.iterdir()):
        raise ValueError(f"--out {out}: exists and is not empty; pass --resume to continue "
                         "or choose another directory")
    out.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(1)  # the envs own the cores; PPO's small MLP does not need them

    env_fns = [make_env_fn(config.env, rank, seed) for rank in range(config.n_envs)]
    subproc = (SubprocVecEnv(env_fns, start_method="spawn") if config.n_envs > 1
               else None)
    vec: VecEnv = VecMonitor(subproc if subproc is not None else DummyVecEnv(env_fns))
    vec.seed(seed)
    stop = stop or StopFlag()
    pids_file = out / WORKER_PIDS
    try:
        if resume:
            model, wall_before = _load_checkpoint(out, vec)
        else:
            venv = VecNormalize(vec, norm_obs=config.normalize_obs,
                                norm_reward=config.normalize_reward,
                                gamma=float(config.ppo.get("gamma", 0.99)))
            activation = activation_class(config.activation)
            model = PPO("MlpPolicy", venv, seed=seed, device="cpu", verbose=0,
                        tensorboard_log=str(out / "tb"),
                        policy_kwargs={"net_arch": list(config.net_arch),
                                       "activation_fn": activation},
                        **dict(config.ppo))
            wall_before = 0.0
        callback = TrainingCallback(config, seed, out, total, stop, progress=progress,
                                    wall_before=wall_before)
        callback.mark_rollout_boundary(model)
        if subproc is not None:
            atomic_write_text(pids_file, "".join(f"{p.pid}\n" for p in subproc.processes))
        remaining = total - model.num_timesteps
        if remaining > 0:
            try:
                model.learn(remaining, callback=callback, reset_num_timesteps=False,
                            tb_log_name="ppo")
            except PIPE_ERRORS as exc:
                dead = _dead_workers(subproc) if subproc is not None else []
                if not dead:
                    raise
                _close_after_worker_death(subproc)
                callback.aborted = True  # the rollout in progress is dropped
                callback.save_checkpoint(model)
                message = (f"{', '.join(dead)} died during training "
                           f"({type(exc).__name__} from SubprocVecEnv); checkpoint of the "
                           f"last complete rollout ({model.num_timesteps} of {total} steps) "
                           f"saved in {out}; rerun with --resume to finish")
                summary = callback.write_summary(model, interrupted=True,
                                                 worker_died=", ".join(dead))
                callback.close()
                raise EnvWorkerDied(message, summary) from None
        callback.learn_returned(model)
        callback.save_checkpoint(model)
        interrupted = stop.signal is not None and model.num_timesteps < total
        if not interrupted:
            validated = [r["timesteps"] for r in callback.validation]
            if not validated or validated[-1] < model.num_timesteps:
                callback.validate()  # the final policy competes for "best" too
            callback.export(model, out / "final")
            if not (out / "best" / "policy.pt").exists():
                callback.export(model, out / "best")
        summary = callback.write_summary(model, interrupted=interrupted)
        callback.close()
        return summary
    finally:
        pids_file.unlink(missing_ok=True)
        vec.close()


def run_dir(base: Path, config: TrainConfig, seed: int) -> Path:
    return Path(base) / config.name / f"seed{seed}"


def train_sweep_on_ray(config: TrainConfig, seeds: list[int], base: Path, *,
                       ray_address: str | None, resume: bool = False,
                       total_timesteps: int | None = None) -> list[dict[str, Any]]:
    """One Ray task per seed, each with ``n_envs`` CPUs; returns the run summaries."""
    from washenv.evaluation.harness import connect_ray

    if total_timesteps is not None:  # refused here, not in every task
        check_total_timesteps(config, total_timesteps, "--timesteps")
    ray = connect_ray(ray_address, os.cpu_count())

    def one(seed: int) -> dict[str, Any]:
        return train(config, seed, run_dir(base, config, seed), resume=resume,
                     total_timesteps=total_timesteps, progress=False)

    remote = ray.remote(num_cpus=config.n_envs, max_retries=0)(one)
    return list(ray.get([remote.remote(s) for s in seeds]))


def ship(run: Path, models: Path, name: str | None = None) -> Path:
    """Copy a finished run's best export to ``models/NAME`` with its curves.

    model.json gains the run's totals (timesteps, training wall time); the result loads
    as ``ppo:models/NAME``.
    """
    import shutil

    from agents.callbacks import replace_dir

    run = Path(run)
    try:
        summary = json.loads((run / "run.json").read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{run}: not a training run directory ({exc})") from None
    if not summary.get("finished"):
        raise ValueError(f"{run}: the run has not finished; resume it first")
    name = name or f"ppo-{summary['config']['name']}-seed{summary['seed']}"
    models = Path(models)
    models.mkdir(parents=True, exist_ok=True)
    tmp = models / f".{name}.tmp"
    if tmp.exists():
        shutil.rmtree(tmp)
    shutil.copytree(run / "best", tmp)
    for extra in ("curves.png", "validation.csv"):
        shutil.copy2(run / extra, tmp / extra)
    meta = json.loads((tmp / "model.json").read_text())
    meta["run"] = {"timesteps": summary["timesteps"], "train_wall_s": summary["wall_s"],
                   "selected": f"best validation {summary['config'].get('select_on', 'return')}"}
    (tmp / "model.json").write_text(json.dumps(meta, indent=2) + "\n")
    final = models / name
    replace_dir(tmp, final)
    return final
