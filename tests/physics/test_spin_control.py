"""washenv/SpinControl-v1: spaces, the return identity, real readings from the first
observation on, the water in the plant, set-points, the couple, catastrophes charged,
bad input refused."""

from __future__ import annotations

import math
import warnings

import gymnasium as gym
import numpy as np
import pybullet as pb
import pytest

import washenv  # noqa: F401  (registers the ids)
from washenv.envs.core.base import TIPPED
from washenv.envs.spin_control_v1 import SpinControlEnv
from washenv.loads.wet import WetLoad, WetLump
from washenv.score import SpinScore

SHORT = {"budget_s": 6.0}  # 20 steps of 0.3 s
LOAD = WetLoad(4.0, 1.1, (WetLump(0.4, 0.22, 0.5, 0.0),), 0.55, "test-load")
#: The drum commands of the default drive: 0 hold, 1..14 the set-points 93, 200, ...,
#: 1400 rpm, 15 redistribute.
HOLD, TO_1400, REDISTRIBUTE = 0, 14, 15


def _make(**kwargs):
    return gym.make("washenv/SpinControl-v1", max_episode_steps=-1, **{**SHORT, **kwargs})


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


def _full(k, info):
    return (2 if info["drum_rpm"] < 270 else 11, TO_1400)


def test_spaces_and_the_checkers():
    from gymnasium.utils.env_checker import check_env

    env = SpinControlEnv(**SHORT)
    assert env.action_space == gym.spaces.MultiDiscrete([12, 16])
    assert env.drum_commands[0] == "hold" and env.drum_commands[-1] == "redistribute"
    assert env.drum_commands[TO_1400] == "to:1400"
    names = env.observation_names
    assert env.observation_space.shape == (len(names),) == (49,)
    assert "torque_ripple_rms" in names and "time_left" in names and "set_point_rpm" in names
    assert not any(w in n for n in names for w in ("unbalance", "rmc", "lump", "water",
                                                   "couple"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)
    env.close()


def test_the_return_is_minus_the_score_and_the_budget_end_terminates():
    env = _make()
    rewards, infos, (term, trunc) = _episode(env, lambda k, info: (2, TO_1400))
    summary = infos[-1]["episode_summary"]
    assert term and not trunc and len(rewards) == 20
    assert sum(rewards) == pytest.approx(-summary["headline"], rel=1e-9)
    assert summary["rmc_end"] < summary["rmc0"] and summary["water_removed_kg"] > 0
    assert summary["top_rpm"] == pytest.approx(93 + 30 * 6.0)  # 30 rpm/s towards 1,400
    assert summary["catastrophe"] == ""
    env.close()
    cut = gym.make("washenv/SpinControl-v1", max_episode_steps=5, **SHORT)
    _, _, (term, trunc) = _episode(cut, lambda k, info: (2, TO_1400))
    assert (term, trunc) == (False, True)  # an explicit TimeLimit truncates
    cut.close()


def test_every_slot_of_the_first_observation_is_a_real_reading():
    """The warm-up fills the window: the first observation's ripple is the settled
    ripple within 5 % (one lump at the plateau, no water to lose: rmc0 below the
    plateau's equilibrium), and every IMU slot holds a sample of its own window."""
    dry = WetLoad(4.0, 0.7, (WetLump(0.5, 0.22, 0.2, 40.0),), 0.5, "one-lump-at-rest")
    env = _make(budget_s=9.0)
    names = env.unwrapped.observation_names
    obs, _ = env.reset(seed=3, options={"load": dry})
    ripple = [obs[names.index(f"torque_ripple_rms{lag}")] for lag in ("[t-2]", "[t-1]", "")]
    gyro = [obs[names.index(f"gyro_rms_x{lag}")] for lag in ("[t-2]", "[t-1]", "")]
    settled = []
    for _ in range(30):
        obs, *_ = env.step(np.array([0, HOLD]))
        settled.append(obs[names.index("torque_ripple_rms")])
    expected = float(np.mean(settled[10:]))
    assert expected > 0.3  # 0.5 kg wet-dry lump: about 1.3 N m RMS, scaled by 2 N m
    for r in ripple:
        assert r == pytest.approx(expected, rel=0.05)
    assert all(g > 0 for g in gyro) and len(set(gyro)) == 3  # three samples, none a copy
    sensor = env.unwrapped._observation
    assert all(d.complete for d in sensor.drive) and env.unwrapped.warmup_steps == 5
    env.close()


def test_the_warm_up_is_not_scored_and_the_budget_starts_after_it():
    env = _make()
    _, info = env.reset(seed=0, options={"load": LOAD})
    plant = env.unwrapped.plant
    assert info["slip_mm"] == 0.0 and plant.truth.summary()["floor_force_rms_n"] == 0.0
    assert info["privileged"]["rmc"] == pytest.approx(LOAD.rmc0)  # no water lost yet
    assert plant.t == pytest.approx(env.unwrapped.warmup_steps * 0.3)
    env.close()


def test_water_leaving_lowers_the_drum_mass_in_the_plant():
    """Once a step the plant takes the laundry as it is (its water, its lumps): one drum
    link carries it all, the lumps as forces, no link of their own."""
    env = _make(budget_s=12.0)
    env.reset(seed=1, options={"load": LOAD})
    plant = env.unwrapped.plant
    kw = {"physicsClientId": plant.client}
    shell = plant.params.drum.mass
    drum0 = pb.getDynamicsInfo(plant.ids.tub, 0, **kw)[0]
    total0 = plant.total_mass
    laundry = env.unwrapped.laundry
    assert drum0 == pytest.approx(shell + laundry.wet_mass, rel=1e-12)
    info: dict = {"drum_rpm": 93.0}
    for k in range(30):
        wet = laundry.wet_mass  # what the next step hands the plant at its start
        *_, info = env.step(np.array(_full(k, info)))
        assert pb.getDynamicsInfo(plant.ids.tub, 0, **kw)[0] == pytest.approx(shell + wet,
                                                                               rel=1e-12)
    drum1 = pb.getDynamicsInfo(plant.ids.tub, 0, **kw)[0]
    assert drum1 < drum0 - 0.1  # kg of water gone
    assert plant.total_mass == pytest.approx(total0 - (drum0 - drum1), rel=1e-12)
    assert pb.getNumJoints(plant.ids.tub, **kw) == 1  # no lump links: lumps are forces
    env.reset(seed=1, options={"load": LOAD})  # reset restores the masses
    assert pb.getDynamicsInfo(plant.ids.tub, 0, **kw)[0] == pytest.approx(drum0)
    env.close()


def test_a_set_point_is_reached_at_the_drives_rate():
    """to:800 from the plateau: 30 rpm/s, (800 - 93) / 9 = 78.6 steps of 0.3 s; the
    measured drum speed follows the command within 1 rpm, then holds 800."""
    env = _make(budget_s=30.0)
    rewards, infos, _ = _episode(env, lambda k, info: (2 if info["drum_rpm"] < 270 else 11, 8))
    env.close()
    commanded = [i["target_rpm"] for i in infos[1:]]
    measured = [i["drum_rpm"] for i in infos[1:]]
    assert env.unwrapped.drum_commands[8] == "to:800"
    assert commanded[:78] == pytest.approx([93.0 + 9.0 * (k + 1) for k in range(78)])
    assert commanded.index(800.0) == 78
    assert max(abs(m - c) for m, c in zip(measured, commanded, strict=True)) < 1.0
    assert all(i["set_point_rpm"] == 800.0 for i in infos[1:])


def test_masks_forbid_the_drum_commands_a_redistribution_ignores():
    env = _make(budget_s=15.0)
    _, info = env.reset(seed=0, options={"load": LOAD})
    mask = env.unwrapped.action_masks()
    assert mask.shape == (12 + 16,) and mask.all() and (info["action_mask"] == mask).all()
    _, _, _, _, info = env.step(np.array([2, REDISTRIBUTE]))
    mask = env.unwrapped.action_masks()
    assert mask[:12].all() and mask[12] and not mask[13:].any()
    for _ in range(40):
        _, _, _, _, info = env.step(np.array([2, HOLD]))
        if info["drum_mode"] == "run":
            break
    assert info["drum_mode"] == "run" and env.unwrapped.action_masks().all()
    env.close()


def test_the_same_seed_gives_the_same_episode_with_redistribution():
    def redistribute_then_spin(k, info):
        return (2, REDISTRIBUTE if k == 0 else TO_1400)

    env = _make(budget_s=12.0)
    a = _episode(env, redistribute_then_spin, seed=5)
    b = _episode(env, redistribute_then_spin, seed=5)
    c = _episode(env, redistribute_then_spin, seed=6)
    env.close()
    assert a[0] == b[0] and a[0] != c[0]
    assert a[1][-1]["episode_summary"]["redistributions"] == 1.0
    assert a[1][-1]["privileged"]["unbalance_kgm"] != c[1][-1]["privileged"]["unbalance_kgm"]


def test_a_pure_couple_is_invisible_to_the_ripple_and_seen_by_the_oracle():
    """Two equal lumps at the drum's ends on opposite sides: the ripple's estimate of the
    static unbalance is below 0.01 kg m; the privileged couple (the oracle's criterion)
    is the lumps' 2 m r a, and a couple plan redistributes it."""
    couple = WetLoad(4.5, 0.7, (WetLump(0.5, 0.22, -0.9, 0.0), WetLump(0.5, 0.22, 0.9, 180.0)),
                     0.5, "pure-couple")
    env = _make(budget_s=30.0)
    names = env.unwrapped.observation_names
    obs, info = env.reset(seed=0, options={"load": couple})
    ripple = 2.0 * float(obs[names.index("torque_ripple_rms")])
    assert math.sqrt(2.0) * ripple / 9.81 < 0.01
    assert info["privileged"]["unbalance_kgm"] < 1e-9
    assert info["privileged"]["couple_kgm"] == pytest.approx(2 * 0.5 * 1.7 * 0.22 * 0.9)
    from washenv.evaluation.run.rollout_loop import run_policy_episode
    from washenv.policy import make_policy

    static_only = run_policy_episode(env, make_policy("plan:8<0.12@1400|93"), seed=0,
                                     load=couple).info["episode_summary"]
    with_couple = run_policy_episode(env, make_policy("plan:8<0.12,0.15@1400|93"), seed=0,
                                     load=couple).info["episode_summary"]
    env.close()
    assert static_only["redistributions"] == 0  # blind to the couple, as the ripple is
    assert with_couple["redistributions"] >= 1
    assert with_couple["couple_end_kgm"] < with_couple["couple0_kgm"]


def test_walking_past_the_limit_ends_the_spin_as_a_terminated_catastrophe():
    walker = WetLoad(4.5, 1.1, (WetLump(0.7, 0.22, -0.9, 0.0), WetLump(0.7, 0.22, 0.9, 180.0)),
                     0.3, "couple-on-a-slippery-floor")
    env = _make(budget_s=30.0)
    rewards, infos, (term, trunc) = _episode(env, _full, load=walker)
    env.close()
    summary = infos[-1]["episode_summary"]
    limits = SpinScore.load().limits
    assert term and not trunc and len(rewards) < 100
    assert infos[-1]["termination"] == ["walked"] and summary["catastrophe"] == "walked"
    assert infos[-2]["slip_mm"] <= limits.slip_mm < summary["slip_mm"]  # past it in this step
    assert summary["rmc_end"] == walker.rmc0  # as wet as it came
    assert sum(rewards) == pytest.approx(-summary["headline"], rel=1e-9)
    tighter = _make(budget_s=30.0, max_slip_mm=10.0)
    _, infos, _ = _episode(tighter, _full, load=walker)
    tighter.close()
    assert infos[-1]["termination"] == ["walked"] and infos[-2]["slip_mm"] <= 10.0 \
        < infos[-1]["slip_mm"]


@pytest.mark.parametrize("step", [1, 40, 150])
def test_a_catastrophe_never_pays_wherever_it_happens(step):
    """Forced at three steps of a whole spin: the charged score exceeds the whole spin's,
    and the return stays minus the score."""
    env = _make(budget_s=60.0)
    rewards, infos, _ = _episode(env, _full)
    whole = infos[-1]["episode_summary"]["headline"]
    obs, info = env.reset(seed=0, options={"load": LOAD})
    total = 0.0
    for k in range(step):
        obs, r, term, trunc, info = env.step(np.array(_full(k, info)))
        total += r
    obs, r, term, trunc, info = env.unwrapped._end(TIPPED)
    total += r
    env.close()
    charged = info["episode_summary"]["headline"]
    score = SpinScore.load()
    assert term and info["termination"] == [TIPPED]
    assert charged > whole and charged > score.whole_spin_bound()
    assert charged >= score.catastrophe_charge
    assert total == pytest.approx(-charged, rel=1e-9)


@pytest.mark.parametrize("how", ["tipped", "unstable"])
def test_a_catastrophe_scores_worse_than_full_on_the_same_load(how):
    env = _make()
    rewards, infos, _ = _episode(env, _full)
    full_score = infos[-1]["episode_summary"]["headline"]
    env.close()
    bad = _make(**({"max_tilt_deg": 0.01} if how == "tipped" else {}))
    obs, info = bad.reset(seed=0, options={"load": LOAD})
    if how == "unstable":  # a blow-up at step 5: the loop's speed limit down to 1 mm/s
        from washenv.plant.stepper import SET_MAX_SPEED2

        for _ in range(5):
            bad.step(np.array(_full(0, info)))
        bad.unwrapped.plant.loop.state.settings[SET_MAX_SPEED2] = 1e-6
    rewards, infos = [], []
    term = False
    while not term:
        obs, r, term, trunc, info = bad.step(np.array(_full(0, info)))
        rewards.append(r)
        infos.append(info)
    summary = infos[-1]["episode_summary"]
    bad.close()
    assert term and len(rewards) < 20 and infos[-1]["termination"] == [how]
    assert summary["catastrophe"] == how and infos[-1]["unstable"] == (how == "unstable")
    assert summary["headline"] > full_score + SpinScore.load().catastrophe_charge - 1e-6


def test_a_blow_up_in_the_warm_up_is_an_unstable_episode_of_no_step():
    from washenv.evaluation.run.rollout_loop import run_policy_episode
    from washenv.plant import PlantUnstable
    from washenv.policy import make_policy

    env = _make(overrides={"gasket.rotational_stiffness": [1e7, 1e7, 1e7]})
    with pytest.raises(PlantUnstable, match="during the warm-up"):
        env.reset(seed=0, options={"load": LOAD})
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.array([0, 0]))
    out = run_policy_episode(env, make_policy("full"), seed=0, load=LOAD)
    env.close()
    assert out.steps == 0 and out.info["episode_summary"]["unstable"]
    assert out.info["termination"] == ["unstable"]


@pytest.mark.parametrize("action", [[12, 0], [0, 16], [-1, 0], [1.5, 0], 3, [0, 0, 0]])
def test_an_action_outside_the_space_is_refused(action):
    env = _make()
    env.reset(seed=0, options={"load": LOAD})
    with pytest.raises(ValueError, match="action"):
        env.step(np.array(action))
    env.close()


def test_bad_arguments_name_the_field():
    with pytest.raises(ValueError, match="drive.accel_rpm_s"):
        _make(drive={"accel_rpm_s": 1000.0})
    with pytest.raises(ValueError, match="set_points_rpm"):
        _make(drive={"set_points_rpm": [93, 1500]})
    with pytest.raises(ValueError, match=r"max_slip_mm = 80.0: must be a number in \(0.0, 50.0\]"):
        _make(max_slip_mm=80.0)  # looser than the score's limit: the charge would not bound
    with pytest.raises(ValueError, match="load"):
        _make(load="train")  # a SpinCycle set
    with pytest.raises(ValueError, match="did you mean 'budget_s'"):
        _make(budget=60)
    from washenv.policy import make_policy

    with pytest.raises(ValueError, match="cap:750.*a set-point of the drive"):
        make_policy("cap:750")


def test_the_tuned_firmwares_first_estimate_reads_the_true_static_unbalance():
    """On a single lump no other test uses, at the plateau (0.62 kg dry at 0.21 m, RMC 1.05,
    at a third of the way to the door): the firmware's first estimate of U = sqrt 2 ripple /
    g is within 5 % of the true static unbalance: every sample it averages is a real
    reading of a whole revolution."""
    from washenv.evaluation.run.rollout_loop import run_policy_episode
    from washenv.policy import make_policy

    load = WetLoad(5.2, 1.05, (WetLump(0.62, 0.21, 0.33, 137.0),), 0.6, "first-estimate")
    firmware = make_policy("firmware")
    env = _make(budget_s=6.0)
    run_policy_episode(env, firmware, seed=11, load=load)
    env.close()
    assert firmware.estimates, "the firmware measured nothing"
    assert firmware.estimates[0] == pytest.approx(load.unbalance_moment(), rel=0.05)
