"""The plant: one PyBullet client running the machine through a spin profile.

``Plant`` owns the world, the suspension laws, the step motor, the damper bank, the IMU
and the ground truth. It advances in physics steps of ``sim.dt`` and is driven by level
commands. A world is built once per (parameters, load); ``reset`` restores a saved state
instead of rebuilding, and only re-randomises what the seed controls (the drum's
starting angle and the IMU's biases).
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import pybullet as pb

from washenv.loads import LoadSpec, UnbalanceLump
from washenv.loads.spec import PointLump
from washenv.metrics import REFERENCE_IMU_PERIOD
from washenv.params import MachineParams
from washenv.plant import capi, kernel, stepper
from washenv.plant.damper_drive import RELEASED, DamperDrive
from washenv.plant.interpreted import advance_interpreted
from washenv.plant.kinematics import BodyState, Vec, cross, rot
from washenv.plant.suspension import Suspension
from washenv.plant.truth import GroundTruth, SuspensionOutput, output_from_array
from washenv.plant.world import WorldIds, build_world, rotating_mass_properties
from washenv.sensors import DriveSample, DriveSensor, HostReader, Imu, ImuSample
from washenv.spin_profiles import SpinProfile

#: The inner step loop: "compiled" (numba over Bullet's C API, stepper.py) or "python"
#: (pybullet's Python API, for debugging); the environment variable sets the default.
STEP_LOOPS = ("compiled", "python")
STEP_LOOP_ENV = "WASHENV_STEP_LOOP"
#: "0" keeps the compiled loop on the C API's processed answers (capi.stream_layout):
#: the same numbers, slower; for checking the faster reads against them.
STREAM_ENV = "WASHENV_STATE_STREAM"
SETTLE_SECONDS = 1.5
SETTLE_DAMPING = (2000.0, 100.0)  # N s/m, N m s/rad: about critical for the 3-7 Hz modes


class PlantUnstable(RuntimeError):
    """The integration blew up: a body's state is not finite or moves impossibly fast."""

    @classmethod
    def too_fast(cls, speed2: float, max_body_speed: float, t: float) -> PlantUnstable:
        """A body's squared speed ``speed2`` (NaN: a state not finite) over the limit."""
        return cls(f"body speed {math.sqrt(speed2) if speed2 == speed2 else speed2} m/s "
                   f"exceeds sim.max_body_speed = {max_body_speed} m/s at t = {t:.3f} s")


@dataclass
class PlantState:
    """A snapshot of the plant after a step, for observations and info."""

    t: float
    levels: tuple[int, int]
    drum_rpm: float
    suspension: SuspensionOutput
    truth: GroundTruth
    imu_samples: list[ImuSample] = field(default_factory=list)
    #: The reference chain's new samples (the same objects when both periods agree).
    reference_samples: list[ImuSample] = field(default_factory=list)
    #: The drive sensor's new samples (none without one: SpinCycle).
    drive_samples: list[DriveSample] = field(default_factory=list)


def resolve_step_loop(step_loop: str | None) -> str:
    """``step_loop``, else $WASHENV_STEP_LOOP, else "compiled"; ValueError otherwise."""
    value = step_loop if step_loop is not None else os.environ.get(STEP_LOOP_ENV, "compiled")
    if value not in STEP_LOOPS:
        source = "step_loop" if step_loop is not None else f"${STEP_LOOP_ENV}"
        raise ValueError(f"{source} = {value!r}: must be one of {list(STEP_LOOPS)}")
    return value


class Plant:
    #: The bodies' state after the last step: cabinet then tub, each position, quaternion,
    #: velocity and angular velocity (the compiled loop's start of the next step).
    _raw: tuple[tuple[float, ...], ...]

    def __init__(self, params: MachineParams, load: LoadSpec,
                 profile: SpinProfile, *, gui: bool = False,
                 step_loop: str | None = None, lump_model: str = "links") -> None:
        """``lump_model``: the load's lumps as links of their own ("links") or as the
        wrench of their first moments on the drum ("forces": world.drum_mass_properties,
        kernel.lump_wrench), whose lumps :meth:`set_rotating_masses` moves."""
        self.step_loop = resolve_step_loop(step_loop)
        self.lump_model = lump_model
        self.params = params
        self.load = load
        self._profile: SpinProfile | None = profile
        # A ramp commanded by ramp_drum: (t0, rpm0, t1, rpm1), sent to the compiled loop
        # as numbers; its SpinProfile is built only if something asks for `profile`.
        self._ramp: tuple[float, float, float, float] | None = None
        self.dt = params.sim.dt
        self.foot_mu = load.foot_mu if load.foot_mu is not None else params.cabinet.foot_mu
        self.client = pb.connect(pb.GUI if gui else pb.DIRECT)
        try:
            self.ids: WorldIds = build_world(self.client, params, load, self.foot_mu,
                                             lump_model)
            self.suspended_mass = params.suspended_mass(load.laundry_mass) + load.unbalance_mass
            self.total_mass = self.suspended_mass + params.cabinet.mass
            self.suspension = Suspension(params, self.ids.cab_com, self.ids.tub_com,
                                         self.suspended_mass * params.sim.gravity)
            self.damper_drive = DamperDrive(params.actuator, params.damper, params.sim)
            # One sensor, two hosts: the policy's reads every imu.sample_period, the
            # reference chain every REFERENCE_IMU_PERIOD, which every reported metric
            # (J_v, J_omega, G) is computed from whatever a policy observes. The noise is
            # drawn per reference block, so both see the same FIFO codes and the
            # reference's numbers do not depend on the policy's period.
            n_ref = max(1, round(REFERENCE_IMU_PERIOD / self.dt))
            self.imu = Imu(params.imu, self.dt, np.random.default_rng(0), noise_chunk=n_ref)
            self.reference: HostReader = (self.imu.host if self.imu.block_length == n_ref
                                          else self.imu.reader(n_ref))
            # The loop stops wherever either host completes a sample.
            self._stop_rows = math.gcd(self.imu.block_length, n_ref)
            self._geometry = np.array([*self.ids.imu_local,
                                       *(v for foot in self.ids.feet_local for v in foot),
                                       self.total_mass * params.sim.gravity])
            self._out = kernel.new_output()
            self._bump = kernel.new_bump_state()
            # The physics rows of the next host sample; the compiled loop writes the same
            # arrays (stepper.LoopState).
            rows = self._stop_rows
            self._gyro_buf = np.zeros((rows, 3))
            self._accel_buf = np.zeros((rows, 3))
            self._drive_buf = np.zeros((rows, 2))  # per row: drum motor torque (N m), angle
            # The drive's torque sensor, read at the policy's period (attach_drive_sensor).
            self.drive: DriveSensor | None = None
            self.drive_samples: list[DriveSample] = []
            self._built_profile = profile
            drum = self.ids.drum
            self._built_masses = (drum.mass, drum.inertia, drum.lump_masses)
            self._masses = self._built_masses
            self._built_suspended, self._built_total = self.suspended_mass, self.total_mass
            # The lumps carried as forces: their first moments, the drum's state the
            # wrench needs, and the wrench (kernel.LUMP_*, DRUM_*, WRENCH_*); None as links.
            self._lumps: np.ndarray | None = None
            self._drum = self._wrench = np.zeros(0)
            if lump_model == "forces":
                self._lumps = np.array(drum.moments, dtype=np.float64)
                self._built_moments = tuple(drum.moments)
                self._drum = np.zeros(kernel.N_DRUM)
                self._wrench = np.zeros(kernel.N_WRENCH + 6)
            self._settle()
            self._saved_state = pb.saveState(physicsClientId=self.client)
            self.loop: stepper.CompiledLoop | None = None
            if self.step_loop == "compiled":
                self._init_compiled()
        except Exception:
            self.close()
            raise
        self.reset(np.random.default_rng(0))

    # ------------------------------------------------------------------ lifecycle
    def _settle(self) -> None:
        """Let the feet and the suspension take their static load with the drum at rest."""
        kw = {"physicsClientId": self.client}
        ids = self.ids
        pb.setJointMotorControl2(ids.tub, ids.drum_joint, pb.VELOCITY_CONTROL, targetVelocity=0.0,
                                 force=self.params.drum.motor_torque_limit, **kw)
        # Dampers released and a temporary, near-critical viscous link between tub and
        # cabinet: the tub then converges to its elastic equilibrium (with friction it would
        # stick wherever it happened to stop, and without damping it would still ring).
        c_lin, c_rot = SETTLE_DAMPING
        out = self._out
        k = kernel
        for _ in range(int(round(SETTLE_SECONDS / self.dt))):
            cab, tub = self.body_states()
            self.suspension.compute_into(out, cab, tub, *RELEASED, self._bump)
            # Plain floats: numpy costs more than the arithmetic on 3-vectors.
            (px, py, pz), (cx, cy, cz) = tub.pos, cab.pos
            r: Vec = (px - cx, py - cy, pz - cz)
            vc = cross(cab.omega, r)
            f: Vec = (-c_lin * (tub.vel[0] - cab.vel[0] - vc[0]),
                      -c_lin * (tub.vel[1] - cab.vel[1] - vc[1]),
                      -c_lin * (tub.vel[2] - cab.vel[2] - vc[2]))
            arm = cross(r, f)
            for i in range(3):
                tq = -c_rot * (tub.omega[i] - cab.omega[i])
                out[k.TUB_FORCE + i] += f[i]
                out[k.TUB_TORQUE + i] += tq
                out[k.CAB_FORCE + i] -= f[i]
                out[k.CAB_TORQUE + i] -= tq + arm[i]
            self._apply(cab.pos, tub.pos, out)
            pb.stepSimulation(**kw)
        # Start the episode from rest: velocities zeroed, the poses the settle reached.
        for body in (ids.cabinet, ids.tub):
            pb.resetBaseVelocity(body, (0, 0, 0), (0, 0, 0), **kw)
        pb.resetJointState(ids.tub, ids.drum_joint, 0.0, 0.0, **kw)

    def reset(self, rng: np.random.Generator, initial_level: int = 0) -> PlantState:
        kw = {"physicsClientId": self.client}
        pb.restoreState(self._saved_state, **kw)
        # restoreState restores positions and velocities only: the episode's own changes
        # to the drum's command and its rotating load are undone here.
        if self._profile is not self._built_profile:
            self.set_profile(self._built_profile)
        if self._lumps is not None and (self._masses != self._built_masses
                                        or tuple(self._lumps) != self._built_moments):
            self._set_drum_link(self._built_masses[0], self._built_masses[1])
            self._lumps[:] = self._built_moments
        ids = self.ids
        self.drum_angle0 = float(rng.uniform(0.0, 2 * math.pi))
        omega0 = self.profile.rad_s_at(0.0)
        pb.resetJointState(ids.tub, ids.drum_joint, self.drum_angle0, omega0, **kw)
        self.t = 0.0
        self.step_count = 0
        self.levels = self.damper_drive.reset(initial_level)
        cab, tub = self.reload_bodies()
        self.truth = GroundTruth(cab)
        self.truth.acc[kernel.IMU_PREV_VEL:kernel.IMU_PREV_VEL + 3] = \
            self._imu_point_velocity(cab)
        if self._lumps is not None:  # at rest: no angular acceleration, no tub acceleration
            d = self._drum
            d[kernel.DRUM_ANGLE] = self.drum_angle0
            d[kernel.DRUM_RATE] = d[kernel.DRUM_PREV_RATE] = omega0
            d[kernel.TUB_PREV_VEL:kernel.TUB_PREV_VEL + 3] = tub.vel
            d[kernel.TUB_PREV_OMEGA:kernel.TUB_PREV_OMEGA + 3] = tub.omega
        if self.drive is not None:
            # A child stream: the episode's own draws (drum angle, IMU) stay as they were.
            self.drive.reset(rng.spawn(1)[0])
            self.drive_samples = []
        first = self.imu.reset(rng)
        for buf in (self._gyro_buf, self._accel_buf, self._drive_buf):
            buf.fill(0.0)
        if self.loop is not None:
            self.loop.set_truth(self.truth.acc)
            self.loop.forget_motor()
        self._motor_target = math.nan  # the interpreted loop's
        self._buf_i = 0
        self.imu_samples: list[ImuSample] = [first]
        self.reference_samples: list[ImuSample] = [first]
        self._bump[:] = 0.0
        self.suspension.compute_into(self._out, cab, tub, *self.damper_drive.applied(self.levels),
                                     self._bump)
        return self.snapshot([first], [first])

    def restart_truth(self) -> None:
        """Start the ground truth afresh from the state now (an episode that begins after
        a warm-up): every accumulator from zero, the cabinet's start where it stands; the
        IMU's differencing goes on from the last step."""
        cab, _ = self.body_states()
        previous = self.truth.acc
        self.truth = GroundTruth(cab)
        imu = slice(kernel.IMU_PREV_VEL, kernel.IMU_PREV_VEL + 3)
        self.truth.acc[imu] = previous[imu]
        if self.loop is not None:
            self.loop.set_truth(self.truth.acc)

    def close(self) -> None:
        if getattr(self, "client", None) is not None:
            try:
                pb.disconnect(physicsClientId=self.client)
            except Exception:  # noqa: BLE001  pb.error, or pb half torn down at exit
                pass
        self.client = None

    def __del__(self) -> None:
        self.close()

    # ------------------------------------------------------------------ stepping
    def command(self, left: int, right: int | None = None) -> None:
        self.damper_drive.command(self.t, left, right)

    def advance(self, duration: float) -> PlantState:
        """Run ``duration`` seconds of physics (rounded to whole steps)."""
        n = max(1, int(round(duration / self.dt)))
        if self.client is None:  # the compiled loop would use a freed C handle
            raise RuntimeError("advance() on a closed plant")
        drive0 = len(self.drive_samples)
        samples: list[ImuSample] = []
        reference: list[ImuSample] = []
        if self.step_loop == "compiled":
            self._advance_compiled(n, samples, reference)
        else:
            speed2 = advance_interpreted(self, n, samples, reference)
            if speed2 is not None:
                raise PlantUnstable.too_fast(speed2, self.params.sim.max_body_speed, self.t)
        self.imu_samples.extend(samples)
        self.reference_samples.extend(reference)
        return self.snapshot(samples, reference, self.drive_samples[drive0:])

    def _init_compiled(self) -> None:
        # CompiledLoop.open keeps any client but a DIRECT one (the GUI) on processed reads.
        stream = os.environ.get(STREAM_ENV, "1") != "0"
        sim = self.params.sim
        settings = np.zeros(stepper.N_SETTINGS)
        settings[stepper.SET_DT] = self.dt
        settings[stepper.SET_GRAVITY] = sim.gravity
        settings[stepper.SET_MAX_SPEED2] = sim.max_body_speed ** 2
        settings[stepper.SET_TORQUE] = self.params.drum.motor_torque_limit
        settings[stepper.SET_LOCKED] = float(sim.suspension_locked)
        settings[stepper.SET_CABINET_FIXED] = float(sim.cabinet_fixed)
        try:
            self.loop = stepper.CompiledLoop.open(
                self.client, self.ids, self.profile, settings=settings,
                constants=self.suspension.constants, geometry=self._geometry, out=self._out,
                bump=self._bump, gyro=self._gyro_buf, accel=self._accel_buf,
                drive=self._drive_buf, lumps=self._lumps,
                drum=None if self._lumps is None else self._drum, stream=stream)
        except capi.CApiUnavailable as exc:
            warnings.warn(f"the compiled step loop is unavailable ({exc}); using the "
                          "interpreted one", RuntimeWarning, stacklevel=3)
            self.step_loop = "python"

    def _advance_compiled(self, n: int, new_samples: list[ImuSample],
                          new_reference: list[ImuSample]) -> None:
        sim = self.params.sim
        f_left, f_right, levels = self.damper_drive.schedule(self.t, n, self.dt)
        assert self.loop is not None
        state = self.loop.state
        raw = state.raw
        raw[:] = [v for part in self._raw for v in part]
        gyro, accel = self._gyro_buf, self._accel_buf
        t, row, done = self.t, self._buf_i, 0
        while done < n:
            k, code, t, row, speed2 = stepper.run_steps(state, n - done, t, row,
                                                        f_left[done:], f_right[done:])
            done += k
            self.levels = levels[min(done, len(levels)) - 1]
            if code == stepper.UNSTABLE:
                self.t = t
                raise PlantUnstable.too_fast(speed2, sim.max_body_speed, t)
            if code == stepper.API_ERROR:
                self.t = t
                raise PlantUnstable(f"Bullet's C API returned an unexpected status at t = "
                                    f"{t:.3f} s (state or contact query failed)")
            if code == stepper.IMU_SAMPLE:
                self._read_imu(gyro, accel, new_samples, new_reference)
                row = 0
        self.t = t
        self.step_count += n
        v = raw.tolist()
        self._raw = ((v[0], v[1], v[2]), (v[3], v[4], v[5], v[6]), (v[7], v[8], v[9]),
                     (v[10], v[11], v[12]), (v[13], v[14], v[15]), (v[16], v[17], v[18], v[19]),
                     (v[20], v[21], v[22]), (v[23], v[24], v[25]))
        self._buf_i = row

    def _read_imu(self, gyro: np.ndarray, accel: np.ndarray, samples: list[ImuSample],
                  reference: list[ImuSample]) -> None:
        """A full buffer of physics rows: the sensor's codes to both hosts."""
        if self.drive is not None and (drv := self.drive.push(self._drive_buf)) is not None:
            self.drive_samples.append(drv)
        imu = self.imu
        codes = imu.codes(gyro, accel)
        smp = imu.host.push(codes)
        if smp is not None:
            samples.append(smp)
        ref = smp if self.reference is imu.host else self.reference.push(codes)
        if ref is not None:
            reference.append(ref)

    @property
    def last_output(self) -> SuspensionOutput:
        """The suspension forces and element states the last physics step was taken with."""
        return output_from_array(self._out)

    def snapshot(self, samples: list[ImuSample], reference: list[ImuSample] | None = None,
                 drive: list[DriveSample] | None = None) -> PlantState:
        return PlantState(self.t, self.levels, self.drum_rpm(), self.last_output, self.truth,
                          samples, samples if reference is None else reference,
                          [] if drive is None else drive)

    @property
    def steps_to_next_imu_sample(self) -> int:
        """Physics steps until the next host sample of either chain completes."""
        return self._stop_rows - self._buf_i

    @property
    def state_reads(self) -> str:
        """"stream" or "processed" (stepper.CompiledLoop.state_reads), or "python"."""
        return self.loop.state_reads if self.loop is not None else "python"

    def drum_rpm(self) -> float:
        w = pb.getJointState(self.ids.tub, self.ids.drum_joint, physicsClientId=self.client)[1]
        return w * 30.0 / math.pi

    def body_states(self) -> tuple[BodyState, BodyState]:
        """The cabinet's and the tub's base states, read from PyBullet now."""
        kw = {"physicsClientId": self.client}
        ids = self.ids
        cp, cq = pb.getBasePositionAndOrientation(ids.cabinet, **kw)
        cv, cw = pb.getBaseVelocity(ids.cabinet, **kw)
        tp, tq = pb.getBasePositionAndOrientation(ids.tub, **kw)
        tv, tw = pb.getBaseVelocity(ids.tub, **kw)
        return BodyState(cp, cq, cv, cw), BodyState(tp, tq, tv, tw)

    def reload_bodies(self) -> tuple[BodyState, BodyState]:
        """Take the bodies' state from PyBullet again (after ``reset`` or an outside
        change, e.g. plant.analysis.displace_tub), and return it as body_states does."""
        cab, tub = self.body_states()
        self._raw = (cab.pos, cab.quat, cab.vel, cab.omega, tub.pos, tub.quat, tub.vel,
                     tub.omega)
        return cab, tub

    # ------------------------------------------------------------------ internals
    def _apply(self, cab_pos: Vec, tub_pos: Vec, out: np.ndarray) -> None:
        """Apply the wrenches of a kernel output (world frame, at each body's COM)."""
        sim = self.params.sim
        # Not a damper switch (the bank's limits are zero then too): a welded tub hands
        # every load to its constraint, so no suspension wrench is applied at all, as in
        # stepper.run_steps.
        if sim.suspension_locked:
            return
        client, world = self.client, pb.WORLD_FRAME
        f = out[:kernel.CAB_TORQUE + 3].tolist()
        pb.applyExternalForce(self.ids.tub, -1, f[0:3], tub_pos, world, physicsClientId=client)
        pb.applyExternalTorque(self.ids.tub, -1, f[3:6], world, physicsClientId=client)
        if not sim.cabinet_fixed:
            pb.applyExternalForce(self.ids.cabinet, -1, f[6:9], cab_pos, world,
                                  physicsClientId=client)
            pb.applyExternalTorque(self.ids.cabinet, -1, f[9:12], world, physicsClientId=client)

    def _apply_lumps(self, cab_pos: Vec, tub_pos: Vec, out: np.ndarray,
                     wrench: np.ndarray) -> None:
        """The interpreted loop's :meth:`_apply` with the lumps carried as forces:
        stepper.run_steps' commands, in its order, on the same doubles."""
        sim, client, world = self.params.sim, self.client, pb.WORLD_FRAME
        k = kernel.N_WRENCH
        for i in range(6):
            wrench[k + i] = wrench[i] if sim.suspension_locked else out[i] + wrench[i]
        w = wrench.tolist()
        pb.applyExternalForce(self.ids.tub, -1, w[k:k + 3], tub_pos, world,
                              physicsClientId=client)
        pb.applyExternalTorque(self.ids.tub, -1, w[k + 3:k + 6], world, physicsClientId=client)
        a = kernel.WRENCH_AXIAL
        pb.applyExternalTorque(self.ids.tub, self.ids.drum_joint, w[a:a + 3], world,
                               physicsClientId=client)
        if not sim.suspension_locked and not sim.cabinet_fixed:
            f = out[kernel.CAB_FORCE:kernel.CAB_TORQUE + 3].tolist()
            pb.applyExternalForce(self.ids.cabinet, -1, f[0:3], cab_pos, world,
                                  physicsClientId=client)
            pb.applyExternalTorque(self.ids.cabinet, -1, f[3:6], world, physicsClientId=client)

    def _imu_point_velocity(self, cab: BodyState) -> Vec:
        r = rot(cab.mat, self.ids.imu_local)
        w = cross(cab.omega, r)
        return (cab.vel[0] + w[0], cab.vel[1] + w[1], cab.vel[2] + w[2])

    def attach_drive_sensor(self) -> DriveSensor:
        """Read the drive's torque (sensors.drive) at the policy's period from the next
        reset on; SpinCycle does without it, and its episodes are the same either way."""
        if self.drive is None:
            self.drive = DriveSensor(self.params.drive_sensor,
                                     self.params.drum.motor_torque_limit, self.dt,
                                     self.imu.block_length)
        return self.drive

    # ------------------------------------------------------------------ episode changes
    @property
    def profile(self) -> SpinProfile:
        """The drum's speed command: the plant's own profile, or the last ramp_drum's."""
        if self._profile is None:
            assert self._ramp is not None
            self._profile = SpinProfile.segment(*self._ramp)
        return self._profile

    def set_profile(self, profile: SpinProfile) -> None:
        """The drum's speed command from now on (``reset`` restores the plant's own)."""
        self._profile, self._ramp = profile, None
        if self.loop is not None:
            self.loop.set_profile(profile)

    def ramp_drum(self, rpm_start: float, rpm_end: float, duration: float) -> None:
        """The drum's speed command from now on: a linear ramp from ``rpm_start`` now to
        ``rpm_end`` in ``duration`` seconds, held after (a speed drive's set-point ramp,
        one control step of it: SpinControl's, every step, so no profile object is built
        for it unless ``profile`` is read)."""
        t0, t1 = self.t, self.t + duration
        self._profile, self._ramp = None, (t0, rpm_start, t1, rpm_end)
        if self.loop is not None:
            self.loop.set_ramp(t0, rpm_start, t1, rpm_end)

    def set_rotating_masses(self, laundry_kg: float,
                            lumps: Sequence[UnbalanceLump | PointLump]) -> None:
        """The rotating load now (``lump_model="forces"``): the laundry spread on the drum
        wall and the lumps where they lie (none while it tumbles). One call a step: the
        drum link's mass and inertia, and the lumps' first moments for their wrench; the
        static weight follows. ``reset`` restores the load the plant was built with."""
        if self._lumps is None:
            raise RuntimeError("set_rotating_masses: the plant carries its lumps as links "
                               "(lump_model='links'), which a plant keeps as it was built")
        drum = rotating_mass_properties(self.params, laundry_kg, lumps, "forces")
        self._set_drum_link(drum.mass, drum.inertia)
        self._lumps[:] = drum.moments

    def _set_drum_link(self, mass: float, inertia: tuple[float, float, float]) -> None:
        kw = {"physicsClientId": self.client}
        if not mass > 0 or not all(i > 0 for i in inertia):
            raise ValueError(f"set_rotating_masses: drum mass {mass} and inertia {inertia} "
                             "must be positive")
        pb.changeDynamics(self.ids.tub, 0, mass=float(mass), **kw)
        pb.changeDynamics(self.ids.tub, 0, localInertiaDiagonal=tuple(inertia), **kw)
        ix, iy, iz = (float(v) for v in inertia)
        self._masses = (float(mass), (ix, iy, iz), ())
        # From the built masses, not a running sum: the same drum mass gives the same
        # weight to the last bit, however the episode got there (a reset restores both).
        change = float(mass) - self._built_masses[0]
        self.suspended_mass = self._built_suspended + change
        self.total_mass = self._built_total + change
        self._geometry[kernel.STATIC_WEIGHT] = self.total_mass * self.params.sim.gravity
