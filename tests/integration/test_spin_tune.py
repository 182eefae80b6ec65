"""SpinControl's baselines are chosen on validation only, and the oracle is derived from
its plans' own episodes."""

from __future__ import annotations

import pytest

import washenv_agents.spin_control.control_tune as spin_tune
from washenv.evaluation.run.oracle import ORACLE, oracle_grid, oracle_rows


@pytest.mark.parametrize("split", ["spin-test", "spin-test-id", "test"])
def test_tuning_and_calibration_refuse_a_test_split_before_reading_a_load(split, monkeypatch):
    def never(*args, **kwargs):
        raise AssertionError("a test split was evaluated")

    monkeypatch.setattr(spin_tune, "_harness", never)
    monkeypatch.setattr(spin_tune._loads, "load_set", never)
    with pytest.raises(ValueError, match="test"):
        spin_tune.tune_spin(split, evaluate_fn=never, results_dir=None)
    with pytest.raises(ValueError, match="test"):
        spin_tune.calibrate_spin(split)


def test_tuning_picks_the_best_candidates_of_its_own_episodes(monkeypatch, tmp_path):
    """A fake evaluation whose scores are known: cap 1100 wins, each firmware stage keeps
    its first candidate (the scores rise with the candidate's place in its batch), a
    vibration check is kept only if it scores better than none."""
    calls = []

    def fake(policies, split, seed):
        calls.append((tuple(policies), split))
        rows = []
        for i, p in enumerate(policies):
            if p.startswith("cap"):
                score = 5.0 - (p == "cap:1100") - 0.001 * i
            else:  # a check lowers the score: firmware:vibration keeps one
                score = 3.0 + i - (0.5 if "check_rpm=300,until_rpm=300" in p else 0.0)
            rows += [{"policy": p, "load": f"l{k}", "seed": k, "headline": score,
                      "unstable": False} for k in range(3)]
        return rows

    cache = tmp_path / "cache"
    choices = spin_tune.tune_spin("spin-validation", out_dir=tmp_path, evaluate_fn=fake,
                                  results_dir=cache)
    assert choices["cap:best"] == 1100.0
    assert all(split == "spin-validation" for _, split in calls)
    first_rule = spin_tune.firmware_rules()[0]
    assert choices["firmware"]["attempts"] == first_rule.attempts  # stage 1's lowest
    assert choices["firmware"]["vibration"] is None
    assert choices["firmware:vibration"]["vibration"]["check_rpm"] == 300.0
    text = (tmp_path / "spin-firmware.yaml").read_text()
    assert "selected_on: spin-validation" in text and "stage_4_attempts_scores" in text
    assert "stage_2_plateau_scores" in (tmp_path / "spin-firmware-vibration.yaml").read_text()
    # stage 4 reaches past stage 1's attempts, and no candidate is scored twice
    assert max(spin_tune.FINE_ATTEMPTS) > max(p.attempts for p in spin_tune.firmware_rules())
    scored = [p for call, _ in calls for p in call]
    assert len(scored) == len(set(scored))
    assert {(p.settle_steps, p.measure_steps) for p in spin_tune.firmware_rules()} == set(
        spin_tune.RULE_MEASUREMENTS)
    # Resumable: a second run reads every score from the cache and evaluates nothing.
    n = len(calls)
    again = spin_tune.tune_spin("spin-validation", out_dir=tmp_path, evaluate_fn=fake,
                                results_dir=cache)
    assert again == choices and len(calls) == n


def test_the_oracle_takes_each_loads_best_plan_by_its_mean_over_seeds():
    grid = oracle_grid("washenv/SpinControl-v1")
    assert len(grid) == 28 and "plan:0@1400" in grid and "plan:0@1400/0@400" in grid
    assert "plan:8<0.12,0.15@1400|93" in grid and "plan:8<0.16@1400|93" in grid
    assert "plan:8<0.12,0.15@800|93" in grid
    assert len(set(grid)) == len(grid)
    rows = []
    for plan, by_seed in (("plan:0@1400", (1.0, 9.0)), ("plan:0@800", (4.0, 4.0))):
        rows += [{"policy": plan, "load": "a", "seed": s, "headline": v, "unstable": False}
                 for s, v in enumerate(by_seed)]
    rows += [{"policy": "full", "load": "a", "seed": 0, "headline": 2.0, "unstable": False}]
    oracle, choices = oracle_rows(rows)
    # plan:0@1400 is best on seed 0 but worse on average: the oracle does not know the draw
    assert choices["a"]["plan"] == "plan:0@800" and choices["a"]["mean"] == 4.0
    assert [r["policy"] for r in oracle] == [ORACLE, ORACLE]


def _drive(policy, load, seed=0, budget_s=12.0):
    """One SpinControl episode of ``policy``; its redistributions and each step's true
    unbalance."""
    import gymnasium as gym

    import washenv  # noqa: F401
    from washenv.policy import PolicyContext

    env = gym.make("washenv/SpinControl-v1", max_episode_steps=-1, budget_s=budget_s)
    try:
        obs, info = env.reset(seed=seed, options={"load": load})
        policy.reset(seed, PolicyContext.from_env(env))
        truths = [info["privileged"]["unbalance_kgm"]]
        while True:
            obs, _, term, trunc, info = env.step(policy.act(obs, info))
            truths.append(info["privileged"]["unbalance_kgm"])
            if term or trunc:
                return info["episode_summary"]["redistributions"], truths
    finally:
        env.close()


def test_a_privileged_plan_stops_redistributing_once_the_true_unbalance_is_low():
    """plan:K<U@R: with U above the load's unbalance it never redistributes; with U
    below anything reachable it redistributes K times, like plan:K@R."""
    from washenv.loads.wet import WetLoad, WetLump
    from washenv_agents.registry import make_policy

    load = WetLoad(4.0, 1.1, (WetLump(0.4, 0.22, 0.5, 0.0),), 0.55, "one-lump")
    u0 = load.unbalance_moment()
    never, truths = _drive(make_policy(f"plan:2<{u0 * 1.5:.3f}@400"), load)
    assert never == 0 and truths[0] == pytest.approx(u0, rel=1e-6)
    always, _ = _drive(make_policy("plan:2<0.001@400"), load)
    assert always == 2


def test_a_fallback_plan_stays_at_the_plateau_only_when_the_unbalance_stays_high():
    """plan:K<U@R|F: when K redistributions leave the true unbalance above U it holds F
    instead of spinning up to R; below U it spins up like plan:K<U@R."""
    import gymnasium as gym

    import washenv  # noqa: F401
    from washenv.loads.wet import WetLoad, WetLump
    from washenv.policy import PolicyContext
    from washenv_agents.registry import make_policy

    load = WetLoad(4.0, 1.1, (WetLump(0.4, 0.22, 0.5, 0.0),), 0.55, "one-lump")
    u0 = load.unbalance_moment()
    for spec, top in ((f"plan:0<{u0 / 2:.3f}@400|93", 93.0), (f"plan:0<{u0 * 2:.3f}@400|93",
                                                              400.0)):  # set-points both
        policy = make_policy(spec)
        env = gym.make("washenv/SpinControl-v1", max_episode_steps=-1, budget_s=15.0)
        try:
            obs, info = env.reset(seed=0, options={"load": load})
            policy.reset(0, PolicyContext.from_env(env))
            while True:
                obs, _, term, trunc, info = env.step(policy.act(obs, info))
                if term or trunc:
                    break
            assert info["episode_summary"]["top_rpm"] == top, spec  # a set-point, exactly
        finally:
            env.close()


def test_a_privileged_plan_names_its_fields_and_its_env():
    from washenv_agents.registry import make_policy
    from washenv_agents.spin_control.control_baselines import _true_unbalance

    for bad in ("plan:2<0@400", "plan:2<x@400", "plan:2<2@400", "plan:2@400|93",
                "plan:2<0.1@400|0", "plan:2<0.1@400|x", "plan:2<0.1,0@400",
                "plan:2<0.1,2@400", "plan:2<0.1@450"):
        with pytest.raises(ValueError, match="true static unbalance"):
            make_policy(bad)
    assert make_policy("plan:1<0.1@800").name == "plan:1<0.1@800"
    assert make_policy("plan:8<0.1,0.15@1400|93").name == "plan:8<0.1,0.15@1400|93"
    with pytest.raises(ValueError, match="SpinControl-v1 only"):
        _true_unbalance({})  # SpinCycle's info has no privileged block
