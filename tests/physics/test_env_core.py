"""The env core's contract (washenv.envs.core.base.PlantEnv): a task that supplies only
its parts (its plant and load, its action, observation, score so far, info and summary)
gets reset, step, the episode's end and a return equal to minus its score from the core.

The task here is neither SpinCycle nor SpinControl: a damper level per step on a short
ramp, scored by the floor force RMS alone."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from gymnasium import spaces

from washenv.envs.core.base import PlantEnv, StepResult, WalkingIndex
from washenv.envs.core.signals import SUMMARY_KEY
from washenv.loads import LoadSpec, UnbalanceLump
from washenv.params import N_LEVELS, MachineParams
from washenv.plant import Plant, PlantUnstable
from washenv.sensors import DriveSample, ImuSample
from washenv.spin_profiles import SpinProfile

CONTROL_PERIOD = 0.1
DURATION = 1.5
FLOOR_REF_N = 50.0


class _Window:
    """Where the core's physics hands the policy's IMU samples."""

    def __init__(self) -> None:
        self.samples: list[ImuSample] = []

    def push(self, sample: ImuSample) -> None:
        self.samples = (self.samples + [sample])[-2:]

    def push_drive(self, sample: DriveSample) -> None:
        raise AssertionError("the toy task's plant has no drive sensor")


class FloorTask(PlantEnv):
    def __init__(self) -> None:
        self.params = MachineParams.from_preset("realistic",
                                                {"imu.sample_period": CONTROL_PERIOD})
        self.profile = SpinProfile.ramp(200.0, 400.0, DURATION)
        self._load_source = LoadSpec(lumps=(UnbalanceLump(mass=0.6),), name="toy")
        self._load_type = LoadSpec
        self._physics_steps = int(round(CONTROL_PERIOD / self.params.sim.dt))
        self._episode_steps = int(round(DURATION / CONTROL_PERIOD))
        self._observation = _Window()
        self.observation_space = spaces.Box(-10.0, 10.0, (1,), np.float32)
        self.action_space = spaces.Discrete(N_LEVELS)
        self._last_obs = np.zeros(1, np.float32)
        self._init_core()

    def _timing(self) -> tuple[float, float]:
        return DURATION, CONTROL_PERIOD

    def _begin(self, load: LoadSpec) -> None:
        if self.plant is None:
            self.plant = Plant(self.params, load, self.profile)
        state = self.plant.reset(np.random.default_rng(self.np_random.integers(2**63)))
        self._reference = [state.reference_samples[-1]] * 2
        self._walking = WalkingIndex(self.plant, load)

    def _act(self, plant: Plant, action: Any) -> None:
        plant.command(int(action))

    def _observe(self) -> np.ndarray:
        return np.array([self.plant.drum_rpm() / 1000.0], np.float32)

    def _reset_info(self) -> dict[str, Any]:
        return {"t": self.plant.t}

    def _score_now(self) -> float:
        whole = self._episode_steps * self._physics_steps
        return self.plant.truth.floor_force_rms_over(whole) / FLOOR_REF_N

    def _step_info(self, reward_terms: dict[str, float]) -> dict[str, Any]:
        return {"t": self.plant.t, "reward_terms": reward_terms}

    def _episode_summary(self) -> dict[str, Any]:
        return {"headline": self.plant.truth.floor_force_rms / FLOOR_REF_N,
                "steps": self._episode.control_steps}

    def _unstable(self, exc: PlantUnstable) -> StepResult:
        raise AssertionError(f"the toy task blew up: {exc}")


def _episode(env: FloorTask, seed: int, level: int) -> tuple[list[float], dict[str, Any]]:
    obs, info = env.reset(seed=seed)
    assert obs.shape == (1,) and info["t"] == 0.0
    rewards, terminated = [], False
    while not terminated:
        obs, reward, terminated, truncated, info = env.step(level)
        assert not truncated
        rewards.append(reward)
        assert (SUMMARY_KEY in info) == terminated
    return rewards, info


def test_a_task_of_parts_gets_the_loop_the_end_and_a_return_of_minus_its_score():
    env = FloorTask()
    try:
        rewards, info = _episode(env, seed=3, level=2)
        summary = info[SUMMARY_KEY]
        assert len(rewards) == summary["steps"] == env.episode_steps == 15
        assert info["t"] == pytest.approx(DURATION, abs=1e-9)
        # The reward telescopes: the return is minus the score, to rounding.
        assert summary["headline"] > 0.1
        assert math.fsum(rewards) == pytest.approx(-summary["headline"], rel=1e-12)
        assert info["reward_terms"]["score_so_far"] == pytest.approx(summary["headline"],
                                                                     rel=1e-12)
        with pytest.raises(RuntimeError, match="call reset\\(\\) first"):
            env.step(0)
        # The same seed, the same episode; a stiffer damper level, another one.
        again, _ = _episode(env, seed=3, level=2)
        assert again == rewards
        stiff, _ = _episode(env, seed=3, level=0)
        assert stiff != rewards
    finally:
        env.close()


def test_the_core_checks_an_integer_action_part_by_part():
    from washenv.envs.core.base import ActionPart, integer_action

    parts = (ActionPart("damper level", 12), ActionPart("drum command", 3, "hold, up, down"))
    assert integer_action(np.array([11, 2]), parts) == (11, 2)
    with pytest.raises(ValueError, match=r"the drum command must be in \[0, 2\] \(hold, up, "):
        integer_action(np.array([0, 3]), parts)
    with pytest.raises(ValueError, match=r"must be 2 integers \(damper level in \[0, 11\], "
                                         r"drum command in \[0, 2\]: hold, up, down; got dtype "
                                         r"float64"):
        integer_action(np.array([0.0, 1.0]), parts)
    one = (ActionPart("damper level", 12),)
    assert integer_action(np.int64(4), one, scalar=True) == (4,)
    for bad in (True, np.array([1, 2]), 12, -1):
        with pytest.raises(ValueError, match=r"^action = "):
            integer_action(bad, one, scalar=True)
