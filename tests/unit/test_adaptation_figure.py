"""The adaptation figure: which loads it shows, their unbalance, and what it draws."""

from __future__ import annotations

import numpy as np
import pytest

from washenv.evaluation.report.decision_figures import (
    adaptation_figure,
    spread_loads,
    unbalance_kgm,
)
from washenv.loads import LoadSpec, UnbalanceLump


def test_unbalance_is_the_vector_sum_of_the_lumps():
    one = LoadSpec(lumps=(UnbalanceLump(0.5, 0.22, 0.0, 0.0),))
    assert unbalance_kgm(one) == pytest.approx(0.11)
    opposed = LoadSpec(lumps=(UnbalanceLump(0.5, 0.2, -0.8, 0.0),
                              UnbalanceLump(0.5, 0.2, 0.8, 180.0)))
    assert unbalance_kgm(opposed) == pytest.approx(0.0, abs=1e-12)
    square = LoadSpec(lumps=(UnbalanceLump(0.3, 0.2, 0.0, 0.0),
                             UnbalanceLump(0.4, 0.2, 0.0, 90.0)))
    assert unbalance_kgm(square) == pytest.approx(0.2 * 0.5)  # a 3-4-5 triangle


def test_spread_takes_the_extremes_and_even_ranks_between():
    unbalance = {f"l{i}": float(u) for i, u in enumerate([5, 1, 9, 3, 7, 2, 8])}
    assert spread_loads(unbalance) == ["l1", "l3", "l4", "l2"]  # 1, 3, 7, 9 of 1..9
    assert spread_loads({"a": 2.0, "b": 1.0}) == ["b", "a"]


def test_the_figure_has_a_panel_per_group_and_skips_without_one(tmp_path):
    rpm = np.linspace(200, 900, 50)
    traces = [{"policy": p, "load": ld, "drum_rpm": rpm,
               "level": np.stack([np.where(rpm < 250, k, 11)] * 2, axis=1).astype(float)}
              for k, ld in enumerate(("a", "b", "c")) for p in ("ppo:m/s0", "ppo:m/s1",
                                                                  "schedule:tuned")]
    unbalance = {"a": 0.1, "b": 0.2, "c": 0.3, "absent": 0.5}
    path = adaptation_figure(traces, unbalance, {"ppo:m/s0": "PPO-x", "ppo:m/s1": "PPO-x"},
                             tmp_path / "adaptation.png")
    assert path is not None and path.stat().st_size > 10_000
    assert adaptation_figure(traces, unbalance, {}, tmp_path / "none.png") is None
    assert not (tmp_path / "none.png").exists()


def test_a_group_is_drawn_by_its_lowest_training_seed():
    from washenv.evaluation.report.decision_figures import _first_seeds

    traces = [{"policy": f"ppo:m/x-seed{k}", "load": "a"} for k in (10, 2, 3)]
    group_of = {t["policy"]: "PPO-x" for t in traces}
    assert _first_seeds(traces, group_of) == {"PPO-x": "ppo:m/x-seed2"}
