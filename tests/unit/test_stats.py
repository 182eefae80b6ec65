"""Seed-level statistics: IQM, the seed bootstrap, summaries and NaN refusal."""

from __future__ import annotations

import numpy as np
import pytest

from washenv import metrics
from washenv.evaluation.stats import estimators as stats
from washenv.evaluation.stats.estimators import bootstrap_ci, improvement_percent, iqm, summarize


def test_iqm_of_known_arrays():
    assert iqm([-100, 0, 1, 2, 3, 4, 5, 100]) == pytest.approx(2.5)
    assert iqm([1, 2, 3, 4]) == pytest.approx(2.5)
    assert iqm([7.0]) == 7.0
    # n = 10: int(2.5) = 2 cut from each end
    assert iqm([0, 0, 1, 2, 3, 4, 5, 6, 1000, 1000]) == pytest.approx(3.5)


@pytest.mark.parametrize("n", [1, 2, 3, 5, 7, 10, 33, 100])
def test_iqm_matches_scipy_trim_mean(n):
    from scipy import stats as scipy_stats  # rliable's definition of the IQM

    x = np.random.default_rng(n).standard_cauchy(n)
    assert iqm(x) == pytest.approx(scipy_stats.trim_mean(x, 0.25), rel=1e-12, abs=1e-12)


def _two_level(n_seeds, n_episodes, seed=0, seed_sd=1.0, episode_sd=1.0):
    rng = np.random.default_rng(seed)
    offsets = rng.normal(0.0, seed_sd, size=(n_seeds, 1))
    return offsets + rng.normal(0.0, episode_sd, size=(n_seeds, n_episodes))


def test_bootstrap_ci_contains_the_mean_and_is_reproducible():
    data = {s: list(row) for s, row in enumerate(_two_level(10, 8, seed=1))}
    lo, hi = bootstrap_ci(data, rng=np.random.default_rng(5))
    mean = summarize(data, rng=5)["mean"]
    assert lo < mean < hi
    assert (lo, hi) == bootstrap_ci(data, rng=np.random.default_rng(5))
    assert (lo, hi) == bootstrap_ci(data, rng=5)
    assert (lo, hi) != bootstrap_ci(data, rng=6)


def test_bootstrap_ci_does_not_depend_on_seed_order():
    data = {s: list(row) for s, row in enumerate(_two_level(6, 4, seed=2))}
    reordered = dict(reversed(list(data.items())))
    assert bootstrap_ci(data, rng=1) == bootstrap_ci(reordered, rng=1)


def test_bootstrap_ci_narrows_with_more_seeds():
    widths = []
    for n_seeds in (5, 20, 80):
        lo, hi = bootstrap_ci(_two_level(n_seeds, 5, seed=3), rng=0)
        widths.append(hi - lo)
    assert widths[0] > widths[1] > widths[2]
    assert widths[0] > 2.5 * widths[2]


def test_seeds_not_episodes_are_the_unit():
    # Two seeds with constant episodes 0 and 1: resampling two seeds gives means
    # 0, 0.5, 1 with probabilities 1/4, 1/2, 1/4, so the 95 % interval is [0, 1]. An
    # episode bootstrap of the same 200 values would give about 0.5 +/- 0.07.
    lo, hi = bootstrap_ci({0: [0.0] * 100, 1: [1.0] * 100}, rng=0)
    assert (lo, hi) == (0.0, 1.0)
    # Same data model, seed offsets -1 and +1 with episode noise: 2 seeds x 100 episodes
    # give an interval spanning the two seeds (an episode bootstrap would give about
    # +/- 0.14), 100 seeds x 2 episodes a narrow one.
    rng = np.random.default_rng(4)
    offsets = np.where(np.arange(100) % 2 == 0, -1.0, 1.0)[:, None]
    wide = bootstrap_ci(offsets[:2] + rng.normal(0.0, 1.0, size=(2, 100)), rng=0)
    narrow = bootstrap_ci(offsets + rng.normal(0.0, 1.0, size=(100, 2)), rng=0)
    assert wide[1] - wide[0] > 1.5
    assert narrow[1] - narrow[0] < 0.6
    assert wide[1] - wide[0] > 3 * (narrow[1] - narrow[0])


def test_seed_episodes_stay_together():
    # One seed with many episodes must not outweigh others: the interval of the mean
    # over seeds uses per-seed means, so seed 0's 1000 episodes count once.
    data = {0: [10.0] * 1000, 1: [0.0], 2: [0.0], 3: [0.0]}
    s = summarize(data, rng=0)
    assert s["mean"] == pytest.approx(2.5)
    assert s["n_seeds"] == 4 and s["n_episodes"] == 1003


def test_bootstrap_with_another_statistic():
    data = _two_level(30, 3, seed=5)
    lo, hi = bootstrap_ci(data, statistic=iqm, n_boot=500, rng=0)
    point = iqm(data.mean(axis=1))
    assert lo <= point <= hi
    lo2, hi2 = bootstrap_ci(data, statistic=np.median, confidence=0.5, rng=0)
    assert hi2 - lo2 < hi - lo


def test_bootstrap_never_touches_the_global_rng():
    np.random.seed(0)
    before = np.random.get_state()[1].copy()
    a = bootstrap_ci(_two_level(5, 5), rng=3)
    np.random.seed(99)
    b = bootstrap_ci(_two_level(5, 5), rng=3)
    assert a == b
    np.random.seed(0)
    bootstrap_ci(_two_level(5, 5), rng=3)
    assert np.array_equal(before, np.random.get_state()[1])


def test_summarize_fields():
    data = {3: [1.0, 3.0], 1: [2.0, 2.0], 2: [4.0, 6.0]}
    s = summarize(data, rng=0)
    assert set(s) == {"mean", "iqm", "ci_low", "ci_high", "n_seeds", "n_episodes", "std"}
    assert s["mean"] == pytest.approx(3.0)
    assert s["iqm"] == pytest.approx(3.0)  # seed means 2, 2, 5: int(0.75) = 0 cut
    assert s["std"] == pytest.approx(np.std([2.0, 2.0, 5.0], ddof=1))
    assert (s["n_seeds"], s["n_episodes"]) == (3, 6)
    assert s["ci_low"] <= s["mean"] <= s["ci_high"]
    one = summarize({0: [1.0, 2.0]}, rng=0)
    assert (one["ci_low"], one["ci_high"], one["std"]) == (None, None, 0.0)  # one seed


def test_array_forms():
    a = _two_level(6, 4, seed=7)
    as_dict = {i: list(row) for i, row in enumerate(a)}
    assert summarize(a, rng=2) == summarize(as_dict, rng=2)
    per_seed = a.mean(axis=1)
    assert bootstrap_ci(per_seed, rng=2) == bootstrap_ci(a, rng=2)


@pytest.mark.parametrize("bad", [
    {0: [1.0, float("nan")], 1: [2.0]},
    np.array([[1.0, 2.0], [np.nan, 3.0]]),
    {0: [1.0], 1: [float("inf")]},
])
def test_nan_is_refused_with_advice(bad):
    for call in (lambda: bootstrap_ci(bad, rng=0), lambda: summarize(bad, rng=0)):
        with pytest.raises(ValueError, match="unstable"):
            call()
    with pytest.raises(ValueError, match="report"):
        iqm([1.0, float("nan")])


@pytest.mark.parametrize("bad", [{}, {0: []}, np.zeros((0, 3)), np.zeros((2, 2, 2))])
def test_empty_or_malformed_input_raises(bad):
    with pytest.raises(ValueError):
        summarize(bad, rng=0)


def test_bad_arguments_raise():
    data = {0: [1.0], 1: [2.0]}
    with pytest.raises(ValueError, match="confidence"):
        bootstrap_ci(data, confidence=1.5, rng=0)
    with pytest.raises(ValueError, match="n_boot"):
        bootstrap_ci(data, n_boot=0, rng=0)
    with pytest.raises(TypeError):
        bootstrap_ci(data, rng="seed")  # type: ignore[arg-type]


def test_improvement_percent_is_the_metrics_one():
    assert improvement_percent is metrics.improvement_percent
    assert "improvement_percent" in stats.__all__
    assert improvement_percent(0.23, 0.95) == pytest.approx(75.789, abs=1e-3)
