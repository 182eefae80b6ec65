"""The env core's loop: what every washenv env does with its plant and its episode.

:class:`PlantEnv` owns ``reset`` and the skeleton of ``step``, as Gymnasium's
``MujocoEnv`` owns ``do_simulation``; a task supplies its parts:

- ``_begin(load)``: (re)build and reset the plant for the drawn load, and the task's own
  parts (``reset`` then starts the episode, the score, the floor meter, the observation);
- ``_act(plant, action)``: check the action and command the plant;
- ``_observe()``, ``_score_now()``, ``_step_info(reward_terms)``, ``_episode_summary()``:
  what the agent is handed, the task's score of the episode so far (0 without a score),
  the info and the end-of-episode summary;
- ``_unstable(exc)``: the step a blow-up ended;
- ``_conclude(plant, samples)`` only where the task's reward is not the telescoping score
  (SpinCycle weighs several terms): the default ends the step with the reward
  S_{t-1} - S_t, so a whole episode's return is minus its score, exactly (up to rounding),
  and the episode ends (``terminated``) at ``episode_steps``.

``render`` and ``close`` are the core's too; the TimeLimit the env was made with is
checked at reset (``wrappers.EpisodeLengthAware``).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from washenv.envs.core.env_arguments import draw_load
from washenv.envs.core.render import rgb_frame
from washenv.envs.core.signals import SUMMARY_KEY, StepFloorForce
from washenv.envs.core.stepping import Episode, StepSamples, WalkingIndex, simulate
from washenv.envs.core.time_limit import EpisodeLengthAware, check_time_limit
from washenv.plant import Plant, PlantUnstable
from washenv.sensors import ImuSample

StepResult = tuple[np.ndarray, float, bool, bool, dict[str, Any]]


class PlantEnv(gym.Env, EpisodeLengthAware):
    """A Gymnasium env around one :class:`~washenv.plant.Plant` (``self.plant``, None
    before the first reset and after ``close``) and an episode (``self._episode``).

    A task's ``__init__`` sets ``_load_source`` and ``_load_type`` (where loads come
    from, and their class), ``_physics_steps`` (per control step), ``_episode_steps``
    (or overrides ``episode_steps``),
    ``_observation`` (where the IMU samples go) and ``_last_obs``, and calls
    :meth:`_init_core`.
    """

    plant: Any = None
    render_mode: str | None = None
    _episode_steps: int
    _load_source: Any
    _load_type: type
    _physics_steps: int
    _observation: Any
    _last_obs: Any

    def _init_core(self) -> None:
        self._episode = Episode()
        self._walking: WalkingIndex | None = None
        self._reference: list[ImuSample] = []  # the reference chain's last two samples
        self._floor = StepFloorForce()
        self._prev_score = 0.0

    @property
    def episode_steps(self) -> int:
        """Control steps of a whole episode: the end of the task."""
        return self._episode_steps

    # ------------------------------------------------------------------ Gymnasium
    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        limit, registered = self.time_limit, self.time_limit_registered
        if limit is None and self.spec is not None:  # a TimeLimit without our wrapper
            limit, registered = self.spec.max_episode_steps, True
        duration, period = self._timing()
        check_time_limit(limit, self.episode_steps, duration, period, registered=registered)
        load = draw_load(self._load_source, options, self.np_random, self._load_type)
        self._begin(load)
        self._episode.start()
        self._prev_score = 0.0
        self._floor.reset()
        self._last_obs = self._observe()
        return self._last_obs, self._reset_info()

    def step(self, action: Any) -> StepResult:
        plant, walking = self.plant, self._walking
        if not self._episode.running or plant is None or walking is None:
            raise RuntimeError("step() called before reset() or after the episode ended; "
                               "call reset() first")
        self._act(plant, action)
        try:
            samples = simulate(plant, self._physics_steps, self._observation, walking)
        except PlantUnstable as exc:
            return self._unstable(exc)
        self._episode.add(samples)
        self._reference = (self._reference + samples.reference)[-2:]
        return self._conclude(plant, samples)

    # Any: gymnasium 1.2's Env.render returns a TypeVar, 1.4's a union with ndarray.
    def render(self) -> Any:
        """rgb_array: the machine now, a (300, 400, 3) uint8 frame (None before reset)."""
        if self.render_mode != "rgb_array" or self.plant is None:
            return None
        return rgb_frame(self.plant.client)

    def close(self) -> None:
        if self.plant is not None:
            self.plant.close()
            self.plant = None
        self._episode.running = False

    # ------------------------------------------------------------------ the default end
    def _conclude(self, plant: Plant, samples: StepSamples) -> StepResult:
        """The observation, the reward S_{t-1} - S_t of the task's score so far, and at
        ``episode_steps`` the end of the task (``terminated``) with its summary."""
        self._last_obs = self._observe()
        score = self._score_now()
        reward = self._prev_score - score
        self._prev_score = score
        terminated = self._episode.control_steps >= self.episode_steps
        info = self._step_info({"score_so_far": score})
        if terminated:
            info[SUMMARY_KEY] = self._episode_summary()
            self._episode.running = False
        return self._last_obs, reward, terminated, False, info

    # ------------------------------------------------------------------ the task's parts
    def _timing(self) -> tuple[float, float]:
        """The whole episode's duration and the control period (s), for the TimeLimit."""
        raise NotImplementedError

    def _begin(self, load: Any) -> None:
        """Build (if the load changed) and reset the plant for ``load``, set
        ``_walking`` and ``_reference``, and reset the task's own parts."""
        raise NotImplementedError

    def _act(self, plant: Plant, action: Any) -> None:
        raise NotImplementedError

    def _observe(self) -> np.ndarray:
        raise NotImplementedError

    def _reset_info(self) -> dict[str, Any]:
        raise NotImplementedError

    def _score_now(self) -> float:
        raise NotImplementedError

    def _step_info(self, reward_terms: dict[str, float]) -> dict[str, Any]:
        raise NotImplementedError

    def _episode_summary(self) -> dict[str, Any]:
        raise NotImplementedError

    def _unstable(self, exc: PlantUnstable) -> StepResult:
        raise NotImplementedError
