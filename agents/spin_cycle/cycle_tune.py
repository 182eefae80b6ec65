"""SpinCycle's baselines selected on the validation split:
``washenv tune --split validation --seed 0``.

Three tuned baselines, each written to ``configs/baselines/<name>.yaml`` with its
provenance and read back by :mod:`washenv_agents.registry`:

- ``rule:calibrated``: the Table 1 rule with its bin width calibrated on the uncontrolled
  machine, W = (95th percentile of the positive G values) / 11, so that the uncontrolled
  machine's G spans all 12 levels (:func:`calibrate_rule_bin_width`);
- ``fixed:best``: the fixed level (``fixed:0`` .. ``fixed:11``) with the lowest score;
- ``schedule:tuned``: the speed schedule with the lowest score, coarse to fine: the grid
  of :func:`candidates_schedule`, then the neighbourhood of its winner
  (:func:`candidates_schedule_refined`) on the same episodes.

Score of a candidate: the mean of the criterion column (``headline``, lower is better)
over its episodes; a candidate with any unstable episode is disqualified. Selection reads
the validation split only: any split whose name starts with ``test`` is refused before a
load is read, so the held-out sets (``test``, ``test-id``) never inform a baseline.
"""

from __future__ import annotations

import datetime as _dt
import math
import tempfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

import washenv.loads as _loads
from washenv.baseline_files import BASELINES_DIR, TUNED
from washenv.params import N_LEVELS
from washenv_agents.damper_schedules import ScheduleLevel, parse_schedule
from washenv_agents.tuning import (
    atomic_write_yaml,
    calibrate_floor_reference,
    refuse_test_split,
    score_candidates,
    select,
)

EvaluateFn = Callable[[Sequence[str], str, int], list[dict[str, Any]]]
CollectGFn = Callable[[str, int, Mapping[str, Any]], np.ndarray]

RULE_PERCENTILE = 95.0
CRITERION_TEXT = ("lowest mean of column {criterion!r} (lower is better) over the "
                  "candidate's episodes on split {split!r}; a candidate with any unstable "
                  "episode is disqualified (score null); ties go to the earlier candidate")
RULE_CRITERION_TEXT = (f"bin_width = (percentile {RULE_PERCENTILE:g} of the positive G of "
                       "the uncontrolled machine (level 0 held) over every step of every "
                       "load of split {split!r}) / 11, so that its G spans all 12 Table 1 "
                       "levels; scores: the criterion {criterion!r} of the calibrated and "
                       "of the paper's rule, for the record")


def command_for(split: str, seed: int) -> str:
    """The CLI command that reproduces a tuning run."""
    return f"washenv tune --split {split} --seed {seed}"


# ---------------------------------------------------------------- candidates
def candidates_fixed() -> list[str]:
    """``fixed:0`` .. ``fixed:11`` (level 0 spelled ``fixed:0`` here, "uncontrolled"
    elsewhere)."""
    return [f"fixed:{k}" for k in range(N_LEVELS)]


def candidates_schedule() -> list[str]:
    """A small grid of speed schedules (canonical spec strings, deduplicated, in order):

    - stiff below b, soft above: stiff in {0, 2, 4}, soft in {8, 11}, b in 250..450 rpm;
    - soft start: soft (11) below b1, stiff (0 or 4) from b1 to b2, soft above b2,
      b1 in {220, 260}, b2 in {350, 450};
    - the reverse, soft (11) below b, stiff (0) above, b in {300, 400}.
    """
    specs: list[str] = []
    for stiff in (0, 2, 4):
        for soft in (8, 11):
            for b in (250, 300, 350, 400, 450):
                specs.append(f"schedule:{stiff}@{b},{soft}")
    for stiff in (0, 4):
        for b1 in (220, 260):
            for b2 in (350, 450):
                specs.append(f"schedule:11@{b1},{stiff}@{b2},11")
    for b in (300, 400):
        specs.append(f"schedule:11@{b},0")
    canonical = [ScheduleLevel.from_spec(s).name for s in specs]  # validates every one
    return list(dict.fromkeys(canonical))


REFINE_LEVEL_STEP = 2      # stiff levels tried around the coarse winner's: L-2 .. L+2
REFINE_RPM = (-40, 40, 10)  # breakpoints tried around its breakpoint: B-40 .. B+40, 10 apart


def candidates_schedule_refined(winner: str) -> list[str]:
    """The second stage around the coarse grid's winner, when it is a two-piece schedule
    ``L@B,S``: stiff levels L-2..L+2 (within the table), breakpoints B-40..B+40 rpm in
    steps of 10 (above 0), the same soft level S; the coarse candidates excluded. The
    coarse grid steps 50 rpm; on validation a breakpoint 20 rpm later than its winner
    scored 0.0014 lower, as much as every learned policy's margin over it. Any other
    winner: no refinement (an empty list)."""
    levels, breaks = parse_schedule(winner)
    if len(levels) != 2:
        return []
    stiff, soft = levels
    lo, hi, step = REFINE_RPM
    specs = [f"schedule:{lv}@{breaks[0] + d:g},{soft}"
             for lv in range(max(0, stiff - REFINE_LEVEL_STEP),
                             min(N_LEVELS - 1, stiff + REFINE_LEVEL_STEP) + 1)
             if lv != soft
             for d in range(lo, hi + 1, step) if breaks[0] + d > 0]
    coarse = set(candidates_schedule())
    canonical = [ScheduleLevel.from_spec(s).name for s in specs]
    return [s for s in dict.fromkeys(canonical) if s not in coarse]


# ---------------------------------------------------------------- the rule's bin width
def calibrate_rule_bin_width(g_values: Iterable[float] | np.ndarray) -> float:
    """W = (95th percentile of the positive finite G values) / 11: with level =
    floor(G / W) clamped to 0..11, the uncontrolled machine's G spans all 12 levels."""
    g = np.asarray(list(g_values) if not isinstance(g_values, np.ndarray) else g_values,
                   dtype=float).ravel()
    pos = g[np.isfinite(g) & (g > 0)]
    if pos.size == 0:
        raise ValueError(f"calibrate_rule_bin_width: no positive finite G among "
                         f"{g.size} value(s); need the G of an uncontrolled run")
    return float(np.percentile(pos, RULE_PERCENTILE)) / (N_LEVELS - 1)


def collect_uncontrolled_g(load_set_name: str, seed: int,
                           env_kwargs: Mapping[str, Any] | None = None) -> np.ndarray:
    """``info["G"]`` of every step (not the reset's) of the uncontrolled machine (level 0
    held) on every load of a FIXED load set; load i runs with ``reset(seed=seed + i)``."""
    import gymnasium as gym

    from washenv.policy import PolicyContext
    from washenv_agents.spin_cycle.cycle_baselines import FixedLevel

    refuse_test_split(load_set_name)
    ls = _loads.load_set(load_set_name)
    if ls.kind != "fixed":
        raise ValueError(f"load set {load_set_name!r} is a distribution; G is collected on "
                         "a fixed load set (e.g. validation)")
    out: list[float] = []
    for i, spec in enumerate(ls.loads):
        env = gym.make("washenv/SpinCycle-v0", **{"max_episode_steps": -1, **(env_kwargs or {})})
        try:
            obs, info = env.reset(seed=seed + i, options={"load": spec})
            policy = FixedLevel(0)
            policy.reset(seed + i, PolicyContext.from_env(env))
            while True:
                obs, _, term, trunc, info = env.step(policy.act(obs, info))
                g = info.get("G")
                if g is not None and math.isfinite(float(g)):
                    out.append(float(g))
                if term or trunc:
                    break
        finally:
            env.close()
    return np.asarray(out, dtype=float)


def _harness_evaluate(workers: int, env_kwargs: Mapping[str, Any],
                      results_dir: Path | None) -> EvaluateFn:
    calls = 0

    def run(policies: Sequence[str], split: str, seed: int) -> list[dict[str, Any]]:
        from washenv.evaluation.harness import evaluate
        from washenv.evaluation.run.jobs import EvalConfig

        nonlocal calls
        calls += 1
        cfg = EvalConfig(policies=tuple(policies), loads=split, seed=seed,
                         env_kwargs=dict(env_kwargs), workers=workers, trace_seeds=0)
        if results_dir is not None:
            # The refinement stage keeps its own run beside the grid's, not over it.
            where = Path(results_dir) if calls == 1 else Path(results_dir) / f"stage{calls}"
            return evaluate(cfg, where, overwrite=True)
        with tempfile.TemporaryDirectory(prefix="washenv-tune-") as tmp:
            return evaluate(cfg, Path(tmp) / "eval", overwrite=True)

    return run


def tune_baselines(split: str = "validation", seed: int = 0,
                   out_dir: Path | str = BASELINES_DIR, workers: int = 2,
                   evaluate_fn: EvaluateFn | None = None, criterion: str = "headline", *,
                   collect_g_fn: CollectGFn | None = None,
                   env_kwargs: Mapping[str, Any] | None = None,
                   results_dir: Path | str | None = None) -> dict[str, Any]:
    """Select the three tuned baselines on ``split`` and write their YAML files.

    ``evaluate_fn(policies, split, seed) -> rows`` (default: the evaluation harness, one
    episode per load, episode seeds seed + i, into ``results_dir`` or a temporary
    directory) and ``collect_g_fn(split, seed, env_kwargs) -> G values`` (default
    :func:`collect_uncontrolled_g`) are parameters so tests can inject fakes.
    Returns ``{"rule:calibrated": W, "fixed:best": level, "schedule:tuned": spec}``.
    """
    refuse_test_split(split)
    ls = _loads.load_set(split)
    refuse_test_split(ls.name)  # a path whose set is named test* (its loads unused)
    if ls.kind != "fixed":
        raise ValueError(f"split {split!r}: must be a fixed load set (e.g. validation), "
                         f"not a {ls.kind}")
    env_kwargs = dict(env_kwargs or {})
    collect = collect_g_fn if collect_g_fn is not None else collect_uncontrolled_g
    run = evaluate_fn if evaluate_fn is not None else _harness_evaluate(
        workers, env_kwargs, None if results_dir is None else Path(results_dir))

    g = np.asarray(collect(split, seed, env_kwargs), dtype=float)
    width = float(f"{calibrate_rule_bin_width(g):.6g}")
    rule_cands = [f"rule:bin={width:g}", "rule"]
    fixed = candidates_fixed()
    sched = candidates_schedule()
    rows = run([*fixed, *sched, *rule_cands], split, seed)

    fixed_scores = score_candidates(rows, fixed, criterion)
    sched_scores = score_candidates(rows, sched, criterion)
    rule_scores = score_candidates(rows, rule_cands, criterion)
    best_fixed = select(fixed_scores)
    # Coarse to fine: the grid's winner, then its neighbourhood on the same episodes.
    refined = candidates_schedule_refined(select(sched_scores))
    if refined:
        sched_scores.update(score_candidates(run(refined, split, seed), refined, criterion))
    best_sched = select(sched_scores)
    choices: dict[str, Any] = {
        "rule:calibrated": width,
        "fixed:best": int(best_fixed.partition(":")[2]),
        "schedule:tuned": best_sched.partition(":")[2],
    }

    seeds = sorted({int(r["seed"]) for r in rows}) or [seed + i for i in range(len(ls))]
    common = {
        "selected_on": ls.name,
        "loads": [ld.name for ld in ls.loads],
        "seeds": seeds,
        "date": _dt.datetime.now(_dt.UTC).date().isoformat(),
        "command": command_for(split, seed),
    }
    crit = CRITERION_TEXT.format(criterion=criterion, split=ls.name)
    files = {
        "rule:calibrated": {
            "bin_width": width, **common,
            "criterion": RULE_CRITERION_TEXT.format(criterion=criterion, split=ls.name),
            "g_percentile": RULE_PERCENTILE,
            "g_positive_count": int(np.sum(np.isfinite(g) & (g > 0))),
            "g_count": int(g.size),
            "scores": rule_scores,
        },
        "fixed:best": {"level": choices["fixed:best"], **common, "criterion": crit,
                       "scores": fixed_scores},
        "schedule:tuned": {"schedule": choices["schedule:tuned"], **common,
                           "criterion": crit, "scores": sched_scores},
    }
    out = Path(out_dir)
    for alias, data in files.items():
        stem = TUNED[alias][0]
        header = (f"# {alias}: written by `{common['command']}` (agents/spin_cycle/cycle_tune.py, "
                  f"tune_baselines) on {common['date']}.\n"
                  f"# Selected on the {ls.name} split only; rerun the command rather "
                  "than editing by hand.\n")
        atomic_write_yaml(out / f"{stem}.yaml", data, header)
    return choices


def calibrate_headline(split: str = "validation", seed: int = 0, workers: int = 2,
                       score: str = "headline-v1") -> float | None:
    """Measure the headline score's floor-force reference on ``split`` and freeze it.

    The reference is the uncontrolled machine's mean ``floor_force_rms_n`` over the
    split's loads (episode seeds seed + i), with the env's score switched off. Returns
    the value written, or None when the score file is already calibrated (a frozen score
    is never edited).
    """
    return calibrate_floor_reference(score, split, "uncontrolled", seed=seed, workers=workers,
                                     command=command_for(split, seed))
