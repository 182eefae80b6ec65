"""washenv/SpinControl-v0: unbalance-aware spin control, where knowing the load pays.

The version file: the env's documentation and its Gymnasium methods; its units are in
:mod:`washenv.envs.spin_control` (config, drum command, observation) and it shares the
plant, the sensors, the simulation step and the episode's bookkeeping with SpinCycle.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces

from washenv.envs.base import PlantEnv
from washenv.envs.spin_control.control_config import (
    DRUM_COMMANDS,
    SpinControlConfig,
    resolve_config,
)
from washenv.envs.spin_control.drum import RUN, DrumCommand
from washenv.envs.spin_control.observation import SpinObservation
from washenv.envs.spin_cycle.cycle_config import draw_load
from washenv.envs.spin_cycle.signals import SUMMARY_KEY, StepFloorForce, step_info, vibration_j_g
from washenv.envs.spin_cycle.stepping import TIPPED, Episode, WalkingIndex, simulate
from washenv.envs.time_limit import check_time_limit
from washenv.loads import LoadSet, load_set
from washenv.loads.wet import WetLoad
from washenv.params import N_LEVELS, MachineParams
from washenv.plant import Plant, PlantUnstable, kernel
from washenv.plant.plant import resolve_step_loop
from washenv.plant.world import drum_mass_properties
from washenv.score import SpinScore
from washenv.spin import Laundry, g_level
from washenv.spin_profiles import SpinProfile

__all__ = ["DRUM_COMMANDS", "SpinControlConfig", "SpinControlEnv"]


class SpinControlEnv(PlantEnv):
    """
    ## Description
    The spin phase of a front-loading washer, from the distribution plateau (93 rpm, the
    laundry plastered on the drum wall) to the end of a fixed time budget (60 s). The
    agent sets the dampers as in ``SpinCycle-v0`` and commands the drum: faster, hold,
    slower, or redistribute (drop below the plastering speed, tumble, re-plaster). The
    laundry is wet: the spin extracts its water, more at a higher g-level and the longer
    it runs, so spinning fast and long pays; but the unbalanced laundry walks the cabinet,
    strikes the tub against its stop and shakes the floor, more the larger the unbalance.
    Firmware meets this by measuring the unbalance at the plateau from the motor's torque
    ripple, redistributing when it is too high and capping the top speed by it. Which
    choice is best depends on the load, which the controller can only infer from its
    sensors. Plant, IMU and ground truth are SpinCycle's (the README); the water, the
    masses that fall with it and the redistribution are :mod:`washenv.spin`.

    ## Action Space
    ``MultiDiscrete([12, 4])``: the damper level of Table 1 (0 = stiffest, through the
    step motor as in SpinCycle), and the drum command (0 hold, 1 faster: +30 rpm/s up to
    1,400 rpm, 2 slower: -60 rpm/s down to the plateau, 3 redistribute). A redistribution
    runs by itself (down to 45 rpm at 60 rpm/s, 4 s of tumbling, back to the plateau at
    30 rpm/s, about 7 s from the plateau); the drum commands of its steps are ignored.
    ``info["action_mask"]`` says which drum commands apply now (for a masking policy).

    ## Observation Space
    ``Box(-10, 10, (n,), float32)``; names in ``env.unwrapped.observation_names``: the
    last 3 IMU samples (theta, alpha, window RMS of each gyro and accelerometer axis),
    the last 3 drive samples (torque mean over the period / 10 N m, its ripple RMS over
    the last drum revolution / 2 N m), the measured and commanded drum speed (/ 1,000
    rpm), the damper level (/ 11), whether a redistribution runs, how many were done
    (/ 3), the fraction of the budget left. Never the load, its water or its unbalance.

    ## Rewards
    The task score ``configs/score/spin-v1.yaml`` (lower is better): the extraction
    shortfall (RMC at the end against cotton's mechanical limit, per 5 points) plus the
    headline score's floor force, slip and strike terms over the whole budget. The reward
    telescopes, ``r_t = S_{t-1} - S_t`` with ``S_0 = 0`` and S_t the score of the episode
    so far (its floor RMS normalised over the whole budget's physics steps): **an
    episode's return equals minus its score**, ``info["episode_summary"]["headline"]``
    (the harness ranks every task by that column). The first step carries the initial
    shortfall of the wet load, the same for every policy.

    ## Starting State
    The machine at rest on its feet, the drum at the plateau speed at a random angle, the
    dampers at level 0, fresh IMU biases and drive-sensor noise; the load's lumps where
    it says. A different load rebuilds the world.

    ## Episode End
    **Terminated** when the time budget is spent (``budget_s``, 200 steps of 0.3 s).
    Terminated early by a catastrophe: the cabinet tilted past ``max_tilt_deg`` (tipped)
    or an unstable simulation (``info["unstable"]``). It ends the spin with the laundry
    as wet as it came and adds the score's ``catastrophe_charge`` (1000), so failing early
    never pays. **Truncated** only by an explicit shorter TimeLimit.

    ## Arguments
    ``load`` (a WetLoad, a mapping, or a wet load set: ``spin-train`` by default, drawn
    per reset), ``budget_s`` (60), ``control_period`` (0.3 s: the IMU and drive sample
    period too), ``history`` (3), ``drive`` (``{accel_rpm_s: 30, decel_rpm_s: 60,
    max_rpm: 1400, plateau_rpm: 93, tumble_rpm: 45, tumble_s: 4}``), ``water``
    (washenv.spin.water's ExtractionParams), ``redistribution`` (washenv.spin.laundry's
    RedistributionParams), ``max_tilt_deg``, ``preset``, ``overrides`` (plant parameters),
    ``score`` (``spin-v1``, or None for no score), ``step_loop``, ``render_mode``
    ("rgb_array"). ``reset(options={"load": spec})`` fixes the next load.

    ## Version History
    * v0: initial release.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, **kwargs: Any) -> None:
        self.config, run = resolve_config(kwargs)
        cfg = self.config
        self.render_mode = run["render_mode"]
        if self.render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode = {self.render_mode!r}: must be 'rgb_array' or None")
        self.step_loop = resolve_step_loop(run["step_loop"])
        overrides = {**dict(cfg.overrides), "imu.sample_period": cfg.control_period,
                     "drum.max_rpm": max(1600.0, cfg.drive.max_rpm)}
        self.params = MachineParams.from_preset(cfg.preset, overrides)
        self.score = None if cfg.score is None else SpinScore.load(cfg.score)
        self._load_source = self._resolve_load(cfg.load)
        self._physics_steps = int(round(cfg.control_period / self.params.sim.dt))
        self.episode_steps = int(round(cfg.budget_s / cfg.control_period))
        self._whole_steps = self.episode_steps * self._physics_steps
        self.action_space = spaces.MultiDiscrete([N_LEVELS, len(DRUM_COMMANDS)])
        self._observation = SpinObservation(cfg.history)
        self.observation_names = self._observation.names
        self.observation_space = self._observation.space
        self.time_limit = None
        self.plant: Plant | None = None
        self.load: WetLoad | None = None
        self.laundry: Laundry | None = None
        self._drum = DrumCommand(cfg.drive, cfg.control_period)
        self._episode = Episode()
        self._walking: WalkingIndex | None = None
        self._reference: list[Any] = []
        self._rng = np.random.default_rng(0)
        self._prev_score = 0.0
        self._floor = StepFloorForce()
        self._last_obs = np.zeros(self.observation_space.shape, np.float32)

    @staticmethod
    def _resolve_load(load: Any) -> WetLoad | LoadSet:
        if isinstance(load, WetLoad):
            return load
        if isinstance(load, dict):
            return WetLoad.from_dict(load)
        if isinstance(load, str):
            ls = load_set(load)
            if not ls.wet:
                raise ValueError(f"load = {load!r}: a SpinCycle load set; SpinControl needs "
                                 "a wet one (configs/loads/spin-*.yaml, `load: wet`)")
            return ls
        raise ValueError(f"load = {load!r}: must be a WetLoad, a mapping or the name of a "
                         "wet load set")

    # ------------------------------------------------------------------ Gymnasium
    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        limit, registered = self.time_limit, self.time_limit_registered
        check_time_limit(limit, self.episode_steps, self.config.budget_s,
                         self.config.control_period, registered=registered)
        load = draw_load(self._load_source, options, self.np_random, WetLoad)
        laundry = Laundry(load, self.config.water, self.config.redistribution)
        plant_load = laundry.plant_load(load.foot_mu)
        if self.plant is None or load != self.load:
            if self.plant is not None:
                self.plant.close()
            profile = SpinProfile.constant(self.config.drive.plateau_rpm, self.config.budget_s)
            self.plant = Plant(self.params, plant_load, profile, step_loop=self.step_loop)
            self.plant.attach_drive_sensor()
            self.load = load
        plant = self.plant
        self.laundry = laundry
        self._rng = np.random.default_rng(self.np_random.integers(2**63))
        state = plant.reset(np.random.default_rng(self.np_random.integers(2**63)))
        self._drum.reset()
        self._observation.reset(state.imu_samples[-1])
        self._reference = [state.reference_samples[-1]] * 2
        self._episode.start()
        self._walking = WalkingIndex(plant, plant_load)
        self._water0 = laundry.water_kg
        self._prev_score = 0.0
        self._floor.reset()
        self._last_obs = self._build_observation()
        return self._last_obs, self._info([], reset=True)

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        plant, laundry, walking = self.plant, self.laundry, self._walking
        if not self._episode.running or plant is None or laundry is None or walking is None:
            raise RuntimeError("step() called before reset() or after the episode ended; "
                               "call reset() first")
        level, command = self._validate(action)
        plant.command(level)
        seg = self._drum.step(command)
        if seg.tumble_started:
            laundry.tumble()
            self._apply_masses()
        if seg.replastered:
            laundry.replaster(self._rng)
            self._apply_masses()
        t0, t1 = plant.t, plant.t + self.config.control_period
        points = ((0.0, seg.rpm_start), (t0, seg.rpm_start), (t1, seg.rpm_end))
        plant.set_profile(SpinProfile(points if t0 > 0 else (points[0], points[2])))
        rpm0 = plant.drum_rpm()
        n_drive = len(plant.drive_samples)
        try:
            samples = simulate(plant, self._physics_steps, self._observation, walking)
        except PlantUnstable as exc:
            return self._end(catastrophe="unstable", detail=str(exc))
        self._episode.add(samples)
        self._reference = (self._reference + samples.reference)[-2:]
        self._observation.push_drive(plant.drive_samples[n_drive:])
        rpm1 = plant.drum_rpm()
        # The step's mean g-level: the mean of omega^2 over a linear ramp from rpm0 to rpm1.
        rpm_rms = math.sqrt((rpm0 * rpm0 + rpm0 * rpm1 + rpm1 * rpm1) / 3.0)
        laundry.extract(self.config.control_period,
                        g_level(rpm_rms, self.config.water.drum_radius, self.params.sim.gravity))
        self._apply_masses()
        if plant.truth.max_tilt > math.radians(self.config.max_tilt_deg):
            return self._end(catastrophe=TIPPED)
        self._last_obs = self._build_observation()
        score = self._score_so_far(laundry.rmc)
        reward = self._prev_score - score
        self._prev_score = score
        terminated = self._episode.control_steps >= self.episode_steps
        info = self._info([], reward_terms={"score_so_far": score})
        if terminated:
            info[SUMMARY_KEY] = self._summary(catastrophe=None)
        return self._last_obs, reward, terminated, False, info

    def action_masks(self) -> np.ndarray:
        """Which actions apply now, flat (12 levels, then 4 drum commands): sb3-contrib's
        MaskablePPO reads it. Every level always; the drum commands of
        ``DrumCommand.allowed``."""
        return np.array([True] * N_LEVELS + list(self._drum.allowed), dtype=bool)


    # ------------------------------------------------------------------ internals
    def _validate(self, action: Any) -> tuple[int, int]:
        arr = np.asarray(action)
        if arr.shape != (2,) or not np.issubdtype(arr.dtype, np.integer):
            raise ValueError(f"action = {action!r}: must be 2 integers (damper level in "
                             f"[0, {N_LEVELS - 1}], drum command in [0, "
                             f"{len(DRUM_COMMANDS) - 1}]: {', '.join(DRUM_COMMANDS)})")
        level, command = int(arr[0]), int(arr[1])
        if not 0 <= level < N_LEVELS:
            raise ValueError(f"action = {action!r}: the damper level must be in "
                             f"[0, {N_LEVELS - 1}]")
        if not 0 <= command < len(DRUM_COMMANDS):
            raise ValueError(f"action = {action!r}: the drum command must be in "
                             f"[0, {len(DRUM_COMMANDS) - 1}] ({', '.join(DRUM_COMMANDS)})")
        return level, command

    def _apply_masses(self) -> None:
        assert self.plant is not None and self.laundry is not None
        drum = drum_mass_properties(self.params, self.laundry.plant_load(None))
        self.plant.set_masses(drum.mass, drum.inertia, drum.lump_masses)

    def _build_observation(self) -> np.ndarray:
        assert self.plant is not None
        d = self._drum
        left = self.episode_steps - self._episode.control_steps
        return self._observation.build(self.plant.drum_rpm(), d.target,
                                       self.plant.levels[0], d.mode != RUN,
                                       d.redistributions, left / self.episode_steps)

    def _score_so_far(self, rmc: float) -> float:
        """S_t: the score of the episode so far, its floor RMS over the whole budget's
        physics steps (0 without a score)."""
        if self.score is None:
            return 0.0
        assert self.plant is not None
        a, n = self.plant.truth.acc, self._whole_steps
        floor = math.hypot(math.sqrt(float(a[kernel.SUM_FLOOR_V2]) / n),
                           math.sqrt(float(a[kernel.SUM_FLOOR_H2]) / n))
        return sum(self.score.terms(rmc, floor, 1e3 * self.plant.truth.slip,
                                    self.plant.truth.strike_impulse).values())

    def _summary(self, catastrophe: str | None) -> dict[str, Any]:
        assert self.plant is not None and self.laundry is not None and self.load is not None
        laundry, drum = self.laundry, self._drum
        summary = self._episode.end(self.plant, None, unstable=catastrophe == "unstable",
                                    charged_steps=0)
        rmc_end = self.load.rmc0 if catastrophe else laundry.rmc
        summary.update({
            "rmc0": self.load.rmc0, "rmc_end": rmc_end,
            "water_removed_kg": self._water0 - laundry.water_kg,
            "top_rpm": drum.top_rpm, "redistributions": float(drum.redistributions),
            "unbalance0_kgm": self.load.unbalance_moment(),
            "unbalance_end_kgm": laundry.unbalance_kgm(),
            "catastrophe": catastrophe or "",
        })
        if self.score is not None and catastrophe != "unstable":
            summary["headline"] = self.score.score({**summary,
                                                    "catastrophe": bool(catastrophe)})
        return summary

    def _end(self, catastrophe: str, detail: str = ""
             ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """A catastrophe: the episode ends, charged (the score's docstring)."""
        assert self.plant is not None
        summary = self._summary(catastrophe)
        final = 0.0
        if self.score is not None:
            # As wet as it came, plus the charge (a blown-up state may not even have a
            # finite score: then the charge on top of the score so far).
            final = self._score_so_far(summary["rmc_end"]) + self.score.catastrophe_charge
            if not math.isfinite(final):
                final = self._prev_score + self.score.catastrophe_charge
            summary["headline"] = final
        reward = self._prev_score - final
        self._episode.running = False
        info = self._info([catastrophe])
        info[SUMMARY_KEY] = summary
        info["unstable"] = catastrophe == "unstable"
        if detail:
            info["unstable_reason"] = detail
        return self._last_obs.copy(), reward, True, False, info

    def _info(self, reasons: list[str], *, reset: bool = False,
              reward_terms: dict[str, float] | None = None) -> dict[str, Any]:
        assert self.plant is not None and self.laundry is not None and self._walking
        plant, drum = self.plant, self._drum
        j, g = vibration_j_g(self._reference, plant.reference.period)
        out = plant.last_output
        info = step_info(plant, plant.profile, None, self._observation.samples[-1], out, j=j,
                         g=g, omega_paper=self._walking.paper(plant.t),
                         omega_measured=self._walking.measured(out))
        info.update({
            "load": self.load.name if self.load is not None else None,
            "target_rpm": drum.target, "drum_mode": drum.mode,
            "redistributions": drum.redistributions,
            "action_mask": self.action_masks(),
            "termination": reasons, "reward_terms": reward_terms or {},
            "floor_force_rms_step_n": 0.0 if reset else self._floor.step(plant),
            # What no firmware sensor gives: for privileged baselines (the oracle) and
            # for analysis only; a policy that reads it is not comparable.
            "privileged": {"rmc": self.laundry.rmc, "water_kg": self.laundry.water_kg,
                           "unbalance_kgm": self.laundry.unbalance_kgm(),
                           "lump_kg": self.laundry.lump_kg()},
        })
        if reset:
            info.pop("omega_walk_paper_rpm", None)
            info.pop("omega_walk_measured_rpm", None)
        return info
