"""washenv/SpinCycle-v0: semi-active damper control of a washing machine's spin cycle."""

from __future__ import annotations

import math
import os
import sys
import warnings
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pybullet as pb
from gymnasium import spaces

from washenv import metrics
from washenv.loads import LoadSpec
from washenv.params import CONFIG_DIR, N_LEVELS, MachineParams, config_file, read_yaml_mapping
from washenv.plant import Plant, PlantUnstable, kernel
from washenv.plant.plant import resolve_step_loop
from washenv.profiles import SpinProfile
from washenv.rewards import failure_cost, j_v_term, resolve_weights, walk_term
from washenv.score import DEFAULT_SCORE, HeadlineScore

# Physical value = observation * scale. Measured on the default machine's 60 s ramp at
# level 0: mean |theta| 0.02-0.8 deg (gyro-bias drift dominates), mean |alpha|
# 0.03-0.15 deg/s^2, peaks about 4x the means; these scales put them at O(0.1-1).
SIGNAL_SCALES: dict[str, float] = {
    "theta_x": 2.0, "theta_y": 2.0, "theta_z": 2.0,
    "alpha_x": 0.5, "alpha_y": 0.5, "alpha_z": 0.5,
}
# eq. 23 summed over the signals as the paper reports them: deg and deg/s^2, unweighted.
PAPER_UNITS: dict[str, float] = dict.fromkeys(SIGNAL_SCALES, 1.0)
RATE_SCALE = 5.0  # deg/s
ACCEL_SCALE = 0.05  # g, after removing 1 g on z
# Window RMS of the AC part per host period. Measured at level 0 over the default ramp:
# gyro 0.05-2 deg/s, accelerometer 0.002-0.1 g; these scales put them at O(0.1-1).
RATE_RMS_SCALE = 1.0  # deg/s
ACCEL_RMS_SCALE = 0.02  # g
OBS_CLIP = 10.0
#: What ``terminate_on`` may name: walking past ``max_walk``, a foot off the floor longer
#: than ``max_lift_off``, and the first tub strike.
TERMINATIONS = ("walked", "lift_off", "tub_strike")
#: The catastrophe that always ends an episode: the cabinet tipped past ``max_tilt_deg``.
TIPPED = "tipped"
#: The info key of the end-of-episode summary (the last step's info). Not "episode":
#: Gymnasium's RecordEpisodeStatistics and SB3's Monitor write their own record there.
SUMMARY_KEY = "episode_summary"
#: rgb_array frames: size (pixels) and camera (target in m, distance m, yaw and pitch deg).
FRAME_SIZE = (400, 300)
CAMERA = {"target": (0.03, 0.0, 0.40), "distance": 1.7, "yaw": 62.0, "pitch": -16.0}


@dataclass(frozen=True)
class SpinCycleConfig:
    """Everything the env was made with, resolved (``env.unwrapped.config``)."""

    preset: str = "realistic"
    load: LoadSpec | str = "default"
    profile: SpinProfile = field(default_factory=SpinProfile.ramp)
    control_period: float = 0.6
    imu_period: float = 0.3
    reward: dict[str, float] = field(default_factory=lambda: {"j_v": 1.0})
    per_side: bool = False
    history: int = 2
    raw_imu: bool = False
    max_walk: float = 0.05  # m of cabinet drift
    max_lift_off: float = 0.5  # s of continuous lift-off
    overrides: Mapping[str, Any] = field(default_factory=dict)
    terminate_on: tuple[str, ...] = ()
    max_tilt_deg: float = 30.0
    window_rms: bool = False
    score: str | None = DEFAULT_SCORE


ENV_CONFIG_DIR = CONFIG_DIR / "env"


def env_config_path(name_or_path: str) -> Path:
    """The file of ``configs/env/<name>.yaml`` (or a YAML path); ValueError if none."""
    return config_file(name_or_path, ENV_CONFIG_DIR, "config")


def load_env_config(name_or_path: str) -> dict[str, Any]:
    """Keyword defaults from ``configs/env/<name>.yaml`` (or a YAML path)."""
    return read_yaml_mapping(env_config_path(name_or_path), "env arguments")


class EpisodeLengthCheck(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """Tells the env the step limit of the TimeLimit that ``gym.make`` put inside this
    wrapper (washenv's registration adds it as an additional wrapper), so that ``reset``
    refuses a limit shorter than the episode. Steps pass through untouched."""

    def __init__(self, env: gym.Env) -> None:
        gym.utils.RecordConstructorArgs.__init__(self)
        gym.Wrapper.__init__(self, env)
        limit = None
        inner: Any = env
        while isinstance(inner, gym.Wrapper):
            if isinstance(inner, gym.wrappers.TimeLimit):
                limit = int(inner._max_episode_steps)
                break
            inner = inner.env
        base = env.unwrapped
        if isinstance(base, SpinCycleEnv):
            base.time_limit = limit


class SpinCycleEnv(gym.Env):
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

    ## Rewards
    A weighted sum of terms (``reward``; see washenv.rewards): ``"j_v"`` (default, minus
    the normalised |theta| and |alpha|), ``"j_v_paper"`` (minus the plain sum of |theta| in
    deg and |alpha| in deg/s^2: eq. 23 summed over the six signals), ``"j_omega"`` (the
    paper's walking margin with commanded forces, krpm), ``"j_omega_measured"`` (the
    same from simulated forces), ``"walk"`` (minus ground-truth slip in mm and lift-off
    time), ``"combined"`` (j_v + walk), ``"headline"`` (minus the step's share of the
    headline score, washenv.score: its episode sum is minus (floor RMS / ref)^2 plus the
    walk and strike terms), or a mapping of weights. The terms of each step are in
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
    Truncated at the end of the spin profile: by default every episode runs the whole
    profile. Walking, lift-off and tub strikes (the tub meeting the bump stop beyond
    ``tub.clearance``) are measured, never ended on, unless named in ``terminate_on``
    (any of "walked": drift beyond ``max_walk`` m, "lift_off": a foot off the floor
    longer than ``max_lift_off`` s, "tub_strike": the first strike), which is meant for
    training. Always terminated: a catastrophe the plant cannot go on from, the cabinet
    tilted more than ``max_tilt_deg`` (30 deg: it has tipped over; reason "tipped"),
    and an unstable simulation (``info["unstable"] = True``; the observation stays
    finite). The last step's info holds the summary ``info["episode_summary"]``: J_omega
    (paper and measured), J_v per signal, the ground truth (dynamic floor force, cabinet
    vibration, tub excursion, strikes, slip, drift, lift-off, tilt) and the headline
    score (``info["episode"]`` is left to RecordEpisodeStatistics and SB3's Monitor).
    An episode has ``ceil(profile.duration / control_period)`` steps
    (``env.unwrapped.episode_steps``): 100 by default, 600 with ``config="rl"``.
    ``washenv/SpinCycle-v0`` registers ``max_episode_steps=100`` and
    ``washenv/SpinCycleRL-v0`` (``config="rl"``) 600; ``reset`` raises ValueError when
    Gymnasium's TimeLimit is shorter than the episode (pass ``max_episode_steps=N`` to
    ``gym.make``, or -1 for none).

    ## Arguments
    ``config`` (a file of defaults in ``configs/env/``: "paper", or "rl" for a 0.1 s
    control and IMU period), ``preset`` ("realistic" | "paper"), ``load`` (a LoadSpec,
    a mapping, a load-set name from ``configs/loads/`` drawn per reset, or "default"),
    ``profile`` (a SpinProfile, a mapping such as ``{"ramp": {"end_rpm": 1000}}``, or
    None), ``control_period`` (0.6 s; 0.1 s for RL), ``imu_period`` (0.3 s), ``reward``,
    ``per_side``, ``history`` (IMU samples in the observation, default 2), ``raw_imu``,
    ``window_rms``, ``terminate_on`` (default none), ``max_walk``, ``max_lift_off``,
    ``max_tilt_deg``, ``score`` (the headline score's file in ``configs/score/``, or
    None), ``step_loop`` ("compiled": numba over Bullet's C API, the default, or
    "python": pybullet's Python API, for debugging; the same trajectory bit for bit;
    default from $WASHENV_STEP_LOOP),
    ``overrides`` (any plant parameter, nested or dotted keys), ``render_mode``
    ("rgb_array": a 400 x 300 frame of the cabinet frame, tub, drum face with its
    unbalance, springs, dampers and floor, drawn by PyBullet's TinyRenderer from
    visual-only shapes, so the dynamics do not depend on it; "human": PyBullet's GUI,
    or, without a display, a warning and no window). ``reset(options={"load": spec})``
    fixes the next load.

    ## Version History
    * v0: initial release. Since the verdict revision: whole-profile episodes by default
      (``terminate_on`` opt-in, with the rest of the episode charged), a physical bump
      stop, ground-truth floor force and vibration, the headline score, window RMS.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}

    def __init__(self, *, config: str | None = None, **kwargs: Any) -> None:
        if config is None:
            self._init(**kwargs)
            return
        path = env_config_path(config)
        from_file = read_yaml_mapping(path, "env arguments")
        try:
            self._init(**{**from_file, **kwargs})
        except (ValueError, TypeError) as exc:
            # A bad value that came from the file (``history: 2.5``): name the file.
            field = str(exc).split(" ", 1)[0].split(".", 1)[0].split("[", 1)[0]
            if field in set(from_file) - set(kwargs):
                raise ValueError(f"{path}: {exc}") from None
            raise

    def _init(self, *, preset: str = "realistic", load: LoadSpec | Mapping | str = "default",
                 profile: SpinProfile | Mapping | None = None, control_period: float = 0.6,
                 imu_period: float = 0.3, reward: str | Mapping[str, float] = "j_v",
                 per_side: bool = False, history: int = 2, raw_imu: bool = False,
                 max_walk: float = 0.05, max_lift_off: float = 0.5,
                 overrides: Mapping[str, Any] | None = None, render_mode: str | None = None,
                 terminate_on: Any = (), max_tilt_deg: float = 30.0, window_rms: bool = False,
                 score: str | None = DEFAULT_SCORE, step_loop: str | None = None,
                 **unknown: Any) -> None:
        if unknown:
            raise TypeError(f"SpinCycleEnv got unknown argument(s) {sorted(unknown)}; allowed: "
                            "config, preset, load, profile, control_period, imu_period, "
                            "reward, per_side, history, raw_imu, window_rms, terminate_on, "
                            "max_walk, max_lift_off, max_tilt_deg, score, step_loop, "
                            "overrides, render_mode")
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode = {render_mode!r}: must be one of "
                             f"{self.metadata['render_modes']} or None")
        self.render_mode = render_mode
        self._gui: bool | None = None  # decided when the first world is built
        #: Set by washenv's registration (EpisodeLengthCheck): gym.make's TimeLimit, if any.
        self.time_limit: int | None = None
        all_overrides = dict(overrides or {})
        all_overrides["imu.sample_period"] = imu_period
        if per_side:
            all_overrides["actuator.per_side"] = True
        self.params = MachineParams.from_preset(preset, all_overrides)
        dt = self.params.sim.dt
        steps = control_period / dt
        if not (control_period >= imu_period and abs(steps - round(steps)) < 1e-6):
            raise ValueError(f"control_period = {control_period!r}: must be a whole number of "
                             f"physics steps (sim.dt = {dt}) and at least imu_period = "
                             f"{imu_period}")
        if isinstance(history, bool) or not isinstance(history, int) or not 1 <= history <= 64:
            raise ValueError(f"history = {history!r}: must be an integer in [1, 64]")
        for name, v, hi in (("max_walk", max_walk, 10.0), ("max_lift_off", max_lift_off, 3600.0),
                            ("max_tilt_deg", max_tilt_deg, 90.0)):
            if isinstance(v, bool) or not isinstance(v, int | float) or not 0 < v <= hi:
                raise ValueError(f"{name} = {v!r}: must be a number in (0, {hi}]")
        if isinstance(terminate_on, str) or not isinstance(terminate_on, list | tuple) or \
                any(t not in TERMINATIONS for t in terminate_on):
            raise ValueError(f"terminate_on = {terminate_on!r}: must be a list of names from "
                             f"{list(TERMINATIONS)} (empty: run the whole profile)")
        for name, flag in (("window_rms", window_rms), ("raw_imu", raw_imu),
                           ("per_side", per_side)):
            if not isinstance(flag, bool):
                raise ValueError(f"{name} = {flag!r}: must be true or false")
        self.score = None if score is None else HeadlineScore.load(score)
        self.step_loop = resolve_step_loop(step_loop)
        self.profile = SpinProfile.from_spec(profile)
        self._load_source = self._resolve_load_source(load)
        self.config = SpinCycleConfig(
            preset=preset,
            load=load if isinstance(load, LoadSpec | str) else LoadSpec.from_dict(load),
            profile=self.profile, control_period=control_period, imu_period=imu_period,
            reward=resolve_weights(reward), per_side=per_side, history=history, raw_imu=raw_imu,
            max_walk=float(max_walk), max_lift_off=float(max_lift_off), overrides=all_overrides,
            terminate_on=tuple(dict.fromkeys(terminate_on)), max_tilt_deg=float(max_tilt_deg),
            window_rms=window_rms, score=None if self.score is None else self.score.name)
        if "headline" in self.config.reward and self.score is None:
            raise ValueError("reward 'headline' needs a score; score = None was given")
        self._failure_cost = failure_cost(self.config.reward)

        self.action_space: spaces.Space = (spaces.MultiDiscrete([N_LEVELS, N_LEVELS])
                                           if per_side else spaces.Discrete(N_LEVELS))
        self.observation_names = self._build_observation_names()
        n = len(self.observation_names)
        self.observation_space = spaces.Box(-OBS_CLIP, OBS_CLIP, (n,), np.float32)
        # G needs the last two samples even when the observation shows only one.
        self._kept_samples = max(history, 2)
        self.plant: Plant | None = None
        self.load: LoadSpec | None = None
        self._needs_reset = True

    @property
    def episode_steps(self) -> int:
        """Control steps of a whole-profile episode: ceil(profile duration / control period)."""
        return math.ceil(self.profile.duration / self.config.control_period - 1e-9)

    def _check_time_limit(self) -> None:
        limit = self.time_limit
        if limit is None and self.spec is not None:
            limit = self.spec.max_episode_steps
        n = self.episode_steps
        if limit is not None and limit < n:
            raise ValueError(
                f"max_episode_steps = {limit} is smaller than this env's episode length, "
                f"{n} control steps (profile {self.profile.duration:g} s / control_period "
                f"{self.config.control_period:g} s): Gymnasium's TimeLimit would cut every "
                f"episode short. Pass max_episode_steps={n} (or more) to gym.make, or "
                "max_episode_steps=-1 for no TimeLimit (the env truncates at the profile's "
                "end itself); with config='rl' use washenv/SpinCycleRL-v0")

    def _use_gui(self) -> bool:
        """render_mode 'human': PyBullet's GUI, unless there is no display (a warning)."""
        if self._gui is None:
            self._gui = self.render_mode == "human"
            headless = sys.platform.startswith(("linux", "freebsd")) and not (
                os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
            if self._gui and headless:
                warnings.warn("render_mode = 'human': no display (DISPLAY is unset), so "
                              "PyBullet's GUI cannot open; running without a window (use "
                              "render_mode = 'rgb_array' for frames)", RuntimeWarning,
                              stacklevel=3)
                self._gui = False
        return self._gui

    # ------------------------------------------------------------------ set-up helpers
    @staticmethod
    def _resolve_load_source(load: Any) -> Any:
        if isinstance(load, LoadSpec):
            return load
        if isinstance(load, Mapping):
            return LoadSpec.from_dict(load)
        if isinstance(load, str):
            if load == "default":
                return LoadSpec()
            from washenv.loads import load_set  # the load sets module part

            return load_set(load)
        raise ValueError(f"load = {load!r}: must be a LoadSpec, a mapping, 'default' or the "
                         "name of a load set in configs/loads/")

    def _build_observation_names(self) -> list[str]:
        names = []
        per_sample = list(SIGNAL_SCALES)
        if self.config.raw_imu:
            per_sample += ["rate_x", "rate_y", "rate_z", "accel_x", "accel_y", "accel_z"]
        if self.config.window_rms:
            per_sample += [f"{s}_rms_{a}" for s in ("gyro", "accel") for a in "xyz"]
        for k in range(self.config.history):
            lag = self.config.history - 1 - k
            names += [f"{s}[t-{lag}]" if lag else s for s in per_sample]
        return names + ["drum_rpm", "level_left", "level_right", "phase"]

    def _draw_load(self, options: Mapping[str, Any] | None) -> LoadSpec:
        if options and "load" in options:
            spec = options["load"]
            return spec if isinstance(spec, LoadSpec) else LoadSpec.from_dict(spec)
        src = self._load_source
        if isinstance(src, LoadSpec):
            return src
        seed = int(self.np_random.integers(2**31))
        return src.loads_for(1, seed)[0]

    # ------------------------------------------------------------------ gym API
    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self._check_time_limit()
        if options and set(options) - {"load"}:
            raise ValueError(f"reset options {sorted(set(options) - {'load'})}: only 'load' "
                             "is allowed")
        load = self._draw_load(options)
        if self.plant is None or load != self.load:
            if self.plant is not None:
                self.plant.close()
            self.plant = Plant(self.params, load, self.profile, gui=self._use_gui(),
                               step_loop=self.step_loop)
            self.load = load
        plant_rng = np.random.default_rng(self.np_random.integers(2**63))
        state = self.plant.reset(plant_rng)
        self._samples = [state.imu_samples[-1]] * self._kept_samples
        self._ep_omega_paper: list[float] = []
        self._ep_omega_measured: list[float] = []
        self._ep_theta: list[np.ndarray] = []
        self._ep_alpha: list[np.ndarray] = []
        self._prev_slip = 0.0
        self._prev_lift = 0.0
        self._prev_truth = self._truth_sums()
        self._worst_reward = 0.0
        self._control_steps = 0
        self._last_obs = self._observation()
        self._needs_reset = False
        self._geometry = self._walk_geometry()
        j0 = metrics.vibration_j(self._samples[-1].theta_deg, self._samples[-1].alpha_dps2)
        info = self._base_info(state.suspension, j=j0, g=0.0,
                               omega_paper=float("nan"), omega_measured=float("nan"))
        info.pop("omega_walk_paper_rpm")
        info.pop("omega_walk_measured_rpm")
        return self._last_obs, info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self._needs_reset or self.plant is None:
            raise RuntimeError("step() called before reset() or after the episode ended; "
                               "call reset() first")
        left, right = self._validate_action(action)
        plant = self.plant
        plant.command(left, right if self.config.per_side else None)
        n_steps = int(round(self.config.control_period / plant.dt))
        omegas_p, omegas_m, thetas, alphas = [], [], [], []
        done_steps = 0
        try:
            while done_steps < n_steps:
                chunk = min(plant.steps_to_next_imu_sample, n_steps - done_steps)
                st = plant.advance(chunk * plant.dt)
                done_steps += chunk
                for smp in st.imu_samples:
                    self._samples = (self._samples + [smp])[-self._kept_samples:]
                    thetas.append(np.asarray(smp.theta_deg))
                    alphas.append(np.asarray(smp.alpha_dps2))
                    omegas_p.append(self._omega_paper(smp.t))
                    omegas_m.append(self._omega_measured(st.suspension))
        except PlantUnstable as exc:
            self._needs_reset = True
            # A blow-up ends the episode like any early end: this step and the rest are
            # charged, so driving the plant unstable never pays.
            charged, charge = self._charge_rest()
            summary = self._episode_summary(unstable=True)
            summary["charged_steps"] = charged
            info = {"unstable": True, "unstable_reason": str(exc), "t": plant.t,
                    SUMMARY_KEY: summary}
            return self._last_obs.copy(), charge, True, False, info

        self._ep_omega_paper += omegas_p
        self._ep_omega_measured += omegas_m
        self._ep_theta += thetas
        self._ep_alpha += alphas
        # G over one sampling period T_s (eq. 21): the last two IMU samples, whatever the
        # observation's history length.
        prev, latest = self._samples[-2], self._samples[-1]
        j_now = metrics.vibration_j(latest.theta_deg, latest.alpha_dps2)
        j_prev = metrics.vibration_j(prev.theta_deg, prev.alpha_dps2)
        g = metrics.gradient_g(j_now, j_prev, self.config.imu_period)

        truth = plant.truth
        terms = self._reward_terms(omegas_p, omegas_m, thetas, alphas, truth)
        reward = float(sum(w * terms[k] for k, w in self.config.reward.items()))
        self._control_steps += 1
        self._worst_reward = min(self._worst_reward, reward)
        obs = self._observation()
        self._last_obs = obs
        # A count, not the accumulated time: t drifts by ~1e-11 s a step, which over a
        # long profile would run one control step past its end.
        truncated = self._control_steps >= self.episode_steps
        reasons = self._termination_reasons(truth)
        terminated = bool(reasons)
        charged = 0
        if terminated and not truncated:
            charged, charge = self._charge_rest()
            reward += charge
        info = self._base_info(plant.last_output, j=j_now, g=g,
                               omega_paper=omegas_p[-1] if omegas_p else float("nan"),
                               omega_measured=omegas_m[-1] if omegas_m else float("nan"))
        info["reward_terms"] = terms
        info["termination"] = reasons
        if terminated or truncated:
            self._needs_reset = True
            episode = self._episode_summary(unstable=False)
            episode["charged_steps"] = charged
            info[SUMMARY_KEY] = episode
        return obs, reward, terminated, bool(truncated and not terminated), info

    def _termination_reasons(self, truth: Any) -> list[str]:
        reasons = []
        if truth.max_tilt > math.radians(self.config.max_tilt_deg):
            reasons.append(TIPPED)
        on = self.config.terminate_on
        if "walked" in on and truth.drift > self.config.max_walk:
            reasons.append("walked")
        if "lift_off" in on and truth.max_lift_off_run > self.config.max_lift_off:
            reasons.append("lift_off")
        if "tub_strike" in on and truth.strikes > 0:
            reasons.append("tub_strike")
        return reasons

    def _charge_rest(self) -> tuple[int, float]:
        """The control steps an early end cuts off (those not yet rewarded) and their
        charge: each at the worst reward so far (if negative) minus the failure cost,
        so that ending early never raises the return."""
        steps = max(0, self.episode_steps - self._control_steps)
        return steps, steps * (self._worst_reward - self._failure_cost)

    def render(self) -> np.ndarray | None:
        """rgb_array: the machine now, a (300, 400, 3) uint8 frame (None before reset).

        PyBullet's TinyRenderer on the CPU (no display needed), from visual-only shapes
        (washenv/plant/world.py): rendering never changes the simulation.
        """
        if self.render_mode != "rgb_array" or self.plant is None:
            return None
        kw = {"physicsClientId": self.plant.client}
        w, h = FRAME_SIZE
        view = pb.computeViewMatrixFromYawPitchRoll(
            CAMERA["target"], CAMERA["distance"], CAMERA["yaw"], CAMERA["pitch"], 0, 2, **kw)
        proj = pb.computeProjectionMatrixFOV(45, w / h, 0.1, 10, **kw)
        _, _, rgba, _, _ = pb.getCameraImage(w, h, view, proj, renderer=pb.ER_TINY_RENDERER,
                                             **kw)
        return np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3].copy()

    def close(self) -> None:
        if self.plant is not None:
            self.plant.close()
            self.plant = None
        self._needs_reset = True

    # ------------------------------------------------------------------ internals
    def _validate_action(self, action: Any) -> tuple[int, int]:
        if self.config.per_side:
            arr = np.asarray(action)
            if arr.shape != (2,) or not np.issubdtype(arr.dtype, np.integer):
                raise ValueError(f"action = {action!r}: must be 2 integer levels (left, right) "
                                 f"in [0, {N_LEVELS - 1}]")
            left, right = int(arr[0]), int(arr[1])
        else:
            arr = np.asarray(action)
            if arr.shape not in ((), (1,)) or not np.issubdtype(arr.dtype, np.integer) \
                    or isinstance(action, bool):
                raise ValueError(f"action = {action!r}: must be one integer level in "
                                 f"[0, {N_LEVELS - 1}] (got dtype {arr.dtype}, shape {arr.shape})")
            left = right = int(arr.reshape(-1)[0])
        for v in (left, right):
            if not 0 <= v < N_LEVELS:
                raise ValueError(f"action = {action!r}: levels must be in [0, {N_LEVELS - 1}]")
        return left, right

    def _observation(self) -> np.ndarray:
        vals: list[float] = []
        for smp in self._samples[-self.config.history:]:
            vals += [v / SIGNAL_SCALES["theta_x"] for v in smp.theta_deg]
            vals += [v / SIGNAL_SCALES["alpha_x"] for v in smp.alpha_dps2]
            if self.config.raw_imu:
                vals += [v / RATE_SCALE for v in smp.rate_dps]
                a = smp.accel_g
                vals += [a[0] / ACCEL_SCALE, a[1] / ACCEL_SCALE, (a[2] - 1.0) / ACCEL_SCALE]
            if self.config.window_rms:
                vals += [v / RATE_RMS_SCALE for v in smp.gyro_rms_dps]
                vals += [v / ACCEL_RMS_SCALE for v in smp.accel_rms_g]
        plant = self.plant
        assert plant is not None
        lvl = plant.levels
        vals += [plant.drum_rpm() / 1000.0, lvl[0] / (N_LEVELS - 1), lvl[1] / (N_LEVELS - 1),
                 self.profile.phase(plant.t)]
        obs = np.clip(np.asarray(vals, dtype=np.float32), -OBS_CLIP, OBS_CLIP)
        return np.nan_to_num(obs, nan=0.0, posinf=OBS_CLIP, neginf=-OBS_CLIP)

    def _walk_geometry(self) -> metrics.WalkGeometry:
        plant = self.plant
        assert plant is not None and self.load is not None
        p = plant.params
        lumps = self.load.lumps
        m_u = sum(lp.mass for lp in lumps)
        x_lump = sum(lp.mass * lp.axial * p.drum.length / 2 for lp in lumps) / m_u
        r_lump = sum(lp.mass * lp.radius for lp in lumps) / m_u
        back = p.cabinet.foot_half_spacing_x  # depths are measured from the back feet
        return metrics.WalkGeometry(
            machine_mass=plant.total_mass, x1=back + 0.0, x2=back + p.tub.center_x + x_lump,
            friction_n=plant.foot_mu, unbalance_mass=m_u, unbalance_radius=r_lump)

    def _omega_paper(self, t: float) -> float:
        plant = self.plant
        assert plant is not None
        f_left, f_right = plant.params.damper.force_limits(*plant.levels)
        return metrics.omega_walk_paper(t, f_left, f_right, plant.params.paper_index,
                                        plant.params.sim.gravity)

    def _omega_measured(self, out: Any) -> float:
        # eq. 15-16 with the simulated elements: each damper's actual force magnitude and
        # each spring's change of tension from its preload, at their actual angles.
        plant = self.plant
        assert plant is not None
        a = b = 0.0
        for f, ang in zip(out.damper_force, out.damper_angle, strict=True):
            a -= abs(f) * math.sin(ang)
            b -= abs(f) * math.cos(ang)
        t0 = plant.suspension.design_spring_tension
        for f, ang in zip(out.spring_tension, out.spring_angle, strict=True):
            a -= (f - t0) * math.sin(abs(ang))
            b -= (f - t0) * math.cos(abs(ang))
        return metrics.omega_walk_measured(a, b, self._geometry, plant.params.sim.gravity)

    def _reward_terms(self, omegas_p, omegas_m, thetas, alphas, truth) -> dict[str, float]:
        terms = {"j_omega": float(np.mean(omegas_p)) / 1000.0 if omegas_p else 0.0,
                 "j_omega_measured": float(np.mean(omegas_m)) / 1000.0 if omegas_m else 0.0}
        if thetas:
            th = np.abs(np.array(thetas)).mean(axis=0)
            al = np.abs(np.array(alphas)).mean(axis=0)
            means = dict(zip(metrics.SIGNALS, [*th, *al], strict=True))
            terms["j_v"] = j_v_term(means, SIGNAL_SCALES)
            terms["j_v_paper"] = j_v_term(means, PAPER_UNITS)
        else:
            terms["j_v"] = terms["j_v_paper"] = 0.0
        terms["walk"] = walk_term(truth.slip - self._prev_slip,
                                  truth.lift_off_time - self._prev_lift)
        self._prev_slip, self._prev_lift = truth.slip, truth.lift_off_time
        sums = self._truth_sums()
        if self.score is not None:
            steps, floor2, slip, impulse = (b - a for a, b in zip(self._prev_truth, sums,
                                                                   strict=True))
            total = round(self.profile.duration / self.params.sim.dt)
            terms["headline"] = -self.score.step_cost(floor2 / max(steps, 1.0), steps / total,
                                                      1e3 * slip, impulse)
        else:
            terms["headline"] = 0.0
        self._prev_truth = sums
        return terms

    def _truth_sums(self) -> tuple[float, float, float, float]:
        """Physics steps, sum of squared dynamic floor force, slip (m), strike impulse."""
        assert self.plant is not None
        a = self.plant.truth.acc
        return (float(a[kernel.STEPS]), float(a[kernel.SUM_FLOOR_V2] + a[kernel.SUM_FLOOR_H2]),
                self.plant.truth.slip, float(a[kernel.STRIKE_IMPULSE]))

    def _base_info(self, out: Any, *, j: float, g: float, omega_paper: float,
                   omega_measured: float) -> dict[str, Any]:
        plant = self.plant
        assert plant is not None
        truth = plant.truth
        smp = self._samples[-1]
        return {
            "t": plant.t, "level": plant.levels, "drum_rpm": plant.drum_rpm(),
            "target_rpm": self.profile.rpm_at(plant.t), "J": j, "G": g,
            "omega_walk_paper_rpm": omega_paper, "omega_walk_measured_rpm": omega_measured,
            "theta_deg": np.asarray(smp.theta_deg, dtype=float),
            "alpha_dps2": np.asarray(smp.alpha_dps2, dtype=float),
            "rate_dps": np.asarray(smp.rate_dps, dtype=float),
            "accel_g": np.asarray(smp.accel_g, dtype=float),
            "damper_force_n": out.damper_force, "damper_stroke_m": out.damper_stroke,
            "slip_mm": 1e3 * truth.slip, "drift_mm": 1e3 * truth.drift,
            "lift_off_s": truth.lift_off_time, "excursion_mm": 1e3 * truth.excursion,
            "foot_normal_n": tuple(truth.foot_normal), "unstable": False,
            "load": self.load.name if self.load is not None else None,
        }

    def _episode_summary(self, *, unstable: bool) -> dict[str, Any]:
        plant = self.plant
        assert plant is not None
        summary: dict[str, Any] = {"unstable": unstable, "duration_s": plant.t}
        if self._ep_theta and not unstable:
            jv = metrics.j_v_per_signal(np.array(self._ep_theta), np.array(self._ep_alpha))
            summary.update({f"J_v_{k}": v for k, v in jv.items()})
            summary["J_omega_paper_rpm"] = metrics.j_omega(self._ep_omega_paper)
            summary["J_omega_measured_rpm"] = metrics.j_omega(self._ep_omega_measured)
            summary["n_samples"] = len(self._ep_theta)
        summary.update(plant.truth.summary())
        if self.score is not None and not unstable:
            summary["headline"] = self.score.score(summary)
        return summary

    def resolved_config(self) -> dict[str, Any]:
        """Every resolved parameter of the machine and the env, as plain data."""
        cfg = asdict(self.config)
        cfg["load"] = self.config.load.to_dict() if isinstance(self.config.load, LoadSpec) \
            else self.config.load
        cfg["params"] = self.params.to_dict()
        return cfg
