"""What the callbacks of one run share: the run's identity and clock, the rows of its
two logs, and the last rollout boundary (the only point a checkpoint is consistent with).

Each callback of :mod:`washenv_agents.training.callbacks` reads and writes this one object, never
another callback. A resumed run starts from the logs on disk.
"""

from __future__ import annotations

import copy
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from washenv.io import read_float_csv

if TYPE_CHECKING:
    from washenv_agents.training.train_config import TrainConfig

EPISODE_LOG_COLUMNS = ("timesteps", "return", "length")
VALIDATION_COLUMNS = ("timesteps", "return", "j_v_sum", "headline", "wall_s")


class RunState:
    """One run's shared record (mutated in place by the callbacks and by ``train``)."""

    def __init__(self, config: TrainConfig, seed: int, out: Path, total: int, *,
                 wall_before: float = 0.0) -> None:
        self.config = config
        self.seed = seed
        self.out = Path(out)
        self.total = total
        self.wall_before = wall_before
        self.t_start = time.perf_counter()
        self.validation = read_float_csv(self.out / "validation.csv")
        for row in self.validation:  # a run resumed from before the headline column
            row.setdefault("headline", float("nan"))
        self.episodes = read_float_csv(self.out / "episodes.csv")
        self.rollout_boundary = 0
        self.boundary_stats: tuple[Any, Any] | None = None  # VecNormalize obs_rms, ret_rms
        # Set when PPO was stopped inside a rollout (a signal, a dead worker): that
        # partial rollout is dropped from the checkpoint.
        self.aborted = False

    @property
    def wall_s(self) -> float:
        return self.wall_before + time.perf_counter() - self.t_start

    def mark_rollout_boundary(self, model: Any) -> None:
        """Record a consistent point: the steps trained on and the normalisation stats."""
        self.rollout_boundary = model.num_timesteps
        venv = model.get_vec_normalize_env()
        self.boundary_stats = (None if venv is None else
                               (copy.deepcopy(venv.obs_rms), copy.deepcopy(venv.ret_rms)))

    def learn_returned(self, model: Any) -> None:
        """After ``learn``: unless a rollout was aborted, every counted step was trained on."""
        if not self.aborted:
            self.rollout_boundary = model.num_timesteps
