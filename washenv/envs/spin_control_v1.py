"""washenv/SpinControl-v1: unbalance-aware spin control, where knowing the load pays.

The version file: the env's documentation and its Gymnasium methods; its units are in
:mod:`washenv.envs.spin_control` (config, drum command, observation) and it shares the
plant, the sensors, the simulation step and the episode's bookkeeping with SpinCycle.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces

from washenv.envs.core.base import (
    TIPPED,
    ActionPart,
    PlantEnv,
    StepResult,
    StepSamples,
    WalkingIndex,
    integer_action,
    simulate,
)
from washenv.envs.core.env_arguments import RUN_ARGUMENTS, UNSET, given_arguments
from washenv.envs.core.signals import SUMMARY_KEY, VibrationJG, step_info
from washenv.envs.spin_control.control_config import (
    CONFIG_FIELDS,
    RENDER_MODES,
    DrumDrive,
    SpinControlConfig,
    drum_commands,
    resolve_config,
)
from washenv.envs.spin_control.interface import RUN, DrumCommand, SpinObservation
from washenv.laundry import ExtractionParams, Laundry, RedistributionParams, g_level
from washenv.loads import LoadSet, load_set
from washenv.loads.wet import WetLoad
from washenv.params import N_LEVELS, MachineParams
from washenv.plant import Plant, PlantUnstable
from washenv.plant.plant import resolve_step_loop
from washenv.score import SPIN_SCORE, SpinScore
from washenv.spin_profiles import SpinProfile

__all__ = ["SpinControlConfig", "SpinControlEnv", "drum_commands"]

UNSTABLE = "unstable"


class SpinControlEnv(PlantEnv):
    """
    ## Description
    The spin phase of a front-loading washer, from the distribution plateau (93 rpm, the
    laundry plastered on the drum wall) to the end of a fixed time budget (60 s). The
    agent sets the dampers as in ``SpinCycle-v0`` and commands the drum: a speed
    set-point, hold, or redistribute (drop below the plastering speed, tumble,
    re-plaster). The laundry is wet: the spin extracts its water, more at a higher
    g-level and the longer it runs, so spinning fast and long pays; but the unbalanced
    laundry walks the cabinet, strikes the tub against its stop and shakes the floor. Its
    lumps unbalance the drum two ways: statically (the drum's centre of mass off its
    axis), which the motor's torque ripple reads, and as a couple (a heavy item at the
    back and another at the door, on opposite sides), which the ripple barely sees and the
    cabinet's vibration shows. Firmware measures the unbalance at the plateau,
    redistributes when it is too high, caps the top speed by it, and watches the
    cabinet's vibration on the way up. Which choice is best depends on the load, which the
    controller can only infer from its sensors. Plant, IMU and ground truth are
    SpinCycle's (the README); the water, the masses that fall with it and the
    redistribution are :mod:`washenv.laundry`.

    ## Action Space
    ``MultiDiscrete([12, 16])``: the damper level of Table 1 (0 = stiffest, through the
    step motor as in SpinCycle), and the drum command (``drum_commands(drive)``): 0 hold
    (the set-point becomes the speed commanded now: a ramp stops where it is), 1-14 a
    set-point (93, 200, 300, ..., 1,400 rpm: ``drive.set_points_rpm``), which the drive
    ramps to at ``drive.accel_rpm_s`` (30 rpm/s) up and ``drive.decel_rpm_s`` (60 rpm/s)
    down, 15 redistribute (down to 45 rpm at 60 rpm/s, 4 s of tumbling, back to the
    plateau at 30 rpm/s: about 7 s from the plateau, whatever the next actions say).
    ``action_masks()`` (and ``info["action_mask"]``) says which apply: every level
    always; every drum command, but only "hold" while a redistribution runs.

    ## Observation Space
    ``Box(-10, 10, (49,), float32)``; names in ``env.unwrapped.observation_names``: the
    last 3 IMU samples (theta, alpha, window RMS of each gyro and accelerometer axis over
    its 0.3 s), the last 3 drive samples (torque mean over the period / 10 N m, its ripple
    RMS over the last whole drum revolution / 2 N m), the measured drum speed, the speed
    the drive commands and its set-point (/ 1,000 rpm), the damper level (/ 11), whether a
    redistribution runs, how many were done (/ 3), the fraction of the budget left. Never
    the load, its water or its unbalance. Every entry of every observation, the first
    included, is a real reading of the window it names (Starting State).

    ## Rewards
    The task score ``configs/score/spin-v2.yaml`` (lower is better): the extraction
    shortfall (RMC at the end against cotton's mechanical limit, per 5 points) plus the
    headline score's floor force, slip and strike terms over the whole budget. The reward
    telescopes, ``r_t = S_{t-1} - S_t`` with ``S_0 = 0`` and S_t the score of the episode
    so far (its floor RMS normalised over the whole budget's physics steps): **an
    episode's return equals minus its score**, ``info["episode_summary"]["headline"]``
    (the harness ranks every task by that column). The first step carries the initial
    shortfall of the wet load, the same for every policy.

    ## Starting State
    The machine on its feet, the drum at the plateau at a random angle, the dampers at
    level 0, fresh IMU biases and drive-sensor noise, the load's lumps where it says.
    Before the episode's first observation the drum turns at the plateau for a warm-up
    (``warmup_steps``: 5 control periods, 1.5 s, by default): long enough that every IMU
    sample of the observation's history covers its whole window and every drive sample
    a whole revolution (0.65 s at 93 rpm). The warm-up is the end of the distribution
    phase: nothing of it is scored, the laundry keeps its initial RMC, and the episode's
    ground truth and time budget start after it. A different load rebuilds the world.

    ## Episode End
    **Terminated** when the time budget is spent (``budget_s``, 200 steps of 0.3 s).
    Terminated early by a catastrophe (``info["episode_summary"]["catastrophe"]``): the
    cabinet tilted past ``max_tilt_deg`` (``tipped``), an unstable simulation
    (``unstable``, ``info["unstable"]``), or a limit of the score passed: the feet's
    sliding path past ``limits.slip_mm`` (50 mm: ``walked``; ``max_slip_mm`` may tighten
    it), the floor force RMS so far over the whole budget past ``limits.floor_force_rms_n``
    (``shook``), the bump stop's impulse past ``limits.strike_impulse_ns`` (``knocked``).
    A catastrophe ends the spin with the laundry as wet as it came and adds the score's
    ``catastrophe_charge`` (100), which exceeds by construction the worst score of any
    spin that runs its whole budget (72.7: every term at its limit), so failing early
    never pays. **Truncated** only by an explicit shorter TimeLimit.

    ## Arguments
    Keyword arguments only; one left out takes ``SpinControlConfig``'s default (below).
    ``reset(options={"load": spec})`` fixes the next load.

    - ``preset`` (str; default "realistic"): the machine: "realistic" or "paper"
    - ``load`` (WetLoad, dict or str; default "spin-train"): a wet load, a mapping, or a wet
      load set drawn per reset
    - ``budget_s`` (float; default 60): the spin's time budget (s)
    - ``control_period`` (float; default 0.3): seconds per decision: the IMU and drive
      sample period too
    - ``history`` (int; default 3): readings of each sensor in the observation
    - ``drive`` (DrumDrive or dict; default ``{accel_rpm_s: 30, decel_rpm_s: 60,
      plateau_rpm: 93, tumble_rpm: 45, tumble_s: 4, set_points_rpm: [93, 200, ..., 1400]}``):
      the drum's speed drive
    - ``water`` (ExtractionParams or dict; default washenv.laundry's): the extraction
      model
    - ``redistribution`` (RedistributionParams or dict; default
      washenv.laundry.wet_laundry's): what tumbling does to the lumps
    - ``max_tilt_deg`` (float; default 30): the tilt that ends the spin (tipped)
    - ``max_slip_mm`` (float or None; default None): a tighter walking limit than the
      score's (None: the score's)
    - ``overrides`` (dict; default {}): any plant parameter, nested or dotted keys
    - ``score`` (str or None; default "spin-v2"): the score's file in ``configs/score/``, or
      None for no score (the limits stay spin-v2's)
    - ``step_loop`` (str or None; default $WASHENV_STEP_LOOP or "compiled"): as
      SpinCycle-v0's
    - ``render_mode`` (str or None; default None): "rgb_array"

    ## Version History
    * v1: the verdict made sound. (1) No placeholder readings: v0's first observation
      held 0 in every drive slot and its first step's ripple a part of a revolution,
      which its tuned firmware exploited (it read lumps 20-27 % light); v1 starts after a
      warm-up that fills every slot with a real reading. (2) Walking is bounded: v0 let a
      spin walk 21 m and still score below its charge, so failing early paid where a spin
      walked far; v1 ends a spin past the score's limits (spin-v2), whose charge exceeds
      every whole spin by construction. (3) The drum takes set-points (v0 took
      "faster"/"slower" steps of 30 rpm/s: 40 steps in a row to top speed, which plain
      PPO never explored). (4) The lumps are point masses where they lie, carried as the
      exact wrench of their static and couple unbalance (v0: eight slot links, a
      multibody 1.8x SpinCycle's engine step), and the loads include couples (a heavy
      item at the back, another at the door), which the torque ripple cannot see. v0's
      results are superseded and v0 is no longer registered.
    * v0: initial release (SpinControl-v0, score spin-v1).
    """

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 10}

    def __init__(self, *, preset: str = UNSET, load: WetLoad | Mapping[str, Any] | str = UNSET,
                 budget_s: float = UNSET, control_period: float = UNSET, history: int = UNSET,
                 drive: DrumDrive | Mapping[str, Any] = UNSET,
                 water: ExtractionParams | Mapping[str, Any] = UNSET,
                 redistribution: RedistributionParams | Mapping[str, Any] = UNSET,
                 max_tilt_deg: float = UNSET, max_slip_mm: float | None = UNSET,
                 overrides: Mapping[str, Any] = UNSET, score: str | None = UNSET,
                 step_loop: str | None = UNSET, render_mode: str | None = UNSET,
                 **unknown: Any) -> None:
        # **unknown only to refuse a misspelt name with the closest allowed one; the
        # named ones are exactly the config's fields and the run arguments (a test).
        named = locals()
        kwargs = {**given_arguments({k: named[k] for k in (*CONFIG_FIELDS, *RUN_ARGUMENTS)}),
                  **unknown}
        self.config, run = resolve_config(kwargs, self.metadata["render_modes"])
        cfg = self.config
        self.render_mode = run.render_mode
        self.step_loop = resolve_step_loop(run.step_loop)
        overrides = {**dict(cfg.overrides), "imu.sample_period": cfg.control_period,
                     "drum.max_rpm": max(1600.0, cfg.drive.max_rpm)}
        self.params = MachineParams.from_preset(cfg.preset, overrides)
        # The limits are the score's even without a score: the episode ends the same way.
        limits_score = SpinScore.load(cfg.score or SPIN_SCORE)
        self.score = None if cfg.score is None else limits_score
        self.limits = limits_score.limits
        self._limits_score = limits_score
        self.max_slip_mm = (self.limits.slip_mm if cfg.max_slip_mm is None
                            else cfg.max_slip_mm)
        self._load_source = self._resolve_load(cfg.load)
        self._physics_steps = int(round(cfg.control_period / self.params.sim.dt))
        self._episode_steps = int(round(cfg.budget_s / cfg.control_period))
        self._whole_steps = self.episode_steps * self._physics_steps
        revolution_s = 60.0 / cfg.drive.plateau_rpm
        self.warmup_steps = cfg.history - 1 + math.ceil(revolution_s / cfg.control_period)
        self._drum = DrumCommand(cfg.drive, cfg.control_period)
        self.drum_commands = self._drum.names
        self._action_parts = (ActionPart("damper level", N_LEVELS),
                              ActionPart("drum command", len(self.drum_commands),
                                         ", ".join(self.drum_commands)))
        self.action_space = spaces.MultiDiscrete([N_LEVELS, len(self.drum_commands)])
        self._observation = SpinObservation(cfg.history)
        self.observation_names = self._observation.names
        self.observation_space = self._observation.space
        self.time_limit = None
        self.plant: Plant | None = None
        self.load: WetLoad | None = None
        self.laundry: Laundry | None = None
        self._load_type = WetLoad
        self._rng = np.random.default_rng(0)
        self._j_g = VibrationJG()
        self._step_rpm = (0.0, 0.0)  # the drum speed at this step's start and end
        self._last_obs = np.zeros(self.observation_space.shape, np.float32)
        self._init_core()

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

    # ------------------------------------------------------------------ the core's parts
    def _timing(self) -> tuple[float, float]:
        return self.config.budget_s, self.config.control_period

    def _begin(self, load: WetLoad) -> None:
        cfg = self.config
        laundry = Laundry(load, cfg.water, cfg.redistribution)
        plant_load = laundry.plant_load(load.foot_mu)
        if self.plant is None or load != self.load:
            if self.plant is not None:
                self.plant.close()
            profile = SpinProfile.constant(cfg.drive.plateau_rpm, cfg.budget_s)
            self.plant = Plant(self.params, plant_load, profile, step_loop=self.step_loop,
                               lump_model="forces")
            self.plant.attach_drive_sensor()
            self.load = load
        plant = self.plant
        self.laundry = laundry
        self._rng = np.random.default_rng(self.np_random.integers(2**63))
        plant.reset(np.random.default_rng(self.np_random.integers(2**63)))
        self._drum.reset()
        self._walking = WalkingIndex(plant, plant_load)
        self._warm_up(plant, self._walking)
        self._water0 = laundry.water_kg

    def _act(self, plant: Plant, action: Any) -> None:
        assert self.laundry is not None
        level, command = integer_action(action, self._action_parts)
        plant.command(level)
        self._step_rpm = self._command_drum(plant, self.laundry, command)

    def _conclude(self, plant: Plant, samples: StepSamples) -> StepResult:
        """The water the step extracted; a catastrophe ends the spin, charged; else the
        core's telescoping score."""
        assert self.laundry is not None
        # The step's mean g-level: the mean of omega^2 over its linear ramp from rpm0 to rpm1.
        rpm0, rpm1 = self._step_rpm
        rpm_rms = math.sqrt((rpm0 * rpm0 + rpm0 * rpm1 + rpm1 * rpm1) / 3.0)
        self.laundry.extract(self.config.control_period,
                             g_level(rpm_rms, self.config.water.drum_radius,
                                     self.params.sim.gravity))
        catastrophe = self._catastrophe(plant)
        if catastrophe:
            return self._end(catastrophe)
        return super()._conclude(plant, samples)

    def _unstable(self, exc: PlantUnstable) -> StepResult:
        return self._end(UNSTABLE, detail=str(exc))

    def _observe(self) -> np.ndarray:
        return self._build_observation()

    def _reset_info(self) -> dict[str, Any]:
        return self._info([], reset=True)

    def _score_now(self) -> float:
        assert self.laundry is not None
        return self._score_so_far(self.laundry.rmc)

    def _step_info(self, reward_terms: dict[str, float]) -> dict[str, Any]:
        return self._info([], reward_terms=reward_terms)

    def _episode_summary(self) -> dict[str, Any]:
        return self._summary(catastrophe=None)

    def action_masks(self) -> np.ndarray:
        """Which actions apply now, flat (12 levels, then the drum commands): sb3-contrib's
        MaskablePPO reads it. Every level always; the drum commands of
        ``DrumCommand.allowed``."""
        return np.array([True] * N_LEVELS + list(self._drum.allowed), dtype=bool)

    # ------------------------------------------------------------------ internals
    def _warm_up(self, plant: Plant, walking: WalkingIndex) -> None:
        """The drum at the plateau until every slot of the observation holds a real
        reading (the docstring's Starting State); then the episode's truth starts. A
        simulation that blows up here raises PlantUnstable from ``reset`` (there is no
        real reading to observe): the harness records the episode as unstable."""
        self._observation.reset()
        for _ in range(self.warmup_steps):
            try:
                st = simulate(plant, self._physics_steps, self._observation, walking)
            except PlantUnstable as exc:
                self._episode.running = False
                raise PlantUnstable(f"during the warm-up before the episode: {exc}") from None
            self._reference = (self._reference + st.reference)[-2:]
        plant.restart_truth()

    def _command_drum(self, plant: Plant, laundry: Laundry, command: int) -> tuple[float, float]:
        """The drum command of this step: the laundry tumbles or re-plasters where the
        drive's sequence says, the plant takes the rotating load once, and the drive's
        speed command for the step; returns the drum speed at its start and its end."""
        seg = self._drum.step(command)
        if seg.tumble_started:
            laundry.tumble()
        if seg.replastered:
            laundry.replaster(self._rng)
        plant.set_rotating_masses(*laundry.rotating())
        plant.ramp_drum(seg.rpm_start, seg.rpm_end, self.config.control_period)
        return seg.rpm_start, seg.rpm_end

    def _catastrophe(self, plant: Plant) -> str | None:
        """The catastrophe that ends the spin now, if any (the docstring's Episode End)."""
        truth = plant.truth
        if truth.max_tilt > math.radians(self.config.max_tilt_deg):
            return TIPPED
        # The running totals over the whole budget's steps: never more than at its end.
        past = self._limits_score.past_limits(*truth.score_inputs(self._whole_steps),
                                              slip_mm_limit=self.max_slip_mm)
        return past[0] if past else None

    def _build_observation(self) -> np.ndarray:
        assert self.plant is not None
        d = self._drum
        left = self.episode_steps - self._episode.control_steps
        return self._observation.build(self.plant.drum_rpm(), d.commanded, d.set_point,
                                       self.plant.levels[0], d.mode != RUN,
                                       d.redistributions, left / self.episode_steps)

    def _score_so_far(self, rmc: float) -> float:
        """S_t: the score of the episode so far (0 without a score)."""
        if self.score is None:
            return 0.0
        assert self.plant is not None
        return sum(self.score.terms(rmc, *self.plant.truth.score_inputs(self._whole_steps))
                   .values())

    def _summary(self, catastrophe: str | None) -> dict[str, Any]:
        assert self.plant is not None and self.laundry is not None and self.load is not None
        laundry, drum = self.laundry, self._drum
        summary = self._episode.end(self.plant, None, unstable=catastrophe == UNSTABLE,
                                    charged_steps=0)
        rmc_end = self.load.rmc0 if catastrophe else laundry.rmc
        summary.update({
            "rmc0": self.load.rmc0, "rmc_end": rmc_end,
            "water_removed_kg": self._water0 - laundry.water_kg,
            "top_rpm": drum.top_rpm, "redistributions": float(drum.redistributions),
            "unbalance0_kgm": self.load.unbalance_moment(),
            "unbalance_end_kgm": laundry.unbalance_kgm(),
            "couple0_kgm": self.load.couple_moment(),
            "couple_end_kgm": laundry.couple_kgm(),
            "catastrophe": catastrophe or "",
        })
        if self.score is not None and catastrophe != UNSTABLE:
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
        info["unstable"] = catastrophe == UNSTABLE
        if detail:
            info["unstable_reason"] = detail
        return self._last_obs.copy(), reward, True, False, info

    def _info(self, reasons: list[str], *, reset: bool = False,
              reward_terms: dict[str, float] | None = None) -> dict[str, Any]:
        assert self.plant is not None and self.laundry is not None and self._walking
        plant, drum = self.plant, self._drum
        j, g = self._j_g(self._reference, plant.reference.period)
        out = plant.last_output
        info = step_info(plant, drum.commanded, self.load.name if self.load else None,
                         self._observation.samples[-1], out, j=j, g=g,
                         omega_paper=self._walking.paper(plant.t),
                         omega_measured=self._walking.measured(out))
        info.update({
            "set_point_rpm": drum.set_point,
            "drum_mode": drum.mode, "redistributions": drum.redistributions,
            "action_mask": self.action_masks(),
            "termination": reasons, "reward_terms": reward_terms or {},
            "floor_force_rms_step_n": 0.0 if reset else self._floor.step(plant),
            # What no firmware sensor gives: for privileged baselines (the oracle) and
            # for analysis only; a policy that reads it is not comparable.
            "privileged": {"rmc": self.laundry.rmc, "water_kg": self.laundry.water_kg,
                           "unbalance_kgm": self.laundry.unbalance_kgm(),
                           "couple_kgm": self.laundry.couple_kgm(),
                           "lump_kg": self.laundry.lump_kg()},
        })
        if reset:
            info.pop("omega_walk_paper_rpm", None)
            info.pop("omega_walk_measured_rpm", None)
        return info

