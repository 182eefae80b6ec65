"""The training callbacks, one job each, composed as SB3 composes ``EvalCallback``,
``CheckpointCallback`` and ``callback_on_new_best``: :class:`RunCallbacks` is the
``CallbackList`` of one run.

They share one :class:`~washenv_agents.training.state.RunState` and never reach into each other.
On every step, in this order: the progress bar, the episode log, the stop flag. At every
rollout start (the only point where the weights are trained on exactly the steps counted,
so a checkpoint there is consistent and a resumed run ends on the same total): the
boundary is recorded, then the validation runs if due (exporting ``best/`` on a new
best), then the checkpoint is saved if due.
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback, CallbackList, EventCallback

from washenv.io import atomic_write_text, rows_to_csv
from washenv_agents.training.checkpoint import save_checkpoint
from washenv_agents.training.interruption import StopFlag
from washenv_agents.training.records import export_model
from washenv_agents.training.state import VALIDATION_COLUMNS, RunState
from washenv_agents.training.train_envs import make_env
from washenv_agents.training.validation import is_new_best, validation_row


class Every:
    """A schedule of every ``every`` steps on the grid of multiples of ``every`` (a resumed
    run keeps the grid), checked at rollout starts."""

    def __init__(self, every: int) -> None:
        self.every = every
        self.next = 0

    def start(self, n: int) -> None:
        self.next = (n // self.every + 1) * self.every

    def due(self, n: int) -> bool:
        """Whether the action is due at ``n`` steps (then the next one is scheduled)."""
        if n < self.next:
            return False
        self.next += self.every
        return True


class RunCallback(BaseCallback):
    """A callback of one run: it holds the run's shared state and, unless it says
    otherwise, lets training go on at every step."""

    def __init__(self, state: RunState) -> None:
        super().__init__()
        self.state = state

    def _on_step(self) -> bool:
        return True


class RolloutBoundary(RunCallback):
    """Records each rollout boundary (steps, normalisation statistics) in the state."""

    def _on_training_start(self) -> None:
        self.state.mark_rollout_boundary(self.model)

    def _on_rollout_start(self) -> None:
        self.state.mark_rollout_boundary(self.model)


class ProgressBar(RunCallback):
    """A tqdm bar of the steps towards the run's total."""

    bar: Any = None

    def _on_training_start(self) -> None:
        from tqdm import tqdm

        # In a log file (not a terminal) one line every 30 s is enough.
        self.bar = tqdm(total=self.state.total, initial=self.model.num_timesteps,
                        unit="step", desc=f"{self.state.config.name} seed {self.state.seed}",
                        mininterval=0.5 if sys.stderr.isatty() else 30.0)

    def _on_step(self) -> bool:
        if self.bar is not None:
            self.bar.update(self.model.num_timesteps - self.bar.n)
        return True

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


class EpisodeLog(RunCallback):
    """Each finished training episode (VecMonitor's record) into the state's episode log."""

    def _on_step(self) -> bool:
        n = self.model.num_timesteps
        for info in self.locals.get("infos", []):
            ep = info.get("episode")
            if ep is not None and "r" in ep:  # VecMonitor's episode record (r, l, t)
                self.state.episodes.append({"timesteps": n, "return": float(ep["r"]),
                                            "length": int(ep["l"])})
        return True


class StopOnSignal(RunCallback):
    """Stops PPO at the next step once a signal set the flag; PPO drops the rollout in
    progress, which the state records as aborted."""

    def __init__(self, state: RunState, stop: StopFlag) -> None:
        super().__init__(state)
        self.stop = stop

    def _on_step(self) -> bool:
        if self.stop.signal is not None:
            self.state.aborted = True
            return False
        return True


class ExportBest(RunCallback):
    """``callback_on_new_best`` of :class:`Validation`: exports the model to ``best/``."""

    def _on_step(self) -> bool:
        export_model(self.state, self.model, self.state.out / "best")
        return True


class Validation(EventCallback):
    """Every ``validation_every`` steps: a validation.csv row, its TensorBoard scalars,
    and the new-best callback when it ranks first on ``select_on``."""

    def __init__(self, state: RunState, callback_on_new_best: BaseCallback | None = None
                 ) -> None:
        super().__init__(callback_on_new_best)
        self.state = state
        self.schedule = Every(state.config.validation_every)
        self._env: Any = None  # made at the first validation, kept for the run

    def _on_training_start(self) -> None:
        super()._on_training_start()
        self.schedule.start(self.model.num_timesteps)

    def _on_rollout_start(self) -> None:
        if self.schedule.due(self.model.num_timesteps):
            self.validate()

    def validate(self) -> dict[str, Any]:
        """Validate the model now (``train`` also calls it once after the last rollout)."""
        if self._env is None:
            # The plain env: a residual's offsets are applied by the policy, as in evaluation.
            self._env = make_env(self.state.config.env, None, self.state.config.env_id)
        row = validation_row(self.state, self.model, self._env)
        for key in ("return", "j_v_sum", "headline"):
            if np.isfinite(row[key]):
                self.logger.record(f"validation/{key}", row[key])
        new_best = is_new_best(self.state.validation, row, self.state.config.select_on)
        self.state.validation.append(row)
        atomic_write_text(self.state.out / "validation.csv",
                          rows_to_csv(self.state.validation, VALIDATION_COLUMNS))
        if new_best:
            self._on_event()
        return row

    def close(self) -> None:
        if self._env is not None:
            self._env.close()


class Checkpoint(RunCallback):
    """Every ``checkpoint_every`` steps, at a rollout boundary: the checkpoint."""

    def __init__(self, state: RunState) -> None:
        super().__init__(state)
        self.schedule = Every(state.config.checkpoint_every)

    def _on_training_start(self) -> None:
        self.schedule.start(self.model.num_timesteps)

    def _on_rollout_start(self) -> None:
        if self.schedule.due(self.model.num_timesteps):
            save_checkpoint(self.state, self.model)


class RunCallbacks(CallbackList):
    """The callbacks of one run, in the order they act; ``train`` validates the final
    policy through :attr:`validation` and closes them at the end."""

    def __init__(self, state: RunState, stop: StopFlag, *, progress: bool = True) -> None:
        self.validation = Validation(state, callback_on_new_best=ExportBest(state))
        self.bar = ProgressBar(state) if progress else None
        super().__init__([RolloutBoundary(state), *([self.bar] if self.bar else []),
                          EpisodeLog(state), StopOnSignal(state, stop), self.validation,
                          Checkpoint(state)])

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        self.validation.close()
