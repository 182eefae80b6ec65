"""The env core's loop: what every washenv env does with its plant and its episode, and
the physics of one control step.

:class:`PlantEnv` owns ``reset`` and the skeleton of ``step``, as Gymnasium's
``MujocoEnv`` owns ``do_simulation``; a task supplies its parts:

- ``_begin(load)``: (re)build and reset the plant for the drawn load, and the task's own
  parts (``reset`` then starts the episode, the score, the floor meter, the observation);
- ``_act(plant, action)``: check the action (:func:`integer_action`, part by part) and
  command the plant;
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

One control step of physics: the plant advanced IMU sample by IMU sample, the policy's
samples handed to its observation, and what each sample of the reference chain (the
0.3 s host period every reported metric is computed from, whatever the policy reads)
adds to the reward and the episode.

The walking index (eq. 15-19) of one plant and load: the paper's, from the forces
the damper levels command and Table 2's geometry, and the measured one, from the
simulated suspension's forces and the simulated machine's geometry.

One episode's bookkeeping: whether it runs, its control steps, every IMU sample's
signals and walking indices, and its summary. Each task adds its own reward and ends
(SpinCycle: ``washenv.envs.spin_cycle.cycle_reward``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple, Protocol

import gymnasium as gym
import numpy as np

from washenv import metrics
from washenv.envs.core.env_arguments import draw_load
from washenv.envs.core.render import rgb_frame
from washenv.envs.core.signals import SUMMARY_KEY, StepFloorForce
from washenv.envs.core.time_limit import EpisodeLengthAware, check_time_limit
from washenv.loads import LoadSpec
from washenv.plant import Plant, PlantUnstable
from washenv.plant.truth import SuspensionOutput
from washenv.sensors import DriveSample, ImuSample


class SampleWindow(Protocol):
    """Where the sensors' new samples go (an env's observation): the IMU's of the policy's
    period, and the drive sensor's where the plant has one."""

    def push(self, sample: ImuSample) -> None: ...

    def push_drive(self, sample: DriveSample) -> None: ...


class StepSamples(NamedTuple):
    """Per reference-chain IMU sample of one control step: both walking indices (rpm),
    theta (deg) and alpha (deg/s^2); and the reference samples themselves."""

    omega_paper: list[float]
    omega_measured: list[float]
    theta: list[np.ndarray]
    alpha: list[np.ndarray]
    reference: list[ImuSample]


def simulate(plant: Plant, physics_steps: int, observation: SampleWindow,
             walking: WalkingIndex) -> StepSamples:
    """Run ``physics_steps`` steps, stopping at each IMU sample to hand the sensors' new
    samples to the observation's window and to record the reference chain's; PlantUnstable
    propagates (the window keeps what came before)."""
    omegas_p: list[float] = []
    omegas_m: list[float] = []
    thetas: list[np.ndarray] = []
    alphas: list[np.ndarray] = []
    reference: list[ImuSample] = []
    done_steps = 0
    while done_steps < physics_steps:
        chunk = min(plant.steps_to_next_imu_sample, physics_steps - done_steps)
        st = plant.advance(chunk * plant.dt)
        done_steps += chunk
        for smp in st.imu_samples:
            observation.push(smp)
        for drv in st.drive_samples:
            observation.push_drive(drv)
        for smp in st.reference_samples:
            reference.append(smp)
            thetas.append(np.asarray(smp.theta_deg))
            alphas.append(np.asarray(smp.alpha_dps2))
            omegas_p.append(walking.paper(smp.t))
            omegas_m.append(walking.measured(st.suspension))
    return StepSamples(omegas_p, omegas_m, thetas, alphas, reference)


def walk_geometry(plant: Plant, load: LoadSpec) -> metrics.WalkGeometry:
    """Eq. 19's inputs for the simulated machine with ``load``."""
    p = plant.params
    lumps = load.lumps
    m_u = sum(lp.mass for lp in lumps)
    x_lump = sum(lp.mass * lp.axial * p.drum.length / 2 for lp in lumps) / m_u
    r_lump = sum(lp.mass * lp.radius for lp in lumps) / m_u
    back = p.cabinet.foot_half_spacing_x  # depths are measured from the back feet
    return metrics.WalkGeometry(
        machine_mass=plant.total_mass, x1=back + 0.0, x2=back + p.tub.center_x + x_lump,
        friction_n=plant.foot_mu, unbalance_mass=m_u, unbalance_radius=r_lump)


class WalkingIndex:
    """Both walking indices (rpm) of ``plant`` running ``load``; built at each reset."""

    def __init__(self, plant: Plant, load: LoadSpec) -> None:
        self._plant = plant
        self._geometry = walk_geometry(plant, load)

    def paper(self, t: float) -> float:
        """Eq. 19 at time ``t`` with the forces the current levels command."""
        plant = self._plant
        f_left, f_right = plant.damper_drive.commanded(plant.levels)
        return metrics.omega_walk_paper(t, f_left, f_right, plant.params.paper_index,
                                        plant.params.sim.gravity)

    def measured(self, out: SuspensionOutput) -> float:
        """Eq. 15-16 with the simulated elements: each damper's actual force magnitude and
        each spring's change of tension from its preload, at their actual angles."""
        plant = self._plant
        a = b = 0.0
        for f, ang in zip(out.damper_force, out.damper_angle, strict=True):
            a -= abs(f) * math.sin(ang)
            b -= abs(f) * math.cos(ang)
        t0 = plant.suspension.design_spring_tension
        for f, ang in zip(out.spring_tension, out.spring_angle, strict=True):
            a -= (f - t0) * math.sin(abs(ang))
            b -= (f - t0) * math.cos(abs(ang))
        return metrics.omega_walk_measured(a, b, self._geometry, plant.params.sim.gravity)


#: The catastrophe that always ends an episode: the cabinet tipped past ``max_tilt_deg``.
TIPPED = "tipped"


class EpisodeScore(Protocol):
    """A task's score of a finished episode's summary (lower is better)."""

    def score(self, summary: Mapping[str, Any]) -> float: ...


class Episode:
    """The running episode's record (``running`` is False before the first reset and
    after an end)."""

    def __init__(self) -> None:
        self.running = False
        self.control_steps = 0
        self._omega_paper: list[float] = []
        self._omega_measured: list[float] = []
        self._theta: list[np.ndarray] = []
        self._alpha: list[np.ndarray] = []

    def start(self) -> None:
        self._omega_paper = []
        self._omega_measured = []
        self._theta = []
        self._alpha = []
        self.control_steps = 0
        self.running = True

    def add(self, samples: StepSamples) -> None:
        """A control step done: its samples join the episode's."""
        self._omega_paper += samples.omega_paper
        self._omega_measured += samples.omega_measured
        self._theta += samples.theta
        self._alpha += samples.alpha
        self.control_steps += 1

    def end(self, plant: Plant, score: EpisodeScore | None, *, unstable: bool,
            charged_steps: int) -> dict[str, Any]:
        """End the episode; its summary: J_omega (paper and measured), J_v per signal
        and the number of samples (unless unstable), the ground truth, the headline
        score (unless unstable or none), the control steps charged."""
        self.running = False
        summary: dict[str, Any] = {"unstable": unstable, "duration_s": plant.t}
        if self._theta and not unstable:
            jv = metrics.j_v_per_signal(np.array(self._theta), np.array(self._alpha))
            summary.update({f"J_v_{k}": v for k, v in jv.items()})
            summary["J_omega_paper_rpm"] = metrics.j_omega(self._omega_paper)
            summary["J_omega_measured_rpm"] = metrics.j_omega(self._omega_measured)
            summary["n_samples"] = len(self._theta)
        summary.update(plant.truth.summary())
        if score is not None and not unstable:
            summary["headline"] = score.score(summary)
        summary["charged_steps"] = charged_steps
        return summary


class ActionPart(NamedTuple):
    """One integer of an action: what it sets, how many choices it has, and their names
    (for the error), e.g. ("damper level", 12) or ("drum command", 16, "hold, ...")."""

    name: str
    size: int
    choices: str = ""


def integer_action(action: Any, parts: Sequence[ActionPart], *,
                   scalar: bool = False) -> tuple[int, ...]:
    """The integers of ``action``, one per part, each in its range; ValueError naming
    what is allowed otherwise. ``scalar``: one part, given as one integer (a Discrete
    space's action)."""
    arr = np.asarray(action)
    shapes = ((), (1,)) if scalar else ((len(parts),),)
    if isinstance(action, bool) or arr.shape not in shapes or \
            not np.issubdtype(arr.dtype, np.integer):
        count = "one integer" if scalar else f"{len(parts)} integers"
        allowed = ", ".join(f"{p.name} in [0, {p.size - 1}]" + (f": {p.choices}" if p.choices
                                                               else "") for p in parts)
        raise ValueError(f"action = {action!r}: must be {count} ({allowed}; got dtype "
                         f"{arr.dtype}, shape {arr.shape})")
    values = tuple(int(v) for v in arr.reshape(-1))
    for value, part in zip(values, parts, strict=True):
        if not 0 <= value < part.size:
            raise ValueError(f"action = {action!r}: the {part.name} must be in "
                             f"[0, {part.size - 1}]"
                             + (f" ({part.choices})" if part.choices else ""))
    return values


StepResult = tuple[np.ndarray, float, bool, bool, dict[str, Any]]


class PlantEnv(gym.Env, EpisodeLengthAware):
    """A Gymnasium env around one :class:`~washenv.plant.Plant` (``self.plant``, None
    before the first reset and after ``close``) and an episode (``self._episode``).

    A task's ``__init__`` sets ``_load_source`` and ``_load_type`` (where loads come
    from, and their class), ``_physics_steps`` (per control step), ``_episode_steps``
    (or overrides ``episode_steps``),
    ``_observation`` (where the sensors' samples go) and ``_last_obs``, and calls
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
