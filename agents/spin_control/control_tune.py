"""SpinControl's baselines chosen on validation: ``washenv tune --task spin``.

1. **cap:best**: the single top speed of :data:`CAPS` with the lowest mean score.
2. **firmware**: coarse to fine on the same episodes. First the redistribution rule (how
   many attempts, above which measured unbalance) and how long to measure, with the
   manual's speed table; then the table itself (the thresholds, the capped speeds) with
   the winning rule; then the measurement length and the redistribution threshold again,
   finer, with the winning table (each measurement costs time at the plateau, so its
   length trades against its noise); last the number of attempts with the threshold (a
   choice at a grid's edge is not an optimum).
3. **firmware:vibration**: the tuned firmware plus the vibration check (the check speed,
   the threshold on the cabinet's vibration, the response: redistribute or cap), then the
   plateau's threshold and attempts again with the winning check (a second sensor can
   relax an over-strict first one: LG US7963128B2).

Each choice goes to ``configs/baselines/spin-*.yaml`` with every candidate's score and
the provenance (split, loads, seeds, date, command). Every candidate runs the same
episodes: each load of the split ``EPISODES_PER_LOAD`` times (seeds ``seed + i``), the
whole split (40 loads: rare failures appear). Every observation a candidate reads is a
real sensor reading (the env's warm-up). A split whose name says test is refused before
a load is read.

**Resumable.** Every candidate's score goes to ``CACHE`` (a JSON file under the run's
``--results`` folder, default ``runs/spin-tune``) as soon as its batch is done, keyed by
the split and the seed; a rerun scores only what is missing.

The **oracle** is not tuned here: it is the per-load best plan of the grid
(washenv.evaluation.run.oracle) over a load's evaluation seeds, derived by the harness from
the plans' own episodes (``--policy oracle``), and never ranked.
"""

from __future__ import annotations

import datetime as _dt
import json
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import washenv.loads as _loads
from washenv.baseline_files import BASELINES_DIR, TUNED
from washenv.io import atomic_write_text
from washenv_agents.oracle_grids import ORACLE_CAPS
from washenv_agents.spin_control.control_baselines import RESPONSES, FirmwareParams, VibrationCheck
from washenv_agents.tuning import (
    atomic_write_yaml,
    calibrate_floor_reference,
    refuse_test_split,
    score_candidates,
    select,
)

EPISODES_PER_LOAD = 1
CAPS = ORACLE_CAPS  # 93: never leave the plateau
DEFAULT_RESULTS = Path("runs") / "spin-tune"
CACHE = "scores.json"
CRITERION = ("lowest mean of column 'headline' (the spin-v2 score, lower is better) over "
             "the candidate's episodes on split {split!r}; a candidate with an unstable "
             "episode is disqualified; ties go to the earlier candidate")


def command_for(split: str, seed: int) -> str:
    return f"washenv tune --task spin --split {split} --seed {seed}"


#: (settle_steps, measure_steps): control steps of 0.3 s held at the plateau before and
#: while the ripple is averaged. Stage 1 tries three lengths, stage 3 five short ones
#: (the warm-up gives a real reading from the first step, so no settling is needed).
RULE_MEASUREMENTS = ((0, 2), (0, 4), (2, 8))
RULE_ATTEMPTS = (0, 2, 4, 6)
RULE_THRESHOLDS = (0.10, 0.14, 0.18, 0.22)
FINE_MEASUREMENTS = ((0, 1), (0, 2), (0, 3), (0, 4), (1, 3))
FINE_THRESHOLDS = (0.12, 0.16, 0.20, 0.25)
#: Stage 4's attempts. A redistribution takes about 7 s of the 60 s budget, so 8 is
#: where they would eat the spin.
FINE_ATTEMPTS = (3, 4, 6, 8)
#: The vibration check: where on the way up (a single check at a set-point in the
#: resonance band, 150-450 rpm, or a watch from one speed to another), on what (the
#: cabinet's accelerometer window RMS, g: measured under `full` on spin-validation at 300
#: rpm, 0.005-0.025 on the loads that do not walk and 0.03-0.22 on the ones that do; it
#: grows with the speed below resonance, 0.03-0.06 at 400 rpm on loads that do not walk),
#: and what then.
CHECK_WINDOWS = ((200.0, 200.0), (300.0, 300.0), (200.0, 300.0), (200.0, 400.0),
                 (300.0, 400.0))
CHECK_THRESHOLDS_G = (0.015, 0.02, 0.025, 0.03, 0.04)
VIBRATION_THRESHOLDS = (0.16, 0.20, 0.25, 0.30)
VIBRATION_ATTEMPTS = (4, 6, 8)


def firmware_rules() -> list[FirmwareParams]:
    """Stage 1: the redistribution rule and the measurement length, with the manual's
    speed table."""
    return [replace(FirmwareParams(), attempts=n, redistribute_kgm=u, settle_steps=s,
                    measure_steps=m)
            for s, m in RULE_MEASUREMENTS for n in RULE_ATTEMPTS for u in RULE_THRESHOLDS
            if not (n == 0 and u != RULE_THRESHOLDS[0])]


def firmware_tables(rule: FirmwareParams) -> list[FirmwareParams]:
    """Stage 2: the speed table, with the winning rule."""
    return [replace(rule, low_kgm=low, high_kgm=high, mid_rpm=mid, low_rpm=slow)
            for low in (0.08, 0.115, 0.16, 0.25) for high in (0.25, 0.4)
            for mid, slow in ((800.0, 400.0), (1100.0, 93.0), (1400.0, 93.0))
            if high >= low]


def firmware_measurements(table: FirmwareParams) -> list[FirmwareParams]:
    """Stage 3: the measurement length and the redistribution threshold, finer, with the
    winning table."""
    return [replace(table, settle_steps=s, measure_steps=m, redistribute_kgm=u)
            for s, m in FINE_MEASUREMENTS for u in FINE_THRESHOLDS]


def firmware_attempts(measured: FirmwareParams) -> list[FirmwareParams]:
    """Stage 4: the number of attempts and the threshold, with the winning measurement."""
    return [replace(measured, attempts=n, redistribute_kgm=u)
            for n in FINE_ATTEMPTS for u in FINE_THRESHOLDS]


def vibration_checks(firmware: FirmwareParams) -> list[FirmwareParams]:
    """Vibration stage 1: the check (speed, threshold, response) on the tuned firmware."""
    return [replace(firmware, vibration=VibrationCheck(rpm, until, g, response))
            for rpm, until in CHECK_WINDOWS for g in CHECK_THRESHOLDS_G
            for response in RESPONSES]


def vibration_plateau(checked: FirmwareParams) -> list[FirmwareParams]:
    """Vibration stage 2: the plateau's threshold and attempts, with the winning check."""
    return [replace(checked, redistribute_kgm=u, attempts=n)
            for u in VIBRATION_THRESHOLDS for n in VIBRATION_ATTEMPTS]


EvaluateFn = Callable[[Sequence[str], str, int], list[dict[str, Any]]]


def _harness(workers: int) -> EvaluateFn:
    def run(policies: Sequence[str], split: str, seed: int) -> list[dict[str, Any]]:
        from washenv.evaluation.harness import evaluate
        from washenv.evaluation.run.jobs import EvalConfig

        ls = _loads.load_set(split)
        cfg = EvalConfig(policies=tuple(policies), loads=split, seed=seed, workers=workers,
                         episodes=EPISODES_PER_LOAD * len(ls), trace_seeds=0)
        with tempfile.TemporaryDirectory(prefix="washenv-spin-tune-") as tmp:
            return evaluate(cfg, Path(tmp) / "eval", overwrite=True)

    return run


class _Scores:
    """Candidate -> score on one (split, seed), kept in a JSON cache file so that a run
    stopped part-way goes on where it stopped."""

    def __init__(self, evaluate: EvaluateFn, split: str, seed: int, cache: Path | None,
                 batch: int = 8) -> None:
        self._evaluate, self._split, self._seed, self._cache = evaluate, split, seed, cache
        self._batch = batch
        self._key = f"{split}@seed{seed}"
        self.scores: dict[str, float | None] = {}
        if cache is not None and cache.is_file():
            data = json.loads(cache.read_text())
            self.scores = dict(data.get(self._key, {}))

    def __call__(self, specs: Sequence[str]) -> dict[str, float | None]:
        todo = [s for s in dict.fromkeys(specs) if s not in self.scores]
        for i in range(0, len(todo), self._batch):
            part = todo[i:i + self._batch]
            rows = self._evaluate(part, self._split, self._seed)
            self.scores.update(score_candidates(rows, part))
            self._save()
        return {s: self.scores[s] for s in specs}

    def _save(self) -> None:
        if self._cache is None:
            return
        data = json.loads(self._cache.read_text()) if self._cache.is_file() else {}
        data[self._key] = self.scores
        self._cache.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(self._cache, json.dumps(data, indent=1, sort_keys=True))


def calibrate_spin(split: str = "spin-validation", seed: int = 0, workers: int = 2,
                   score: str = "spin-v2") -> float | None:
    """Measure a score's floor reference (``full``'s mean floor force RMS on ``split``)
    and freeze it; None when it is already calibrated (spin-v2 is: it keeps spin-v1's)."""
    refuse_test_split(split)  # before a load is read
    episodes = EPISODES_PER_LOAD * len(_loads.load_set(split))
    return calibrate_floor_reference(score, split, "full", seed=seed, workers=workers,
                                     command=command_for(split, seed), episodes=episodes)


def _staged(scores: _Scores, start: FirmwareParams,
            stages: Sequence[tuple[str, Callable[[FirmwareParams], list[FirmwareParams]]]],
            scored: dict[str, FirmwareParams], pool: dict[str, float | None]
            ) -> tuple[FirmwareParams, dict[str, dict[str, float | None]]]:
    """Each stage's candidates built around the best so far; the best over ``pool`` (every
    candidate scored, the earlier ones first) after each."""
    best = start
    out: dict[str, dict[str, float | None]] = {}
    for stage, candidates in stages:
        fresh = candidates(best)
        specs = [p.spec() for p in fresh]
        out[stage] = scores(specs)
        scored.update(zip(specs, fresh, strict=True))
        pool.update(out[stage])
        best = scored[select(pool)]
    return best, out


def tune_spin(split: str = "spin-validation", seed: int = 0, workers: int = 2,
              out_dir: Path | str = BASELINES_DIR, *,
              results_dir: Path | str | None = DEFAULT_RESULTS,
              evaluate_fn: EvaluateFn | None = None) -> dict[str, Any]:
    """Select cap:best, firmware and firmware:vibration on ``split`` (module docstring);
    write their files. ``evaluate_fn(policies, split, seed) -> rows`` (default: the
    harness, each load of the split ``EPISODES_PER_LOAD`` times) lets tests inject a fake."""
    refuse_test_split(split)
    ls = _loads.load_set(split)
    refuse_test_split(ls.name)
    cache = None if results_dir is None else Path(results_dir) / CACHE
    scores = _Scores(evaluate_fn or _harness(workers), split, seed, cache)
    caps = [f"cap:{c:g}" for c in CAPS]
    cap_scores = scores(caps)
    rules = firmware_rules()
    rule_specs = [p.spec() for p in rules]
    rule_scores = scores(rule_specs)
    scored = dict(zip(rule_specs, rules, strict=True))
    pool = dict(rule_scores)
    firmware, stage_scores = _staged(
        scores, scored[select(rule_scores)],
        (("stage_2_table_scores", firmware_tables),
         ("stage_3_measurement_scores", firmware_measurements),
         ("stage_4_attempts_scores", firmware_attempts)), scored, pool)
    vib_pool: dict[str, float | None] = {firmware.spec(): pool[firmware.spec()]}
    vibration, vib_scores = _staged(
        scores, firmware, (("stage_1_check_scores", vibration_checks),
                           ("stage_2_plateau_scores", vibration_plateau)), scored, vib_pool)
    choices = {"cap:best": float(select(cap_scores).partition(":")[2]),
               "firmware": firmware.as_dict(), "firmware:vibration": vibration.as_dict()}
    common = {"selected_on": ls.name, "loads": [ld.name for ld in ls.loads],
              "episodes_per_load": EPISODES_PER_LOAD,
              "seeds": f"{seed}..{seed + EPISODES_PER_LOAD * len(ls) - 1}",
              "date": _dt.datetime.now(_dt.UTC).date().isoformat(),
              "command": command_for(split, seed),
              "criterion": CRITERION.format(split=ls.name)}
    files = {"cap:best": {"cap_rpm": choices["cap:best"], **common, "scores": cap_scores},
             "firmware": {"params": choices["firmware"], **common,
                          "score": pool[firmware.spec()],
                          "stage_1_rule_scores": rule_scores, **stage_scores,
                          "manual": FirmwareParams().as_dict()},
             "firmware:vibration": {"params": choices["firmware:vibration"], **common,
                                    "score": vib_pool[vibration.spec()],
                                    "without_check": {firmware.spec(): pool[firmware.spec()]},
                                    **vib_scores}}
    out = Path(out_dir)
    for alias, data in files.items():
        header = (f"# {alias}: written by `{common['command']}` "
                  "(agents/spin_control/control_tune.py) on "
                  f"{common['date']}.\n# Selected on the {ls.name} split only; rerun the "
                  "command rather than editing by hand.\n")
        atomic_write_yaml(out / f"{TUNED[alias][0]}.yaml", data, header)
    return choices
