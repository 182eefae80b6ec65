"""A sweep of seeds of one config as Ray tasks, each a whole run (:func:`train`)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from washenv_agents.training.run import run_dir, train
from washenv_agents.training.train_config import TrainConfig, check_total_timesteps


def train_sweep_on_ray(config: TrainConfig, seeds: list[int], base: Path, *,
                       ray_address: str | None, resume: bool = False,
                       total_timesteps: int | None = None) -> list[dict[str, Any]]:
    """One Ray task per seed, each with ``n_envs`` CPUs; returns the run summaries."""
    from washenv.evaluation.run.execution import connect_ray

    if total_timesteps is not None:  # refused here, not in every task
        check_total_timesteps(config, total_timesteps, "--timesteps")
    ray = connect_ray(ray_address, os.cpu_count())

    def one(seed: int) -> dict[str, Any]:
        return train(config, seed, run_dir(base, config, seed), resume=resume,
                     total_timesteps=total_timesteps, progress=False)

    remote = ray.remote(num_cpus=config.n_envs, max_retries=0)(one)
    return list(ray.get([remote.remote(s) for s in seeds]))
