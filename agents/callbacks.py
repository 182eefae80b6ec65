"""The training callback: progress, checkpoints, validation, export, curves, interruption.

A checkpoint is only ever consistent with a rollout boundary: at each boundary the
callback records the step count and a copy of VecNormalize's running statistics; a run
stopped inside a rollout (a signal, or a dead env worker) saves the weights as last
trained (PPO trains between rollouts, never inside one) with the step count and the
statistics of that boundary, and drops the partial rollout's episodes from episodes.csv.
"""

from __future__ import annotations

import copy
import json
import os
import shutil
import time
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from washenv.evaluation.harness import rows_to_csv
from washenv.io import atomic_write_text, read_float_csv

VALIDATION_SEED = 10_000  # validation episode i runs with seed VALIDATION_SEED + i
EPISODE_LOG_COLUMNS = ("timesteps", "return", "length")
VALIDATION_COLUMNS = ("timesteps", "return", "j_v_sum", "headline", "wall_s")
#: validation.csv column each ``select_on`` ranks by, and whether higher is better.
SELECTION = {"return": ("return", True), "j_v": ("j_v_sum", False),
             "headline": ("headline", False)}


class TrainingCallback(BaseCallback):
    def __init__(self, config: Any, seed: int, out: Path, total: int, stop: Any, *,
                 progress: bool = True, wall_before: float = 0.0) -> None:
        super().__init__()
        self.config = config
        self.seed = seed
        self.out = Path(out)
        self.total = total
        self.stop = stop
        self.progress = progress
        self.wall_before = wall_before
        self.t_start = time.perf_counter()
        self.validation = read_float_csv(self.out / "validation.csv")
        for row in self.validation:  # a run resumed from before the headline column
            row.setdefault("headline", float("nan"))
        self.episodes = read_float_csv(self.out / "episodes.csv")
        self.bar: Any = None
        self._next_checkpoint = 0
        self._next_validation = 0
        self._rollout_boundary = 0
        self._boundary_stats: tuple[Any, Any] | None = None  # VecNormalize obs_rms, ret_rms
        self.aborted = False
        self._eval_env: Any = None

    # ------------------------------------------------------------ SB3 hooks
    def _on_training_start(self) -> None:
        n = self.model.num_timesteps
        self.mark_rollout_boundary(self.model)
        every_c, every_v = self.config.checkpoint_every, self.config.validation_every
        self._next_checkpoint = (n // every_c + 1) * every_c
        self._next_validation = (n // every_v + 1) * every_v
        if self.progress:
            import sys

            from tqdm import tqdm

            # In a log file (not a terminal) one line every 30 s is enough.
            self.bar = tqdm(total=self.total, initial=n, unit="step",
                            desc=f"{self.config.name} seed {self.seed}",
                            mininterval=0.5 if sys.stderr.isatty() else 30.0)

    def _on_step(self) -> bool:
        n = self.model.num_timesteps
        if self.bar is not None:
            self.bar.update(n - self.bar.n)
        for info in self.locals.get("infos", []):
            ep = info.get("episode")
            if ep is not None and "r" in ep:  # VecMonitor's episode record (r, l, t)
                self.episodes.append({"timesteps": n, "return": float(ep["r"]),
                                      "length": int(ep["l"])})
        if self.stop.signal is not None:
            self.aborted = True  # PPO drops the rollout in progress
            return False
        return True

    def _on_rollout_start(self) -> None:
        # Between rollouts the weights are trained on exactly the steps counted, so this
        # is where a checkpoint is consistent: a resumed run then ends on the same total.
        n = self.model.num_timesteps
        self.mark_rollout_boundary(self.model)
        if n >= self._next_validation:
            self._next_validation += self.config.validation_every
            self.validate()
        if n >= self._next_checkpoint:
            self._next_checkpoint += self.config.checkpoint_every
            self.save_checkpoint(self.model)

    # ------------------------------------------------------------ pieces
    @property
    def wall_s(self) -> float:
        return self.wall_before + time.perf_counter() - self.t_start

    def mark_rollout_boundary(self, model: Any) -> None:
        """Record a consistent point: the steps trained on and the normalisation stats."""
        self._rollout_boundary = model.num_timesteps
        venv = model.get_vec_normalize_env()
        self._boundary_stats = (None if venv is None else
                                (copy.deepcopy(venv.obs_rms), copy.deepcopy(venv.ret_rms)))

    def learn_returned(self, model: Any) -> None:
        """After ``learn``: unless a rollout was aborted, every counted step was trained on."""
        if not self.aborted:
            self._rollout_boundary = model.num_timesteps

    def save_checkpoint(self, model: Any) -> None:
        """Model and normalisation statistics, each replaced atomically.

        A run stopped inside a rollout drops that partial rollout (PPO never trained on
        it): the checkpoint counts the steps up to the last completed one.
        """
        model.num_timesteps = min(model.num_timesteps, self._rollout_boundary)
        venv = model.get_vec_normalize_env()
        if self.aborted:
            # The partial rollout's steps updated the running statistics; PPO never trained
            # on them, and a resume takes those steps again.
            if venv is not None and self._boundary_stats is not None:
                venv.obs_rms, venv.ret_rms = (copy.deepcopy(x) for x in self._boundary_stats)
            self.episodes = [e for e in self.episodes
                             if e["timesteps"] <= model.num_timesteps]
        for name, save in (("checkpoint.zip", model.save),
                           ("checkpoint_vecnormalize.pkl", model.get_vec_normalize_env().save)):
            tmp = self.out / f".{name}.tmp"
            save(str(tmp))
            # SB3 appends .zip to a path without it; find what it wrote.
            written = tmp if tmp.exists() else tmp.with_name(tmp.name + ".zip")
            os.replace(written, self.out / name)
        atomic_write_text(self.out / "episodes.csv",
                          rows_to_csv(self.episodes, EPISODE_LOG_COLUMNS))
        self.write_summary(model, interrupted=False, final=False)

    def validate(self) -> dict[str, Any]:
        """Deterministic policy on the validation loads; exports it if it is the best."""
        from agents.train import make_env
        from washenv.loads import load_set

        if self._eval_env is None:
            self._eval_env = make_env(self.config.env)
        env = self._eval_env
        venv = self.model.get_vec_normalize_env()
        loads = load_set(self.config.validation_loads).loads_for(
            self.config.validation_episodes, 0)
        returns, j_v, headline = [], [], []
        for i, load in enumerate(loads):
            obs, info = env.reset(seed=VALIDATION_SEED + i, options={"load": load})
            total = 0.0
            while True:
                norm = venv.normalize_obs(obs) if venv is not None else obs
                action, _ = self.model.predict(norm, deterministic=True)
                obs, r, term, trunc, info = env.step(int(action))
                total += float(r)
                if term or trunc:
                    break
            returns.append(total)
            ep = info["episode_summary"]  # the env's; "episode" is VecMonitor's
            j_v.append(float("nan") if ep["unstable"] else
                       sum(v for k, v in ep.items() if k.startswith("J_v_")))
            # An unstable or tipped episode has no score worth ranking: it disqualifies
            # this checkpoint (inf), as `washenv tune` disqualifies a candidate.
            h = ep.get("headline", float("nan"))
            headline.append(float("inf") if ep["unstable"] or ep.get("tipped")
                            or not np.isfinite(h) else float(h))
        row = {"timesteps": self.model.num_timesteps, "return": float(np.mean(returns)),
               "j_v_sum": float(np.nanmean(j_v)) if not all(np.isnan(j_v)) else float("nan"),
               "headline": float(np.mean(headline)), "wall_s": round(self.wall_s, 1)}
        for key in ("return", "j_v_sum", "headline"):
            if np.isfinite(row[key]):
                self.logger.record(f"validation/{key}", row[key])
        column, higher = SELECTION[self.config.select_on]
        sign = 1.0 if higher else -1.0
        best = max((sign * r.get(column, np.nan) for r in self.validation
                    if np.isfinite(r.get(column, np.nan))), default=-np.inf)
        self.validation.append(row)
        atomic_write_text(self.out / "validation.csv",
                          rows_to_csv(self.validation, VALIDATION_COLUMNS))
        if np.isfinite(row[column]) and sign * row[column] > best:
            self.export(self.model, self.out / "best")
        return row

    def export(self, model: Any, where: Path) -> None:
        from agents.ppo import export_weights

        export_weights(model, where, metadata={
            "config": self.config.to_dict(), "seed": self.seed,
            "timesteps": int(model.num_timesteps), "train_wall_s": round(self.wall_s, 1),
            "validation": self.validation, "validation_loads": self.config.validation_loads})

    def write_summary(self, model: Any, *, interrupted: bool, final: bool = True,
                      worker_died: str | None = None) -> dict:
        summary: dict[str, Any] = {
            "config": self.config.to_dict(), "seed": self.seed,
            "timesteps": int(model.num_timesteps), "total_timesteps": self.total,
            "wall_s": round(self.wall_s, 1), "interrupted": interrupted,
            "finished": final and not interrupted, "validation": self.validation}
        if worker_died is not None:
            summary["worker_died"] = worker_died
        atomic_write_text(self.out / "run.json", json.dumps(summary, indent=2))
        if final:
            from agents.curves import plot_curves

            plot_curves(self.out)
        return summary

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        if self._eval_env is not None:
            self._eval_env.close()


def replace_dir(tmp: Path, final: Path) -> None:
    """Swap a finished directory into place (never a half-written one at ``final``)."""
    old = final.with_name(final.name + ".old")
    if old.exists():
        shutil.rmtree(old)
    if final.exists():
        os.replace(final, old)
    os.replace(tmp, final)
    if old.exists():
        shutil.rmtree(old)
