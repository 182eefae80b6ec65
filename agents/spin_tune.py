"""SpinControl's baselines chosen on validation: ``washenv tune --task spin``.

1. **The score's floor reference** (``configs/score/spin-v1.yaml``, frozen once written):
   ``full``'s mean floor force RMS on the split, measured with the score off.
2. **cap:best**: the single top speed of :data:`CAPS` with the lowest mean score.
3. **firmware**: coarse to fine on the same episodes. First the redistribution rule (how
   many attempts, above which measured unbalance) and how long to measure, with the
   manual's speed table; then the table itself (the thresholds, the capped speeds) with
   the winning rule; then the measurement length and the redistribution threshold again,
   finer, with the winning table (each measurement costs time at the plateau, about 0.1
   of score, so its length trades against its noise: docs/results/spin-headroom-trials.md);
   last the number of attempts beyond stage 1's 0-3, with the threshold (a choice at a
   grid's edge is not an optimum: the retune without this stage stopped at 3 attempts,
   where a fourth rescues a load whose three draws came out heavy).

Each choice goes to ``configs/baselines/spin-*.yaml`` with every candidate's score and
the provenance (split, loads, seeds, date, command). Every candidate runs the same
episodes: each load of the split ``EPISODES_PER_LOAD`` times (seeds ``seed + i``,
``seed + i + n``, ...), so a redistribution's draw is averaged, not lucky. A split whose
name says test is refused before a load is read.

The **oracle** is not tuned here: it is the per-load best plan of the grid
(washenv.evaluation.run.oracle) over a load's evaluation seeds, derived by the harness from
the plans' own episodes (``--policy oracle``), and never ranked.
"""

from __future__ import annotations

import datetime as _dt
import tempfile
from collections.abc import Sequence
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import numpy as np

import washenv.loads as _loads
from washenv.baseline_files import BASELINES_DIR, TUNED
from washenv.evaluation.run.oracle import ORACLE_CAPS
from washenv_agents.spin_baselines import FirmwareParams
from washenv_agents.tune import (
    _refuse_test_split,
    _truthy,
    atomic_write_yaml,
    score_candidates,
    select,
)

EPISODES_PER_LOAD = 3
CAPS = ORACLE_CAPS  # 93: never leave the plateau
CRITERION = ("lowest mean of column 'headline' (the spin-v1 score, lower is better) over "
             "the candidate's episodes on split {split!r}; a candidate with an unstable "
             "episode is disqualified; ties go to the earlier candidate")


def command_for(split: str, seed: int) -> str:
    return f"washenv tune --task spin --split {split} --seed {seed}"


#: (settle_steps, measure_steps): control steps of 0.3 s held at the plateau before and
#: while the ripple is averaged. Stage 1 tries three lengths, stage 3 six around them.
RULE_MEASUREMENTS = ((0, 4), (1, 4), (2, 8))
FINE_MEASUREMENTS = ((0, 3), (0, 4), (1, 3), (1, 4), (2, 4), (2, 8))
FINE_THRESHOLDS = (0.12, 0.16, 0.20, 0.25)
#: Stage 4's attempts: past stage 1's (0, 1, 2, 3). A redistribution takes about 7 s of
#: the 60 s budget, so 8 is where they would eat the spin.
FINE_ATTEMPTS = (3, 4, 5, 6, 8)


def firmware_rules() -> list[FirmwareParams]:
    """Stage 1: the redistribution rule and the measurement length, with the manual's
    speed table."""
    return [replace(FirmwareParams(), attempts=n, redistribute_kgm=u, settle_steps=s,
                    measure_steps=m)
            for s, m in RULE_MEASUREMENTS
            for n in (0, 1, 2, 3) for u in (0.09, 0.12, 0.16, 0.20)
            if not (n == 0 and u != 0.12)]


def firmware_tables(rule: FirmwareParams) -> list[FirmwareParams]:
    """Stage 2: the speed table, with the winning rule."""
    return [replace(rule, low_kgm=low, high_kgm=max(low, high), mid_rpm=mid, low_rpm=slow)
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


def _evaluate(policies: Sequence[str], split: str, seed: int, workers: int,
              env_kwargs: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    from washenv.evaluation.harness import evaluate
    from washenv.evaluation.run.jobs import EvalConfig

    ls = _loads.load_set(split)
    cfg = EvalConfig(policies=tuple(policies), loads=split, seed=seed, workers=workers,
                     episodes=EPISODES_PER_LOAD * len(ls), trace_seeds=0,
                     env_kwargs=env_kwargs or {})
    with tempfile.TemporaryDirectory() as tmp:
        return evaluate(cfg, Path(tmp) / "eval", overwrite=True)


def calibrate_spin(split: str = "spin-validation", seed: int = 0, workers: int = 2,
                   score: str = "spin-v1") -> float | None:
    """Measure spin-v1's floor reference (``full``'s mean floor force RMS on ``split``)
    and freeze it; None when it is already calibrated."""
    from washenv.params import config_file, read_yaml_mapping
    from washenv.score import SCORE_DIR, write_calibration

    _refuse_test_split(split)
    path = config_file(score, SCORE_DIR, "score")
    if read_yaml_mapping(path, "score constants").get("floor_force_ref_n") is not None:
        return None
    rows = _evaluate(["full"], split, seed, workers, {"score": None})
    values = [float(r["floor_force_rms_n"]) for r in rows if not _truthy(r["unstable"])]
    if len(values) != len(rows) or not values:
        raise ValueError(f"calibrate_spin: {len(rows) - len(values)} of {len(rows)} `full` "
                         f"episodes on {split} were unstable")
    ref = float(np.mean(values))
    write_calibration(path, ref, {
        "measured_on": split, "policy": "full", "episodes": len(rows),
        "seeds": f"{seed}..{seed + len(rows) - 1}",
        "per_episode_n": "[" + ", ".join(f"{v:.1f}" for v in values) + "]",
        "date": _dt.datetime.now(_dt.UTC).date().isoformat(),
        "command": command_for(split, seed)})
    return ref


def tune_spin(split: str = "spin-validation", seed: int = 0, workers: int = 2,
              out_dir: Path | str = BASELINES_DIR) -> dict[str, Any]:
    """Select cap:best and firmware on ``split`` (module docstring); write their files."""
    _refuse_test_split(split)
    ls = _loads.load_set(split)
    _refuse_test_split(ls.name)
    caps = [f"cap:{c:g}" for c in CAPS]
    rules = firmware_rules()
    rule_specs = [p.spec() for p in rules]
    rows = _evaluate([*caps, *rule_specs], split, seed, workers)
    cap_scores = score_candidates(rows, caps)
    rule_scores = score_candidates(rows, rule_specs)
    best_rule = rules[rule_specs.index(select(rule_scores))]
    scored = {p.spec(): p for p in rules}
    scores = dict(rule_scores)
    stage_scores: dict[str, dict[str, float | None]] = {}
    best = best_rule
    for stage, candidates in (("stage_2_table_scores", firmware_tables),
                              ("stage_3_measurement_scores", firmware_measurements),
                              ("stage_4_attempts_scores", firmware_attempts)):
        fresh = [p for p in candidates(best) if p.spec() not in scored]
        specs = [p.spec() for p in fresh]
        stage_scores[stage] = score_candidates(_evaluate(specs, split, seed, workers), specs)
        scored.update(zip(specs, fresh, strict=True))
        scores.update(stage_scores[stage])
        best = scored[select(scores)]
    params = best
    choices = {"cap:best": float(select(cap_scores).partition(":")[2]),
               "firmware": asdict(params)}
    common = {"selected_on": ls.name, "loads": [ld.name for ld in ls.loads],
              "episodes_per_load": EPISODES_PER_LOAD,
              "seeds": sorted({int(r["seed"]) for r in rows}),
              "date": _dt.datetime.now(_dt.UTC).date().isoformat(),
              "command": command_for(split, seed),
              "criterion": CRITERION.format(split=ls.name)}
    files = {"cap:best": {"cap_rpm": choices["cap:best"], **common, "scores": cap_scores},
             "firmware": {"params": choices["firmware"], **common,
                          "stage_1_rule_scores": rule_scores, **stage_scores,
                          "manual": asdict(FirmwareParams())}}
    out = Path(out_dir)
    for alias, data in files.items():
        header = (f"# {alias}: written by `{common['command']}` (agents/spin_tune.py) on "
                  f"{common['date']}.\n# Selected on the {ls.name} split only; rerun the "
                  "command rather than editing by hand.\n")
        atomic_write_yaml(out / f"{TUNED[alias][0]}.yaml", data, header)
    return choices
