"""washenv/SpinCycle-v0: semi-active damper control of a washing machine's spin cycle.

The version file: the env's documentation and its Gymnasium methods. Each part of a
step is a unit of :mod:`washenv.envs.spin_cycle` (arguments, observation, simulation,
reward, episode, info, walking index, action, render, wrappers).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from typing import Any

import numpy as np

from washenv.envs.core.base import (
    TIPPED,
    ActionPart,
    PlantEnv,
    StepSamples,
    WalkingIndex,
    integer_action,
)
from washenv.envs.core.env_arguments import UNSET, given_arguments
from washenv.envs.core.render import CAMERA, FRAME_SIZE, wants_gui
from washenv.envs.core.signals import (
    ACCEL_RMS_SCALE,
    ACCEL_SCALE,
    OBS_CLIP,
    RATE_RMS_SCALE,
    RATE_SCALE,
    SIGNAL_SCALES,
    SUMMARY_KEY,
    reset_info,
    step_info,
    unstable_info,
    vibration_j_g,
)
from washenv.envs.core.time_limit import (
    EpisodeLengthCheck,
)
from washenv.envs.spin_cycle.cycle_config import (
    ARGUMENTS,
    ENV_CONFIG_DIR,
    TERMINATIONS,
    SpinCycleConfig,
    action_space,
    env_config_path,
    from_arguments,
    load_env_config,
)
from washenv.envs.spin_cycle.cycle_observation import Observation
from washenv.envs.spin_cycle.cycle_reward import PAPER_UNITS, StepReward, termination_reasons
from washenv.loads import LoadSpec
from washenv.params import N_LEVELS
from washenv.plant import Plant, PlantUnstable
from washenv.spin_profiles import SpinProfile

__all__ = [
    "ACCEL_RMS_SCALE", "ACCEL_SCALE", "CAMERA", "ENV_CONFIG_DIR", "FRAME_SIZE", "OBS_CLIP",
    "PAPER_UNITS", "RATE_RMS_SCALE", "RATE_SCALE", "SIGNAL_SCALES", "SUMMARY_KEY",
    "TERMINATIONS", "TIPPED", "EpisodeLengthCheck", "SpinCycleConfig", "SpinCycleEnv",
    "env_config_path", "load_env_config",
]


class SpinCycleEnv(PlantEnv):
    """
    ## Description
    A front-loading washing machine runs its spin cycle: the drum follows a speed profile
    (by default a ramp from 200 to 900 rpm in 60 s) while an unbalanced laundry load shakes
    the suspended tub. The tub hangs from two preloaded springs and stands on two
    semi-active friction dampers; the cabinet stands on four feet on a floor with Coulomb
    friction, so it can slide ("walk") and lift a foot. The agent sets the dampers'
    friction force level each control step, as in Yalcin & Erol, "Semiactive Vibration
    Control for Horizontal Axis Washing Machine" (Shock and Vibration, 2015). It sees only
    what the paper's controller sees: an MPU-6050-like IMU on the top-front panel, read
    every ``imu_period`` seconds. The plant is a PyBullet multibody validated against
    analysis (see the README).

    ## Action Space
    ``Discrete(12)``: the level of Table 1, 0 = stiffest (120 N left / 112 N right) to
    11 = softest (16 N / 11 N). With ``per_side=True``, ``MultiDiscrete([12, 12])``
    (left, right). A commanded level is reached through the step motor: after the
    actuator's latency (0.3 s), one level per pulse at 20 levels/s.

    ## Observation Space
    ``Box(-10, 10, (n,), float32)``; names in ``env.unwrapped.observation_names``. For each
    of the last ``history`` IMU samples (oldest first): ``theta_x, theta_y, theta_z``
    (deg / 2) and ``alpha_x, alpha_y, alpha_z`` (deg/s^2 / 0.5); with ``raw_imu=True`` also
    the gyro rates (deg/s / 5) and accelerations (g / 0.05, 1 g removed on z); with
    ``window_rms=True`` also the RMS of the AC part of each gyro axis (``gyro_rms_x..z``,
    deg/s / 1) and accelerometer axis (``accel_rms_x..z``, g / 0.02) over the sample's
    period, computed by the sensor from its physics-rate FIFO. Then
    ``drum_rpm`` (rpm / 1000), ``level_left``, ``level_right`` (the actual level / 11)
    and ``phase`` (fraction of the profile elapsed). Values are clipped to +-10. The
    unscaled physical values are in ``info``.

    **The reference chain.** What the policy observes is read every ``imu_period``; every
    reported metric is computed from the same sensor read every 0.3 s (the paper's host
    period, ``washenv.metrics.REFERENCE_IMU_PERIOD``): J_v, J_omega, ``info["J"]`` and
    ``info["G"]``, whatever ``imu_period``, ``history``, ``control_period`` or
    ``window_rms`` the policy uses. Both hosts read the same FIFO codes (one sensor, one
    noise realisation), so a fixed level reports the same numbers in every timing.

    ## Rewards
    A weighted sum of terms (``reward``; see washenv.rewards): ``"j_v"`` (default, minus
    the normalised |theta| and |alpha|), ``"j_v_paper"`` (minus the plain sum of |theta| in
    deg and |alpha| in deg/s^2: eq. 23 summed over the six signals), ``"j_omega"`` (the
    paper's walking margin with commanded forces, krpm), ``"j_omega_measured"`` (the
    same from simulated forces), ``"walk"`` (minus ground-truth slip in mm and lift-off
    time), ``"combined"`` (j_v + walk), ``"headline"`` (S_{t-1} - S_t, S_t the headline
    score of the episode so far with its floor RMS normalised over a whole episode's
    physics steps: it telescopes, so **a whole episode's return equals minus its headline
    score**, ``info["episode_summary"]["headline"]``), or a mapping of weights. The
    ``j_v``, ``j_v_paper`` and ``j_omega`` terms are computed from the reference chain
    (below), like the metrics they stand for. The terms of each step are in
    ``info["reward_terms"]``. When an episode is terminated before the profile's end
    (``terminate_on``, or a catastrophe), the rest of it is charged in the last step's
    reward: every remaining control step at the worst (lowest, if negative) reward of the
    episode so far, minus the reward's failure cost, sum_k w_k F_k over its cost terms
    (washenv.rewards.FAILURE_COST: each term's cost at the observation clip, far beyond
    any step of a whole-profile run). Ending early therefore never raises the return.

    ## Starting State
    The machine at rest, the tub at its static equilibrium, the drum at the profile's
    first speed at a random angle, the dampers at level 0, fresh IMU biases. Reset
    restores a saved PyBullet state; a different load rebuilds the world.

    ## Episode End
    **Terminated** at the end of the spin profile: the profile's end is the end of the
    task (its phase is in the observation), so a learner must not bootstrap a value past
    it. By default every episode runs the whole profile. Walking, lift-off and tub
    strikes (the tub meeting the bump stop beyond ``tub.clearance``) are measured, never
    ended on, unless named in ``terminate_on`` (any of "walked": drift beyond
    ``max_walk`` m, "lift_off": a foot off the floor longer than ``max_lift_off`` s,
    "tub_strike": the first strike), which is meant for training. Always terminated
    early: a catastrophe the plant cannot go on from, the cabinet tilted more than
    ``max_tilt_deg`` (30 deg: it has tipped over; reason "tipped"), and an unstable
    simulation (``info["unstable"] = True``; the observation stays finite).
    ``info["termination"]`` lists the reasons of an early end (empty at the profile's
    end). The terminating step's info holds the summary ``info["episode_summary"]``:
    J_omega (paper and measured), J_v per signal, the ground truth (dynamic floor force,
    cabinet vibration, tub excursion, strikes, slip, drift, lift-off, tilt) and the
    headline score (``info["episode"]`` is left to RecordEpisodeStatistics and SB3's
    Monitor). **Truncated** only by a TimeLimit that cuts an episode short: one given
    explicitly (``gym.make(..., max_episode_steps=N)``) is honoured, and that episode has
    no summary. An episode has ``ceil(profile.duration / control_period)`` steps
    (``env.unwrapped.episode_steps``): 100 by default, 600 with ``config="rl"``.
    ``washenv/SpinCycle-v0`` registers ``max_episode_steps=100`` and
    ``washenv/SpinCycleRL-v0`` (``config="rl"``) 600; ``reset`` raises ValueError when
    the *registered* TimeLimit is shorter than the episode (another profile or control
    period: pass ``max_episode_steps=N`` to ``gym.make``, or -1 for none).

    ## Arguments
    Keyword arguments only; one left out takes ``config``'s file's value, else
    ``SpinCycleConfig``'s default (below). ``reset(options={"load": spec})`` fixes the
    next load.

    - ``config`` (str or None; default None): a file of defaults in ``configs/env/``:
      "paper", or "rl" (0.1 s control and IMU period)
    - ``preset`` (str; default "realistic"): the machine: "realistic" or "paper"
    - ``load`` (LoadSpec, dict or str; default "default"): a load, a mapping, or a load set
      of ``configs/loads/`` drawn per reset
    - ``profile`` (SpinProfile or dict; default 200-900 rpm ramp in 60 s): e.g. ``{"ramp":
      {"end_rpm": 1000}}``
    - ``control_period`` (float; default 0.6): seconds per decision (0.1 for RL)
    - ``imu_period`` (float; default 0.3): the IMU's host period (s)
    - ``reward`` (dict[str, float]; default {"j_v": 1.0}): weights of the reward terms
      (washenv.rewards)
    - ``per_side`` (bool; default False): one level per damper instead of one for both
    - ``history`` (int; default 2): IMU samples in the observation
    - ``raw_imu`` (bool; default False): add the gyro and accelerometer readings
    - ``window_rms`` (bool; default False): add each sample window's RMS
    - ``terminate_on`` (list[str]; default ()): "walked", "lift_off", "tub_strike" end the
      episode
    - ``max_walk`` (float; default 0.05): m of drift that is "walked"
    - ``max_lift_off`` (float; default 0.5): s of lift-off that is "lift_off"
    - ``max_tilt_deg`` (float; default 30): the tilt that always ends an episode (tipped)
    - ``overrides`` (dict; default {}): any plant parameter, nested or dotted keys
    - ``score`` (str or None; default "headline-v1"): the headline score's file in
      ``configs/score/``, or None
    - ``step_loop`` (str or None; default $WASHENV_STEP_LOOP or "compiled"): "compiled"
      (numba over Bullet's C API) or "python" (pybullet's API, for debugging): the same
      trajectory bit for bit
    - ``render_mode`` (str or None; default None): "rgb_array": a 400 x 300 frame drawn by
      TinyRenderer from visual-only shapes (the dynamics do not depend on it); "human":
      PyBullet's GUI, or without a display a warning and no window

    ## Version History
    * v0: initial release. Since the verdict revision: whole-profile episodes by default
      (``terminate_on`` opt-in, with the rest of the episode charged), a physical bump
      stop, ground-truth floor force and vibration, the headline score, window RMS.
      Since the fair-comparison revision: the profile's end is ``terminated`` (it was
      ``truncated``, which made SB3 bootstrap past the end of the task) and an explicit
      shorter TimeLimit truncates; the ``headline`` reward telescopes, so its return is
      minus the score (it was minus (floor RMS / ref)^2 plus the other terms:
      PPO-headline and PPO-headline-residual were trained on that); J_v, J_omega and G
      come from the 0.3 s reference chain whatever the policy's timing (they came from
      the policy's own samples, so in the ``rl`` timing J_v's alpha terms were about 10x
      larger). The paper timing's episodes are unchanged, bit for bit.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}

    def __init__(self, *, config: str | None = None, preset: str = UNSET,
                 load: LoadSpec | Mapping[str, Any] | str = UNSET,
                 profile: SpinProfile | Mapping[str, Any] = UNSET,
                 control_period: float = UNSET, imu_period: float = UNSET,
                 reward: Mapping[str, float] = UNSET, per_side: bool = UNSET,
                 history: int = UNSET, raw_imu: bool = UNSET, window_rms: bool = UNSET,
                 terminate_on: Sequence[str] = UNSET, max_walk: float = UNSET,
                 max_lift_off: float = UNSET, max_tilt_deg: float = UNSET,
                 overrides: Mapping[str, Any] = UNSET, score: str | None = UNSET,
                 step_loop: str | None = UNSET, render_mode: str | None = UNSET,
                 **unknown: Any) -> None:
        # **unknown only to refuse a misspelt name with the closest allowed one; the
        # named ones are exactly ARGUMENTS (a test checks the signature against it).
        named = locals()
        kwargs = {**given_arguments({k: named[k] for k in ARGUMENTS[1:]}), **unknown}
        setup = from_arguments(config, kwargs, self.metadata["render_modes"])
        self.render_mode = setup.render_mode
        self._gui: bool | None = None  # decided when the first world is built
        # Set by washenv's registration (EpisodeLengthCheck): gym.make's TimeLimit, if any.
        self.time_limit = None
        self.config = setup.config
        self.params = setup.params
        self.score = setup.score
        self.step_loop = setup.step_loop
        self.profile = self.config.profile
        self._load_source = setup.load_source
        self._physics_steps = int(round(self.config.control_period / self.params.sim.dt))
        self.action_space = action_space(self.config.per_side)
        self._action_parts = ((ActionPart("left level", N_LEVELS),
                               ActionPart("right level", N_LEVELS)) if self.config.per_side
                              else (ActionPart("damper level", N_LEVELS),))
        self._observation = Observation(self.config)
        self.observation_names = self._observation.names
        self.observation_space = self._observation.space
        self._reward = StepReward(self.config.reward, self.score,
                                  self.episode_steps * self._physics_steps)
        self._load_type = LoadSpec
        self.plant: Plant | None = None
        self.load: LoadSpec | None = None
        self._last_obs = np.zeros(self.observation_space.shape, np.float32)
        self._init_core()

    @property
    def episode_steps(self) -> int:
        """Control steps of a whole-profile episode: ceil(profile duration / control period)."""
        return math.ceil(self.profile.duration / self.config.control_period - 1e-9)

    # ------------------------------------------------------------------ the core's parts
    def _timing(self) -> tuple[float, float]:
        return self.profile.duration, self.config.control_period

    def _begin(self, load: LoadSpec) -> None:
        if self.plant is None or load != self.load:
            if self.plant is not None:
                self.plant.close()
            if self._gui is None:
                self._gui = wants_gui(self.render_mode)
            self.plant = Plant(self.params, load, self.profile, gui=self._gui,
                               step_loop=self.step_loop)
            self.load = load
        plant = self.plant
        state = plant.reset(np.random.default_rng(self.np_random.integers(2**63)))
        self._observation.reset(state.imu_samples[-1])
        self._reference = [state.reference_samples[-1]] * 2  # for J and G in info
        self._reset_suspension = state.suspension
        self._reward.reset(plant.truth)
        self._walking = WalkingIndex(plant, self.load)

    def _observe(self) -> np.ndarray:
        assert self.plant is not None
        return self._observation.build(self.plant)

    def _reset_info(self) -> dict[str, Any]:
        assert self.plant is not None
        name = self.load.name if self.load is not None else None
        return reset_info(self.plant, self.profile.rpm_at(self.plant.t), name,
                          self._observation.samples[-1], self._reset_suspension)

    def _act(self, plant: Plant, action: Any) -> None:
        per_side = self.config.per_side
        levels = integer_action(action, self._action_parts, scalar=not per_side)
        plant.command(levels[0], levels[1] if per_side else None)

    def _conclude(self, plant: Plant, samples: StepSamples
                  ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """SpinCycle's reward weighs several terms (one of them the telescoping headline);
        an early end (``terminate_on``) is charged for the steps it cuts off."""
        observation = self._last_obs = self._observe()
        reward, terms = self._reward.step(samples, plant.truth)
        reasons = termination_reasons(plant.truth, self.config)
        # The profile's end is the end of the task (its phase is observed): terminated,
        # so that a learner does not bootstrap a value past it. A count, not the
        # accumulated time: t drifts by ~1e-11 s a step, which over a long profile would
        # run one control step past its end.
        at_end = self._episode.control_steps >= self.episode_steps
        terminated = bool(reasons) or at_end
        charged = 0
        if reasons and not at_end:
            charged, charge = self._reward.charge_rest(self.episode_steps
                                                       - self._episode.control_steps)
            reward += charge
        info = self._step_info(terms)
        info["termination"] = reasons
        if terminated:
            info[SUMMARY_KEY] = self._episode.end(plant, self.score, unstable=False,
                                                  charged_steps=charged)
        return observation, reward, terminated, False, info

    def _unstable(self, exc: PlantUnstable
                  ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        return self._end_unstable(exc)

    def _end_unstable(self, exc: PlantUnstable
                      ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        # A blow-up ends the episode like any early end: this step and the rest are
        # charged, so driving the plant unstable never pays.
        assert self.plant is not None
        charged, charge = self._reward.charge_rest(self.episode_steps
                                                   - self._episode.control_steps)
        summary = self._episode.end(self.plant, self.score, unstable=True,
                                    charged_steps=charged)
        return self._last_obs.copy(), charge, True, False, unstable_info(self.plant, exc,
                                                                         summary)

    def _step_info(self, reward_terms: dict[str, float]) -> dict[str, Any]:
        assert self.plant is not None
        assert self._walking is not None
        plant = self.plant
        j, g = vibration_j_g(self._reference, plant.reference.period)
        # The walking indices now (the episode's J_omega averages them over the
        # reference samples; a step of the rl timing may hold none).
        out = plant.last_output
        name = self.load.name if self.load is not None else None
        info = step_info(plant, self.profile.rpm_at(plant.t), name,
                         self._observation.samples[-1], out, j=j, g=g,
                         omega_paper=self._walking.paper(plant.t),
                         omega_measured=self._walking.measured(out))
        info["floor_force_rms_step_n"] = self._floor.step(plant)
        info["reward_terms"] = reward_terms
        info["termination"] = []
        return info


    def resolved_config(self) -> dict[str, Any]:
        """Every resolved parameter of the machine and the env, as plain data."""
        cfg = asdict(self.config)
        cfg["load"] = self.config.load.to_dict() if isinstance(self.config.load, LoadSpec) \
            else self.config.load
        cfg["params"] = self.params.to_dict()
        return cfg
