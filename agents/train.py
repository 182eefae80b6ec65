"""Training PPO agents (stable-baselines3) on washenv/SpinCycle-v0.

A run is one (config, seed): ``configs/ppo/<name>.yaml`` holds the env arguments, the
PPO hyperparameters and the schedule; the seed drives the envs, the network's
initialisation and PPO's sampling. A run directory holds:

- ``checkpoint.zip`` + ``checkpoint_vecnormalize.pkl``: the latest state, written
  atomically every ``checkpoint_every`` steps and when the run is interrupted (SIGINT or
  SIGTERM); ``--resume`` continues from it to the same total timesteps;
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
        if "net_arch" in data:
            data["net_arch"] = tuple(data["net_arch"])
        return cls(name=path.stem, **data)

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
    vec: VecEnv = (SubprocVecEnv(env_fns, start_method="spawn") if config.n_envs > 1
                   else DummyVecEnv(env_fns))
    vec = VecMonitor(vec)
    vec.seed(seed)
    stop = stop or StopFlag()
    try:
        if resume:
            venv = VecNormalize.load(str(out / "checkpoint_vecnormalize.pkl"), vec)
            model = PPO.load(str(checkpoint), env=venv, device="cpu")
            previous = json.loads((out / "run.json").read_text())
            wall_before = float(previous.get("wall_s", 0.0))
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
        remaining = total - model.num_timesteps
        if remaining > 0:
            model.learn(remaining, callback=callback, reset_num_timesteps=False,
                        tb_log_name="ppo")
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
                   "selected": "best validation return"}
    (tmp / "model.json").write_text(json.dumps(meta, indent=2) + "\n")
    final = models / name
    replace_dir(tmp, final)
    return final
