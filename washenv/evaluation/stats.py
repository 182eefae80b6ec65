"""Statistics for the evaluation harness, with seeds as the replication unit.

A result is ``values_by_seed``: for each training seed (an independent replication of
the whole pipeline), the values of its evaluation episodes. The episodes of one seed are
not independent replications (they share the seed's policy), so every interval here
resamples seeds, never episodes: each seed's episodes are first reduced to their mean,
then the seeds' means are bootstrapped (percentile interval), as in Agarwal et al.
(2021, rliable) with runs as the unit.

Input forms: ``{seed: [values...]}`` (ragged allowed; seeds are taken in sorted order
so the result does not depend on insertion order), a 2-D array ``(n_seeds,
n_episodes)``, or a 1-D array of one value per seed.

NaN (and inf) are refused, never averaged: an unstable episode (the simulation blew up,
the tub struck the cabinet) has no meaningful metric value. Filter such episodes out
before calling and report their count beside the statistics.

Numpy (scipy only for :func:`t_interval`'s quantile); deterministic given the ``rng``
(a Generator or an int seed; never the global RNG).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from washenv.metrics import improvement_percent
from washenv.rng import as_rng

__all__ = ["bootstrap_ci", "improvement_percent", "iqm", "iqm_bootstrap_ci", "per_seed_means",
           "summarize", "t_interval"]

ValuesBySeed = Mapping[int, Sequence[float]] | np.ndarray

_NAN_HINT = ("filter unstable (NaN) episodes out before computing statistics and report "
             "how many there were; they must never be averaged silently")


def _finite_array(x: Any, what: str) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what}: must be numbers ({exc})") from None
    if not np.all(np.isfinite(a)):
        n_bad = int(np.count_nonzero(~np.isfinite(a)))
        raise ValueError(f"{what}: {n_bad} value(s) are NaN or inf; {_NAN_HINT}")
    return a


def _as_rng(rng: np.random.Generator | int | None) -> np.random.Generator:
    return as_rng(rng, default_seed=0)


def iqm(x: Any) -> float:
    """Interquartile mean: the mean of the middle 50 % of the values.

    Identical to ``scipy.stats.trim_mean(x, 0.25)`` (rliable's IQM): with n values,
    ``int(0.25 n)`` are cut from each end of the sorted array.
    """
    a = _finite_array(x, "iqm").ravel()
    n = a.size
    if n == 0:
        raise ValueError("iqm: needs at least one value")
    cut = int(0.25 * n)
    return float(np.mean(np.sort(a)[cut:n - cut]))


def per_seed_means(values_by_seed: ValuesBySeed) -> tuple[np.ndarray, int]:
    """The mean of each seed's episodes (seeds in sorted order) and the episode count."""
    if isinstance(values_by_seed, Mapping):
        if not values_by_seed:
            raise ValueError("values_by_seed: needs at least one seed")
        means, n_episodes = [], 0
        for seed in sorted(values_by_seed):
            v = _finite_array(values_by_seed[seed], f"values_by_seed[{seed!r}]").ravel()
            if v.size == 0:
                raise ValueError(f"values_by_seed[{seed!r}]: has no episodes")
            means.append(float(v.mean()))
            n_episodes += v.size
        return np.asarray(means), n_episodes
    a = _finite_array(values_by_seed, "values_by_seed")
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2 or a.shape[0] == 0 or a.shape[1] == 0:
        raise ValueError(f"values_by_seed: an array must be (n_seeds, n_episodes) or "
                         f"(n_seeds,) and non-empty, got shape {a.shape}")
    return a.mean(axis=1), int(a.size)


def bootstrap_ci(values_by_seed: ValuesBySeed,
                 statistic: Callable[[np.ndarray], float] = np.mean,
                 n_boot: int = 2000, confidence: float = 0.95,
                 rng: np.random.Generator | int | None = None) -> tuple[float, float]:
    """Percentile bootstrap interval of ``statistic`` over seeds.

    Each seed's episodes are reduced to their mean; ``n_boot`` times, ``n_seeds`` seed
    means are drawn with replacement and ``statistic`` is applied to them. Returns the
    ``(1 - confidence) / 2`` and ``(1 + confidence) / 2`` percentiles. With a single seed
    the interval is the point itself (no spread can be estimated from one replication).
    """
    if not isinstance(n_boot, int | np.integer) or isinstance(n_boot, bool) or n_boot < 1:
        raise ValueError(f"n_boot = {n_boot!r}: must be a positive integer")
    if not isinstance(confidence, int | float) or not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence = {confidence!r}: must be in (0, 1)")
    means, _ = per_seed_means(values_by_seed)
    g = _as_rng(rng)
    idx = g.integers(0, means.size, size=(int(n_boot), means.size))
    resampled = means[idx]
    if statistic is np.mean:
        stats = resampled.mean(axis=1)
    else:
        stats = np.fromiter((statistic(row) for row in resampled), dtype=float,
                            count=int(n_boot))
    stats = _finite_array(stats, "bootstrap_ci: statistic")
    alpha = (1.0 - confidence) / 2.0
    low, high = np.quantile(stats, [alpha, 1.0 - alpha])
    return float(low), float(high)


def summarize(values_by_seed: ValuesBySeed, rng: np.random.Generator | int | None = None,
              *, n_boot: int = 2000, confidence: float = 0.95,
              iqm_ci: bool = False) -> dict[str, float | int]:
    """Seed-level summary of one metric.

    ``mean``, ``iqm`` and ``std`` (ddof 1; 0 with a single seed) are over the per-seed
    means; ``ci_low``/``ci_high`` are :func:`bootstrap_ci` of the mean over seeds
    (and, with ``iqm_ci``, ``iqm_ci_low``/``iqm_ci_high`` the same for the IQM);
    ``n_episodes`` counts all episodes of all seeds.
    """
    means, n_episodes = per_seed_means(values_by_seed)
    g = _as_rng(rng)
    low, high = bootstrap_ci(values_by_seed, np.mean, n_boot, confidence, g)
    out: dict[str, float | int] = {
        "mean": float(means.mean()),
        "iqm": iqm(means),
        "ci_low": low,
        "ci_high": high,
        "n_seeds": int(means.size),
        "n_episodes": int(n_episodes),
        "std": float(means.std(ddof=1)) if means.size > 1 else 0.0,
    }
    if iqm_ci:
        out["iqm_ci_low"], out["iqm_ci_high"] = iqm_bootstrap_ci(means, n_boot, confidence, g)
    return out


def iqm_bootstrap_ci(means: np.ndarray, n_boot: int = 2000, confidence: float = 0.95,
                     rng: np.random.Generator | int | None = None) -> tuple[float, float]:
    """Percentile bootstrap interval of the IQM of per-seed means (vectorised: each
    resample is sorted and its middle half averaged, as :func:`iqm` does)."""
    m = _finite_array(means, "iqm_bootstrap_ci").ravel()
    n = m.size
    idx = _as_rng(rng).integers(0, n, size=(int(n_boot), n))
    cut = int(0.25 * n)
    stats = np.sort(m[idx], axis=1)[:, cut:n - cut].mean(axis=1)
    alpha = (1.0 - confidence) / 2.0
    low, high = np.quantile(stats, [alpha, 1.0 - alpha])
    return float(low), float(high)


def t_interval(values: list[float]) -> dict[str, Any]:
    """Mean and Student-t 95 % interval of independent replications (here: seeds)."""
    from scipy import stats as st  # scipy only where a t-quantile is needed

    x = np.asarray(values, dtype=float)
    n = len(x)
    mean = float(x.mean())
    half = float(st.t.ppf(0.975, n - 1) * x.std(ddof=1) / math.sqrt(n)) if n > 1 else 0.0
    return {"mean": mean, "ci_low": mean - half, "ci_high": mean + half, "n_seeds": n,
            "per_seed": x.tolist()}
