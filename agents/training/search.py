"""A small hyperparameter search (``configs/search/<name>.yaml``): ``washenv search``.

A search names the configs it tunes, a grid of PPO hyperparameters and a short budget.
Each trial is one config with one point of the grid put into its ``ppo`` mapping, trained
for the search's budget from the search's own seed (apart from the study's seeds) on the
config's training loads, and scored by its best validation score on the config's
validation split: what model selection ranks (``select_on``), so the search and the
shipped runs choose by the same rule. :class:`TrainConfig` refuses a test split for
either, so no trial reads one.

Resumable like ``make train-...``: a finished trial is read back from its ``run.json``,
one with a checkpoint is resumed, any other starts afresh. The results go to
``search.csv`` (one row a trial) and ``search.md`` (each config's trials, best first),
committed under ``docs/results/search/<search>/``.

One seed a trial cannot tell a better point from a luckier seed, so ``search.md`` also
gives each config's seed spread at the search's budget: the best validation score, up to
that many steps, of each of the config's shipped exports (``models/ppo-CONFIG-seedN``,
trained on its own point). Two one-seed runs differ with a standard deviation of sqrt(2)
SD; the best trial is adopted over the config's own point only if it beats that point's
trial by more than 2 sqrt(2) SD, and then by editing the config's YAML by hand, so that
every choice is a reviewed commit.
"""

from __future__ import annotations

import itertools
import json
import math
import shutil
import statistics
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from washenv.io import atomic_write_text, rows_to_csv
from washenv.params import CONFIG_DIR, config_file, read_yaml_mapping
from washenv_agents.training.learning_curves import validation_curve
from washenv_agents.training.run import run_dir
from washenv_agents.training.train_config import PPO_KEYS, SELECTION, TrainConfig

SEARCH_DIR = CONFIG_DIR / "search"
SPEC_KEYS = {"configs", "grid", "seed", "total_timesteps", "validation_every"}
TrainFn = Callable[..., Mapping[str, Any]]


@dataclass(frozen=True)
class SearchSpec:
    """One search: which configs, which grid, which budget and seed."""

    name: str
    configs: tuple[str, ...]
    grid: tuple[tuple[str, tuple[Any, ...]], ...]  # (ppo key, values), in the file's order
    seed: int
    total_timesteps: int
    validation_every: int

    @classmethod
    def from_yaml(cls, name_or_path: str | Path) -> SearchSpec:
        path = config_file(name_or_path, SEARCH_DIR, "search spec")
        data = dict(read_yaml_mapping(path, "search"))
        unknown, missing = set(data) - SPEC_KEYS, SPEC_KEYS - set(data)
        if unknown or missing:
            raise ValueError(f"{path}: unknown keys {sorted(unknown)}, missing keys "
                             f"{sorted(missing)}; a search has {sorted(SPEC_KEYS)}")
        configs, grid = data["configs"], data["grid"]
        if not isinstance(configs, list) or not configs or not all(
                isinstance(c, str) for c in configs):
            raise ValueError(f"{path}: configs = {configs!r}: a list of configs/ppo names")
        if not isinstance(grid, Mapping) or not grid:
            raise ValueError(f"{path}: grid = {grid!r}: a mapping of PPO hyperparameters "
                             f"({sorted(PPO_KEYS)}) to lists of values")
        for key, values in grid.items():
            if key not in PPO_KEYS:
                raise ValueError(f"{path}: grid.{key}: not a PPO hyperparameter; allowed "
                                 f"{sorted(PPO_KEYS)}")
            if not isinstance(values, list) or not values or len(set(values)) != len(values):
                raise ValueError(f"{path}: grid.{key} = {values!r}: a list of distinct values")
        for key in ("seed", "total_timesteps", "validation_every"):
            value = data[key]
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ValueError(f"{path}: {key} = {value!r}: a non-negative integer")
        spec = cls(name=path.stem, configs=tuple(configs),
                   grid=tuple((k, tuple(v)) for k, v in grid.items()), seed=data["seed"],
                   total_timesteps=data["total_timesteps"],
                   validation_every=data["validation_every"])
        for config in spec.configs:  # every trial is a valid config: its ranges checked now
            try:
                spec.trials(TrainConfig.from_yaml(config))
            except ValueError as exc:
                raise ValueError(f"{path}: config {config!r}: {exc}") from None
        return spec

    def trials(self, config: TrainConfig) -> list[TrainConfig]:
        """``config`` at each point of the grid, named by the point
        (``learning_rate-0.001_ent_coef-0``)."""
        keys = [k for k, _ in self.grid]
        out = []
        for point in itertools.product(*(values for _, values in self.grid)):
            name = point_name(keys, point)
            out.append(replace(config, name=name, ppo={**config.ppo, **dict(zip(keys, point,
                                                                                 strict=True))},
                               total_timesteps=self.total_timesteps,
                               validation_every=self.validation_every))
        return out


def point_name(keys: list[str], values: Any) -> str:
    """A grid point's trial name: ``learning_rate-0.001_ent_coef-0``."""
    return "_".join(f"{k}-{v:g}" if isinstance(v, float) else f"{k}-{v}"
                    for k, v in zip(keys, values, strict=True))


def trial_score(summary: Mapping[str, Any], select_on: str) -> tuple[float, int]:
    """The trial's best validation score by ``select_on`` (in its column's own sign: a
    return is higher-is-better) and the steps it was reached at."""
    column, higher = SELECTION[select_on]
    rows = summary.get("validation") or []
    if not rows:
        raise ValueError("a finished trial without a validation row")
    best = max(rows, key=lambda r: r[column]) if higher else min(rows, key=lambda r: r[column])
    return float(best[column]), int(best["timesteps"])


def seed_spread(config: TrainConfig, models: Path, budget: int) -> list[float]:
    """The best validation score by ``config.select_on`` within ``budget`` steps of each
    shipped export of ``config`` (``models/ppo-NAME-seedN/validation.csv``, the runs' whole
    curves, read by learning_curves.validation_curve), in seed order: what one seed a
    trial is up against."""
    column, higher = SELECTION[config.select_on]
    out = []
    exports = sorted(Path(models).glob(f"ppo-{config.name}-seed*/validation.csv"),
                     key=lambda f: int(f.parent.name.rsplit("seed", 1)[1]))
    for path in exports:
        values = [float(v[column]) for v in validation_curve(path.parent)
                  if v["timesteps"] <= budget]
        if values:
            out.append(max(values) if higher else min(values))
    return out


def run_search(spec: SearchSpec, out: Path, *, tables: Path | None = None,
               only: tuple[str, ...] = (), train_fn: TrainFn | None = None,
               progress: bool = False, train: bool = True,
               models: Path | None = None) -> list[dict[str, Any]]:
    """Train (or read back) every trial of ``spec`` under ``out/<spec>/``; write
    ``search.csv`` and ``search.md`` to ``tables/<spec>/`` (default: beside the trials)
    and return the rows. ``only`` restricts the training to some of the spec's configs,
    ``train=False`` trains none (the tables of a search in progress); ``train_fn``
    (``training.run.train``'s signature) lets a test stand in for training; ``models``:
    where each config's shipped exports give its seed spread (:func:`seed_spread`)."""
    if train_fn is None:
        from washenv_agents.training.run import train as train_run
    run = train_fn if train_fn is not None else train_run
    unknown = set(only) - set(spec.configs)
    if unknown:
        raise ValueError(f"--config {sorted(unknown)}: not in search {spec.name!r}'s configs "
                         f"{list(spec.configs)}")
    base = Path(out) / spec.name
    rows: list[dict[str, Any]] = []
    own: dict[str, tuple[str, list[float]]] = {}
    keys = [k for k, _ in spec.grid]
    for name in spec.configs:
        config = TrainConfig.from_yaml(name)
        own[config.name] = (point_name(keys, [config.ppo.get(k) for k in keys]),
                            seed_spread(config, models, spec.total_timesteps)
                            if models is not None else [])
        for trial in spec.trials(config):
            where = run_dir(base / config.name, trial, spec.seed)
            summary = _finished(where)
            if summary is None and train and (not only or name in only):
                resume = (where / "checkpoint.zip").exists()
                if not resume and where.exists():
                    shutil.rmtree(where)  # killed before its first checkpoint
                summary = dict(run(trial, spec.seed, where, resume=resume, progress=progress))
                if summary.get("interrupted"):
                    raise KeyboardInterrupt(f"search interrupted in {where}; rerun to resume")
            if summary is None:
                continue
            score, at = trial_score(summary, config.select_on)
            rows.append({"config": config.name, "trial": trial.name,
                         **{k: trial.ppo[k] for k, _ in spec.grid},
                         f"best_{config.select_on}": score, "at_steps": at,
                         "steps": summary["timesteps"], "wall_s": summary.get("wall_s"),
                         "validation_loads": trial.validation_loads})
    _write(Path(tables) / spec.name if tables is not None else base, spec, rows, own)
    return rows


def _finished(where: Path) -> dict[str, Any] | None:
    try:
        summary = json.loads((where / "run.json").read_text())
    except (OSError, ValueError):
        return None
    return summary if summary.get("finished") else None


def adoption(rows: list[dict[str, Any]], score: str, higher: bool, point: str,
             spread: list[float], budget: int) -> str:
    """The line under a config's trials: its seed spread and whether the best trial beats
    the config's own point by more than 2 sqrt(2) SD (``rows`` best first)."""
    mine = next((r for r in rows if r["trial"] == point), None)
    if mine is None:
        return "The config's own point is not among the finished trials."
    if len(spread) < 2:
        return (f"The config's own point: {mine[score]:.3f}. Fewer than two shipped seeds: "
                "no seed spread to read the trials against.")
    sd = statistics.stdev(spread)
    bar = 2 * math.sqrt(2) * sd
    best = rows[0]
    gain = (best[score] - mine[score]) if higher else (mine[score] - best[score])
    verdict = (f"the best trial beats it by {gain:.3f}, more than 2 sqrt(2) SD = {bar:.3f}: "
               "adopt it" if gain > bar else
               f"the best trial beats it by {gain:.3f}, within 2 sqrt(2) SD = {bar:.3f}: "
               "keep the config")
    seeds = ", ".join(f"{v:.3f}" for v in spread)
    return (f"The config's own point (marked *) scores {mine[score]:.3f}. Its {len(spread)} "
            f"shipped seeds' best within the same {budget:,} steps: {seeds} "
            f"(SD {sd:.3f}); {verdict}.")


def _write(base: Path, spec: SearchSpec, rows: list[dict[str, Any]],
           own: Mapping[str, tuple[str, list[float]]] | None = None) -> None:
    base.mkdir(parents=True, exist_ok=True)
    columns = list(dict.fromkeys(k for r in rows for k in r))
    atomic_write_text(base / "search.csv", rows_to_csv(rows, columns))
    lines = [f"# Search `{spec.name}`", "",
             f"Each trial: {spec.total_timesteps:,} steps from seed {spec.seed}, validated every "
             f"{spec.validation_every:,}; ranked by its best validation score (lower is better "
             "unless the column is a return). Written by `washenv search --spec "
             f"{spec.name}`.", ""]
    for config in spec.configs:
        mine = [r for r in rows if r["config"] == config]
        if not mine:
            continue
        score = next(k for k in mine[0] if k.startswith("best_"))
        higher = SELECTION[score.removeprefix("best_")][1]
        mine.sort(key=lambda r: -r[score] if higher else r[score])
        keys = [k for k, _ in spec.grid]
        lines += [f"## {config}", "", "| " + " | ".join([*keys, score, "at steps"]) + " |",
                  "|" + "---|" * (len(keys) + 2)]
        point, spread = (own or {}).get(config, ("", []))
        lines += ["| " + " | ".join([*(f"{r[k]:g}" for k in keys),
                                     f"{r[score]:.3f}" + (" *" if r["trial"] == point else ""),
                                     f"{r['at_steps']:,}"]) + " |" for r in mine]
        lines += ["", adoption(mine, score, higher, point, spread, spec.total_timesteps), ""]
    atomic_write_text(base / "search.md", "\n".join(lines))
