"""washenv/SpinControl-v0: spaces, the return identity, the water in the plant,
catastrophes charged, bad input refused."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pybullet as pb
import pytest

import washenv  # noqa: F401  (registers the ids)
from washenv.envs.spin_control_v0 import SpinControlEnv
from washenv.loads.wet import WetLoad, WetLump

SHORT = {"budget_s": 6.0}  # 20 steps of 0.3 s
LOAD = WetLoad(4.0, 1.1, (WetLump(0.4, 0.22, 0.5, 0.0),), 0.55, "test-load")


def _make(**kwargs):
    return gym.make("washenv/SpinControl-v0", max_episode_steps=-1, **{**SHORT, **kwargs})


def _episode(env, actions, seed=0, load=LOAD):
    obs, info = env.reset(seed=seed, options={"load": load})
    rewards, infos = [], [info]
    k = 0
    while True:
        obs, r, term, trunc, info = env.step(np.array(actions(k, info)))
        rewards.append(r)
        infos.append(info)
        k += 1
        if term or trunc:
            return rewards, infos, (term, trunc)


def test_spaces_and_the_checkers():
    from gymnasium.utils.env_checker import check_env

    env = SpinControlEnv(**SHORT)
    assert env.action_space == gym.spaces.MultiDiscrete([12, 4])
    names = env.observation_names
    assert env.observation_space.shape == (len(names),)
    assert "torque_ripple_rms" in names and "time_left" in names
    assert not any(w in n for n in names for w in ("unbalance", "rmc", "lump", "water"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)
    env.close()


def test_the_return_is_minus_the_score_and_the_budget_end_terminates():
    env = _make()
    rewards, infos, (term, trunc) = _episode(env, lambda k, info: (2, 1))
    summary = infos[-1]["episode_summary"]
    assert term and not trunc and len(rewards) == 20
    assert sum(rewards) == pytest.approx(-summary["headline"], rel=1e-9)
    assert summary["rmc_end"] < summary["rmc0"] and summary["water_removed_kg"] > 0
    assert summary["top_rpm"] == pytest.approx(93 + 30 * 6.0)
    env.close()
    cut = gym.make("washenv/SpinControl-v0", max_episode_steps=5, **SHORT)
    _, _, (term, trunc) = _episode(cut, lambda k, info: (2, 1))
    assert (term, trunc) == (False, True)  # an explicit TimeLimit truncates
    cut.close()


def test_water_leaving_lowers_the_drum_mass_in_the_plant():
    env = _make(budget_s=9.0)
    env.reset(seed=1, options={"load": LOAD})
    plant = env.unwrapped.plant
    kw = {"physicsClientId": plant.client}
    drum0 = pb.getDynamicsInfo(plant.ids.tub, 0, **kw)[0]
    total0 = plant.total_mass
    for _ in range(30):
        env.step(np.array([11, 1]))
    drum1 = pb.getDynamicsInfo(plant.ids.tub, 0, **kw)[0]
    laundry = env.unwrapped.laundry
    assert drum1 < drum0 - 0.1  # kg of water gone from the spread laundry
    assert plant.total_mass == pytest.approx(total0 - (LOAD.dry_mass * LOAD.rmc0
                                                       - laundry.water_kg), rel=1e-9)
    lump_links = [pb.getDynamicsInfo(plant.ids.tub, i, **kw)[0] for i in range(1, 9)]
    assert sum(lump_links) == pytest.approx(sum(env.unwrapped.laundry.slots()[1]), rel=1e-9)
    env.reset(seed=1, options={"load": LOAD})  # reset restores the masses
    assert pb.getDynamicsInfo(plant.ids.tub, 0, **kw)[0] == pytest.approx(drum0)
    env.close()


def test_the_same_seed_gives_the_same_episode_with_redistribution():
    def redistribute_then_spin(k, info):
        return (2, 3 if k == 0 else 1)

    env = _make(budget_s=12.0)
    a = _episode(env, redistribute_then_spin, seed=5)
    b = _episode(env, redistribute_then_spin, seed=5)
    c = _episode(env, redistribute_then_spin, seed=6)
    env.close()
    assert a[0] == b[0] and a[0] != c[0]
    assert a[1][-1]["episode_summary"]["redistributions"] == 1.0
    assert a[1][-1]["privileged"]["unbalance_kgm"] != c[1][-1]["privileged"]["unbalance_kgm"]


@pytest.mark.parametrize("how", ["tipped", "unstable"])
def test_a_catastrophe_scores_worse_than_full_on_the_same_load(how):
    def full(k, info):
        return (2 if info["target_rpm"] < 270 else 11, 1)

    env = _make()
    rewards, infos, _ = _episode(env, full)
    full_score = infos[-1]["episode_summary"]["headline"]
    env.close()
    kwargs = ({"max_tilt_deg": 0.01} if how == "tipped"
              else {"overrides": {"gasket.rotational_stiffness": [1e7, 1e7, 1e7]}})
    bad = _make(**kwargs)
    rewards, infos, (term, _) = _episode(bad, full)
    summary = infos[-1]["episode_summary"]
    bad.close()
    assert term and len(rewards) < 20 and infos[-1]["termination"] == [how]
    assert summary["headline"] > full_score + 1000 - 1e-6
    assert sum(rewards) == pytest.approx(-summary["headline"], rel=1e-9)


@pytest.mark.parametrize("action", [[12, 0], [0, 4], [-1, 0], [1.5, 0], 3, [0, 0, 0]])
def test_an_action_outside_the_space_is_refused(action):
    env = _make()
    env.reset(seed=0, options={"load": LOAD})
    with pytest.raises(ValueError, match="action"):
        env.step(np.array(action))
    env.close()


def test_bad_arguments_name_the_field():
    with pytest.raises(ValueError, match="drive.accel_rpm_s"):
        _make(drive={"accel_rpm_s": 1000.0})
    with pytest.raises(ValueError, match="load"):
        _make(load="train")  # a SpinCycle set
    with pytest.raises(ValueError, match="did you mean 'budget_s'"):
        _make(budget=60)
