"""SpinCycle's baseline selection (agents/spin_cycle/cycle_tune.py): calibration,
selection, the YAML files it writes, and that it never reads a test load."""

from __future__ import annotations

import datetime as dt

import numpy as np
import pytest
import yaml

import washenv.loads
from washenv import baseline_files as tuned
from washenv_agents import tuning
from washenv_agents.damper_schedules import ScheduleLevel
from washenv_agents.registry import make_policy
from washenv_agents.spin_cycle import cycle_tune as tune

COMMAND = "washenv tune --split validation --seed 0"
PROVENANCE = ("selected_on", "seeds", "date", "command", "criterion", "scores")


def test_candidates():
    fixed = tune.candidates_fixed()
    assert fixed == [f"fixed:{k}" for k in range(12)] and fixed[0] == "fixed:0"
    sched = tune.candidates_schedule()
    assert len(sched) == len(set(sched)) == 40 and len(sched) < 45
    assert {"schedule:0@300,11", "schedule:4@450,8", "schedule:11@220,0@350,11",
            "schedule:11@260,4@450,11", "schedule:11@300,0", "schedule:11@400,0"} <= set(sched)
    for spec in [*fixed, *sched]:
        assert make_policy(spec) is not None  # every candidate is a valid policy spec
    assert all(ScheduleLevel.from_spec(s).name == s for s in sched)  # canonical


def test_calibrate_rule_bin_width_exact():
    # positives 1..100 (negatives, zeros and NaN ignored): p95 (linear) = 95.05
    g = np.concatenate([np.arange(1.0, 101.0), [-5.0, -1e6, 0.0, np.nan, np.inf]])
    w = tune.calibrate_rule_bin_width(g)
    assert w == pytest.approx(95.05 / 11, rel=1e-12)
    assert tune.calibrate_rule_bin_width([11.0] * 7) == pytest.approx(1.0)
    # the uncontrolled machine's G then spans the 12 levels
    from washenv_agents.spin_cycle.rule import table1_level

    assert {table1_level(x, w) for x in np.arange(1.0, 101.0)} == set(range(12))


@pytest.mark.parametrize("bad", [[], np.array([]), [0.0, -1.0, -3.0], [np.nan]])
def test_calibrate_rule_bin_width_refuses_no_positive_g(bad):
    with pytest.raises(ValueError, match="positive"):
        tune.calibrate_rule_bin_width(bad)


def test_select_picks_the_minimum_and_breaks_ties_by_order():
    assert tuning.select({"a": 3.0, "b": 1.0, "c": 2.0}) == "b"
    assert tuning.select({"a": 2.0, "b": 1.0, "c": 1.0}) == "b"
    assert tuning.select({"c": 1.0, "b": 1.0, "a": 1.0}) == "c"
    assert tuning.select({"a": None, "b": float("nan"), "c": 5.0}) == "c"  # disqualified
    with pytest.raises(ValueError, match="no candidate"):
        tuning.select({"a": None})


def _fake_rows(policies, split, seed, n_loads=8, unstable=()):
    """Episode rows like the harness's: headline = a known function of the candidate."""
    def headline(p):
        if p == "fixed:3":
            return 1.0
        if p == "fixed:5":
            return 1.0  # tie with fixed:3: the earlier wins
        if p == "fixed:0":
            return 0.5  # best, but unstable below: disqualified
        if p == "schedule:2@350,11":
            return 0.7
        if p == "schedule:11@260,0@450,11":
            return 0.7  # tie, later in the candidate order
        return 3.0 + len(p) / 100

    rows = []
    for p in policies:
        for i in range(n_loads):
            bad = p in unstable and i == 2
            rows.append({"policy": p, "load": f"{split}-{i:02d}", "seed": seed + i,
                         "unstable": bad, "headline": "" if bad else headline(p) + 0.01 * i})
    return rows


def _fake_g(split, seed, env_kwargs):
    return np.concatenate([np.arange(1.0, 101.0), -np.arange(1.0, 50.0)])


def test_tune_baselines_writes_three_files_with_provenance(tmp_path):
    calls = []

    def evaluate_fn(policies, split, seed):
        calls.append((tuple(policies), split, seed))
        return _fake_rows(policies, split, seed, unstable=("fixed:0",))

    choices = tune.tune_baselines("validation", 0, out_dir=tmp_path, evaluate_fn=evaluate_fn,
                                  collect_g_fn=_fake_g)
    w = float(f"{95.05 / 11:.6g}")
    assert choices == {"rule:calibrated": w, "fixed:best": 3,
                       "schedule:tuned": "2@350,11"}
    # The grid, then the neighbourhood of its winner on the same split and seed.
    refined = tune.candidates_schedule_refined("schedule:2@350,11")
    assert len(calls) == 2 and calls[0][1:] == calls[1][1:] == ("validation", 0)
    assert set(calls[0][0]) >= set(tune.candidates_fixed()) | set(tune.candidates_schedule())
    assert list(calls[1][0]) == refined
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "fixed-best.yaml", "rule-calibrated.yaml", "schedule-tuned.yaml"]  # no temp left
    files = {p.stem: yaml.safe_load(p.read_text()) for p in tmp_path.iterdir()}
    for data in files.values():
        assert set(PROVENANCE) <= set(data)
        assert data["selected_on"] == "validation" and data["command"] == COMMAND
        assert data["seeds"] == list(range(8))
        assert data["date"] == dt.datetime.now(dt.UTC).date().isoformat()
        assert isinstance(data["date"], str) and "headline" in data["criterion"]
    assert files["rule-calibrated"]["bin_width"] == w
    assert files["fixed-best"]["level"] == 3
    assert files["schedule-tuned"]["schedule"] == "2@350,11"
    fixed_scores = files["fixed-best"]["scores"]
    assert list(fixed_scores) == tune.candidates_fixed()
    assert fixed_scores["fixed:0"] is None  # an unstable episode disqualifies
    assert fixed_scores["fixed:3"] == pytest.approx(1.035)
    assert list(files["schedule-tuned"]["scores"]) == tune.candidates_schedule() + refined
    assert set(files["rule-calibrated"]["scores"]) == {f"rule:bin={w:g}", "rule"}

    # the registry reads what tune wrote
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(tuned, "BASELINES_DIR", tmp_path)
        assert make_policy("fixed:best").level == 3
        assert make_policy("rule:calibrated").bin_width == w
        assert make_policy("schedule:tuned").breakpoints_rpm == (350.0,)


def test_the_refinement_stage_steps_10_rpm_around_the_grids_winner_and_can_win(tmp_path):
    refined = tune.candidates_schedule_refined("schedule:4@250,11")
    assert {"schedule:4@270,11", "schedule:6@210,11", "schedule:2@290,11"} <= set(refined)
    assert not set(refined) & set(tune.candidates_schedule())  # the grid's are not rerun
    assert len(refined) == 5 * 9 - 2  # 5 stiff levels x 9 breakpoints, less 2@250 and 4@250
    assert tune.candidates_schedule_refined("schedule:11@220,0@350,11") == []
    assert all(lv <= 11 for s in tune.candidates_schedule_refined("schedule:10@250,11")
               for lv in ScheduleLevel.from_spec(s).levels)

    def evaluate_fn(policies, split, seed):
        rows = _fake_rows(policies, split, seed)
        for r in rows:  # a refined neighbour of the grid's winner is better still
            if r["policy"] == "schedule:1@370,11":
                r["headline"] = 0.6
        return rows

    choices = tune.tune_baselines(out_dir=tmp_path, evaluate_fn=evaluate_fn,
                                  collect_g_fn=_fake_g)
    assert choices["schedule:tuned"] == "1@370,11"


def test_tune_baselines_accepts_any_criterion_column_and_names_a_missing_one(tmp_path):
    def evaluate_fn(policies, split, seed):
        rows = _fake_rows(policies, split, seed)
        for r in rows:
            r["j_v"] = r.pop("headline")
        return rows

    choices = tune.tune_baselines(out_dir=tmp_path, evaluate_fn=evaluate_fn,
                                  collect_g_fn=_fake_g, criterion="j_v")
    assert choices["fixed:best"] == 0
    assert "j_v" in yaml.safe_load((tmp_path / "fixed-best.yaml").read_text())["criterion"]
    with pytest.raises(ValueError, match="headline"):
        tune.tune_baselines(out_dir=tmp_path / "x", evaluate_fn=evaluate_fn,
                            collect_g_fn=_fake_g)
    assert not (tmp_path / "x").exists()  # nothing written when scoring fails


@pytest.mark.parametrize("split", ["test", "test-id", "TEST", "configs/loads/test-id.yaml"])
def test_tune_refuses_the_test_splits(tmp_path, split):
    def never(*args):
        raise AssertionError("must not evaluate")

    with pytest.raises(ValueError, match="validation only"):
        tune.tune_baselines(split=split, out_dir=tmp_path, evaluate_fn=never,
                            collect_g_fn=never)
    with pytest.raises(ValueError, match="validation only"):
        tune.collect_uncontrolled_g(split, 0, {})
    assert list(tmp_path.iterdir()) == []


def test_tune_never_reads_a_test_load(tmp_path, monkeypatch):
    requested = []
    real = washenv.loads.load_set

    def recording_load_set(name_or_path):
        requested.append(str(name_or_path))
        return real(name_or_path)

    monkeypatch.setattr(washenv.loads, "load_set", recording_load_set)

    def evaluate_fn(policies, split, seed):
        loads = washenv.loads.load_set(split).loads  # as the harness would
        return _fake_rows(policies, split, seed, n_loads=len(loads))

    def collect_g(split, seed, env_kwargs):
        washenv.loads.load_set(split)
        return _fake_g(split, seed, env_kwargs)

    tune.tune_baselines("validation", 0, out_dir=tmp_path, evaluate_fn=evaluate_fn,
                        collect_g_fn=collect_g)
    assert requested and set(requested) == {"validation"}
    assert not [n for n in requested if n.lower().startswith("test") or "test" in n]
    for alias in ("test", "test-id"):
        with pytest.raises(ValueError, match="validation only"):
            tune.tune_baselines(split=alias, out_dir=tmp_path, evaluate_fn=evaluate_fn,
                                collect_g_fn=collect_g)
    assert set(requested) == {"validation"}  # refused before reading the set


def test_atomic_write_yaml_replaces_without_leaving_temp_files(tmp_path):
    path = tmp_path / "sub" / "a.yaml"
    tuning.atomic_write_yaml(path, {"x": 1}, "# header\n")
    tuning.atomic_write_yaml(path, {"x": 2, "scores": {"schedule:0@300,11": None}})
    assert yaml.safe_load(path.read_text()) == {"x": 2, "scores": {"schedule:0@300,11": None}}
    assert [p.name for p in path.parent.iterdir()] == ["a.yaml"]
