"""The trace files of an evaluation directory read back, and the traces its figures show
(one per policy, of one load)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from washenv.evaluation.canvas import UNCONTROLLED, ordered_unique
from washenv.evaluation.schema import TRACE_KEYS, parse_trace_stem


def _str0(a: Any) -> str:
    arr = np.asarray(a)
    return str(arr.item() if arr.ndim == 0 else arr.ravel()[0])


def load_trace(path: Path | str) -> dict[str, Any]:
    """Load one trace npz into a dict of arrays plus ``policy``, ``load`` (str) and
    ``seed`` (int or None, from the file name ``<slug>__<load>__<seed>.npz`` or a
    ``seed`` array).

    ``theta_deg`` and ``alpha_dps2`` come back as (n, 3), ``level`` as (n, 2). Missing
    arrays are simply absent from the dict. Raises FileNotFoundError for a missing file.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such trace file")
    out: dict[str, Any] = {"path": path}
    with np.load(path, allow_pickle=False) as z:
        for k in TRACE_KEYS:
            if k in z.files:
                out[k] = np.asarray(z[k], dtype=float)
        name_policy, name_load, name_seed = parse_trace_stem(path.stem)
        out["policy"] = _str0(z["policy"]) if "policy" in z.files else name_policy
        out["load"] = _str0(z["load"]) if "load" in z.files else name_load
        seed: int | None = None
        if "seed" in z.files:
            try:
                seed = int(np.asarray(z["seed"]).item())
            except (TypeError, ValueError):
                seed = None
        out["seed"] = name_seed if seed is None else seed
    for k in ("theta_deg", "alpha_dps2", "level"):
        if k in out and out[k].ndim == 1:
            out[k] = out[k].reshape(-1, 1)
    if "t" not in out:
        n = next((len(out[k]) for k in TRACE_KEYS if k in out), 0)
        out["t"] = np.arange(n, dtype=float)
    return out


def select_traces(traces: Sequence[dict[str, Any]],
                  episodes: Sequence[dict[str, str]]) -> tuple[str, list[dict[str, Any]]]:
    """The chosen load (the first load of the run with a recorded trace) and, for it,
    one trace per policy (seed 0, else the lowest seed), ``uncontrolled`` first, then
    in the policies' order of episodes.csv (else of the file names)."""
    trace_loads = ordered_unique(tr["load"] for tr in traces)
    run_loads = ordered_unique(r.get("load", "") for r in episodes)
    loads = [ld for ld in run_loads if ld in trace_loads] + \
        [ld for ld in trace_loads if ld not in run_loads]
    load = loads[0]
    order = ordered_unique([r.get("policy", "") for r in episodes] +
                            [tr["policy"] for tr in traces])
    chosen: dict[str, dict[str, Any]] = {}
    for tr in traces:
        if tr["load"] != load:
            continue
        best = chosen.get(tr["policy"])
        key = (tr["seed"] != 0, tr["seed"] if tr["seed"] is not None else math.inf)
        if best is None or key < (best["seed"] != 0,
                                  best["seed"] if best["seed"] is not None else math.inf):
            chosen[tr["policy"]] = tr
    policies = sorted(chosen, key=lambda p: (p != UNCONTROLLED, order.index(p)))
    return load, [chosen[p] for p in policies]
