"""What both tasks' baseline tuning shares: scoring candidates on their episodes, selecting
the lowest, refusing a held-out split, writing the chosen YAML atomically and freezing a
score's floor-force reference.

SpinCycle's tuning is :mod:`washenv_agents.spin_cycle.cycle_tune`, SpinControl's
:mod:`washenv_agents.spin_control.control_tune`.
"""

from __future__ import annotations

import datetime as _dt
import math
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

import washenv.loads as _loads


def _truthy(value: Any) -> bool:
    if isinstance(value, str):
        return value.strip().lower() in ("true", "1", "yes")
    return bool(value)


def score_candidates(rows: Iterable[Mapping[str, Any]], candidates: Sequence[str],
                     criterion: str = "headline") -> dict[str, float | None]:
    """candidate -> mean of ``criterion`` over its episodes, or None (disqualified) when
    any of its episodes is unstable. ValueError when a candidate has no row or the
    column is missing or not a number."""
    by: dict[str, list[Mapping[str, Any]]] = {c: [] for c in candidates}
    for r in rows:
        if r["policy"] in by:
            by[r["policy"]].append(r)
    scores: dict[str, float | None] = {}
    for c in candidates:
        rs = by[c]
        if not rs:
            raise ValueError(f"candidate {c!r}: no episode in the evaluation's rows")
        if any(_truthy(r.get("unstable")) for r in rs):
            scores[c] = None
            continue
        if criterion not in rs[0]:
            raise ValueError(f"criterion column {criterion!r} is not in the evaluation's "
                             f"rows; columns: {sorted(rs[0])}")
        try:
            vals = [float(r[criterion]) for r in rs]
        except (TypeError, ValueError):
            raise ValueError(f"candidate {c!r}: column {criterion!r} is not a number in "
                             "every stable episode") from None
        scores[c] = float(np.mean(vals))
    return scores


def select(scores: Mapping[str, float | None]) -> str:
    """The candidate with the lowest score (lower is better); ties go to the earlier
    candidate in ``scores``' order. None or NaN scores (disqualified) are skipped."""
    best: str | None = None
    best_score = math.inf
    for cand, s in scores.items():
        if s is None or math.isnan(s):
            continue
        if best is None or s < best_score:
            best, best_score = cand, s
    if best is None:
        raise ValueError(f"no candidate qualifies (every one disqualified or unscored): "
                         f"{list(scores)}")
    return best


def refuse_test_split(split: str) -> None:
    if _loads.is_test_split(split):
        raise ValueError(f"split {split!r}: baselines are selected on validation only; a "
                         "split whose name starts with 'test' is held out")


def atomic_write_yaml(path: Path, data: Mapping[str, Any], header: str = "") -> None:
    """Write YAML so that readers see the old file or the new one, never a part."""
    from washenv.io import atomic_write_text

    text = header + yaml.safe_dump(dict(data), sort_keys=False, default_flow_style=False)
    atomic_write_text(Path(path), text)


def calibrate_floor_reference(score: str, split: str, policy: str, *, seed: int, workers: int,
                              command: str, episodes: int | None = None) -> float | None:
    """Freeze score ``score``'s floor reference: ``policy``'s mean ``floor_force_rms_n``
    over ``episodes`` episodes on ``split`` (default: one per load; episode seeds
    seed + i), with the env's score switched off; ``command`` is recorded as what wrote
    it. None when it is already calibrated."""
    from washenv.evaluation.harness import evaluate
    from washenv.evaluation.run.jobs import EvalConfig
    from washenv.params import config_file, read_yaml_mapping
    from washenv.score import SCORE_DIR, write_calibration

    refuse_test_split(split)
    path = config_file(score, SCORE_DIR, "score")
    if read_yaml_mapping(path, "score constants").get("floor_force_ref_n") is not None:
        return None
    ls = _loads.load_set(split)
    refuse_test_split(ls.name)
    cfg = EvalConfig(policies=(policy,), loads=split, seed=seed, workers=workers,
                     episodes=episodes, trace_seeds=0, env_kwargs={"score": None})
    with tempfile.TemporaryDirectory() as tmp:
        rows = evaluate(cfg, Path(tmp) / "eval", overwrite=True)
    values = [float(r["floor_force_rms_n"]) for r in rows if not _truthy(r["unstable"])]
    if len(values) != len(rows) or not values:
        raise ValueError(f"calibrating {score}: {len(rows) - len(values)} of {len(rows)} "
                         f"`{policy}` episodes on {split} were unstable")
    ref = float(np.mean(values))
    write_calibration(path, ref, {
        "measured_on": ls.name, "policy": policy, "episodes": len(rows),
        "seeds": f"{seed}..{seed + len(rows) - 1}",
        "per_episode_n": "[" + ", ".join(f"{v:.2f}" for v in values) + "]",
        "date": _dt.datetime.now(_dt.UTC).date().isoformat(), "command": command})
    return ref
