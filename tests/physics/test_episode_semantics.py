"""What a comparison rests on: the return of the ``headline`` reward is minus the score,
and every reported metric comes from one reference chain, whatever the policy reads.
"""

from __future__ import annotations

import numpy as np
import pytest
from _support import make_env

from washenv.loads import LoadSpec, UnbalanceLump

SHORT = {"ramp": {"start_rpm": 200, "end_rpm": 300, "duration": 3.0}}
#: 1.4 kg at the drum wall on the softest level strikes the bump stop within 3 s.
STRIKER = LoadSpec(lumps=(UnbalanceLump(mass=1.4, radius=0.24),), name="striker")


def _episode(level: int, load: LoadSpec | None = None, **kwargs):
    env = make_env(max_episode_steps=-1, profile=SHORT, **kwargs)
    env.reset(seed=7, options=None if load is None else {"load": load})
    rewards = []
    while True:
        _, r, term, trunc, info = env.step(level)
        rewards.append(r)
        if term or trunc:
            break
    env.close()
    return rewards, info["episode_summary"], (term, trunc)


@pytest.mark.parametrize("level, load", [(0, None), (11, STRIKER)],
                         ids=["whole episode", "with strikes"])
def test_the_headline_return_is_minus_the_headline_score(level, load):
    rewards, summary, (term, trunc) = _episode(level, load, reward="headline")
    assert term and not trunc and summary["charged_steps"] == 0
    if load is STRIKER:
        assert summary["strikes"] >= 1 and summary["strike_impulse_ns"] > 0
    assert sum(rewards) == pytest.approx(-summary["headline"], rel=1e-9)
    # dense: every step carries its share, none is zero
    assert all(r < 0 for r in rewards)


def test_ending_early_still_never_pays_with_the_telescoping_reward():
    # the same striking episode, ended at its first strike: the rest is charged
    ended, summary, _ = _episode(11, STRIKER, reward="headline", terminate_on=["tub_strike"])
    whole, _, _ = _episode(11, STRIKER, reward="headline")
    assert summary["charged_steps"] > 0
    assert sum(ended) < sum(whole)


@pytest.mark.parametrize("level", [0, 6])
def test_metrics_do_not_depend_on_the_policy_timing(level):
    """The paper's timing (0.6 s decisions, 0.3 s IMU, history 2) against the rl timing
    (0.1 s decisions and IMU, history 3, window RMS): the same plant and sensor, so a
    fixed level must report the same J_v, J_omega and headline, to the bit."""
    _, paper, _ = _episode(level, config="paper")
    _, rl, _ = _episode(level, config="rl")
    _, odd, _ = _episode(level, control_period=0.5, imu_period=0.25, history=1)
    keys = [k for k in paper if k.startswith(("J_v_", "J_omega")) or k in (
        "headline", "n_samples", "floor_force_rms_n", "slip_mm", "strike_impulse_ns")]
    assert len(keys) == 13
    for other in (rl, odd):
        assert {k: other[k] for k in keys} == {k: paper[k] for k in keys}


def test_the_policy_observes_its_own_period_while_info_reports_the_reference():
    env = make_env(max_episode_steps=-1, profile=SHORT, config="rl")
    env.reset(seed=3)
    plant = env.unwrapped.plant
    for _ in range(6):  # 0.6 s: six policy samples, two reference samples
        _, _, _, _, info = env.step(0)
    assert len(plant.imu_samples) == 7 and len(plant.reference_samples) == 3
    assert plant.reference.period == pytest.approx(0.3)
    ref = plant.reference_samples
    # the reference's rate is the mean of the three 0.1 s means over the same codes
    rates = np.array([s.rate_dps for s in plant.imu_samples[4:7]])
    np.testing.assert_allclose(ref[2].rate_dps, rates.mean(axis=0), rtol=1e-12, atol=1e-12)
    from washenv import metrics

    j = [metrics.vibration_j(s.theta_deg, s.alpha_dps2) for s in ref[-2:]]
    assert info["G"] == pytest.approx((j[1] - j[0]) / 0.3)
    env.close()
