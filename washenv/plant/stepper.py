"""The whole physics step, compiled: force laws, bump stop, motor, step, states, contacts,
ground truth and the IMU buffer, in one numba loop over Bullet's C API (capi.py).

:func:`run_steps` does for each physics step exactly what ``interpreted.advance_interpreted``
does through pybullet's Python API: the same commands, in the same order, on the same
doubles, so both paths give the same trajectory (a test compares them bit for bit).
It returns to Python only when an IMU host sample is complete (the sensor model is
numpy), when the requested steps are done, or when the state blows up.

Where :func:`capi.stream_layout` verified the client's layout (the default; ``state_reads
== "stream"``), commands are only submitted (``b3SubmitClientCommand``: the direct client
answers before it returns) and a state is read where the server wrote it. pybullet's
``b3SubmitClientCommandAndWaitStatus`` would add a wait loop with three clock reads per
command and, for a state, a copy of the whole 28 KB state record: 3.3 us of C API a
physics step instead of 1.4 us (per-call timings in the README's performance section;
the bench's ``stream_speedup`` compares whole env runs).

The body state lives in one float64 array ``raw``: cabinet position (3), quaternion
(4), velocity (3), angular velocity (3), then the same for the tub (RAW_* below).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numba import carray, njit

from washenv.plant import capi
from washenv.plant.capi import call_i32, call_i64, call_void, double_pointer
from washenv.plant.kernel import (
    DRUM_ANGLE,
    DRUM_PREV_RATE,
    DRUM_RATE,
    N_WRENCH,
    TUB_PREV_OMEGA,
    TUB_PREV_VEL,
    WRENCH_AXIAL,
    lump_wrench,
    post_step_kernel,
    suspension_kernel,
)
from washenv.spin_profiles import segment_points

if TYPE_CHECKING:
    from washenv.plant.world import WorldIds
    from washenv.spin_profiles import SpinProfile

RAW_CAB = 0
RAW_TUB = 13
N_RAW = 26
# Return codes of run_steps.
DONE, IMU_SAMPLE, UNSTABLE, API_ERROR = range(4)
N_SCRATCH = 32
# link array (capi.stream_layout): status record, stream buffer (0: processed path),
# byte offset of the velocities from the positions in a state record
LINK_STATUS, LINK_STREAM, LINK_QDOT = range(3)
CLOCK_MONOTONIC = 1  # Linux

_FORCE = capi.FN_FORCE_INIT
_STATE_DONE = capi.CMD_ACTUAL_STATE_UPDATE_COMPLETED
_CONTACT_DONE = capi.CMD_CONTACT_POINT_INFORMATION_COMPLETED


@njit(cache=True)
def _rad_s_at(times, rpms, t):  # pragma: no cover - compiled
    # SpinProfile.rad_s_at, operation for operation.
    if t <= 0.0:
        rpm = rpms[0]
    else:
        i = np.searchsorted(times, t, side="right")
        if i >= times.size:
            rpm = rpms[-1]
        else:
            t0, r0, t1, r1 = times[i - 1], rpms[i - 1], times[i], rpms[i]
            rpm = r0 + (r1 - r0) * (t - t0) / (t1 - t0)
    return rpm * math.pi / 30.0


@njit(cache=True)
def _submit(fn, h, cmd, link):  # pragma: no cover - compiled
    """Submit a command; its status handle (0: none). With a stream layout (link[1] != 0,
    capi.stream_layout) the command is only submitted: the direct client answers it
    before returning, and its status stays unprocessed in the status record link[0], so
    a state's answer is still in the stream buffer (no copy into the client's cache,
    no wait loop and its clock reads)."""
    if link[LINK_STREAM] != 0:
        if call_i32(fn[capi.FN_SUBMIT_ONLY], (h, cmd)) != 1:
            return np.int64(0)
        return link[LINK_STATUS]
    return call_i64(fn[capi.FN_SUBMIT], (h, cmd))


@njit(cache=True)
def _apply(fn, h, body, force_at, position_at, torque_at, scratch, link):  # pragma: no cover
    """Force at a point and a torque on a body's base, world frame: two commands, as
    pybullet's applyExternalForce and applyExternalTorque send them. (One command with
    both entries would save a submit, but b3ApplyExternalForce stores entry i's vector
    at [i + k] where the server reads [3 i + k], so only single-entry commands work.)"""
    base = scratch.ctypes.data
    for i in range(3):
        scratch[i] = force_at[i]
        scratch[3 + i] = position_at[i]
        scratch[6 + i] = torque_at[i]
    b = np.int32(body)
    cmd = call_i64(fn[_FORCE], (h,))
    call_void(fn[capi.FN_APPLY_FORCE], (cmd, b, np.int32(-1), base, base + 24,
                                        np.int32(capi.EF_WORLD_FRAME)))
    _submit(fn, h, cmd, link)
    cmd = call_i64(fn[_FORCE], (h,))
    call_void(fn[capi.FN_APPLY_TORQUE], (cmd, b, np.int32(-1), base + 48,
                                         np.int32(capi.EF_WORLD_FRAME)))
    _submit(fn, h, cmd, link)


@njit(cache=True)
def _apply_torque(fn, h, body, link_index, torque_at, scratch, link):  # pragma: no cover
    """A torque on one of a body's links, world frame (pybullet's applyExternalTorque)."""
    base = scratch.ctypes.data
    for i in range(3):
        scratch[i] = torque_at[i]
    cmd = call_i64(fn[_FORCE], (h,))
    call_void(fn[capi.FN_APPLY_TORQUE], (cmd, np.int32(body), np.int32(link_index), base,
                                         np.int32(capi.EF_WORLD_FRAME)))
    _submit(fn, h, cmd, link)


@njit(cache=True)
def _read_body(fn, h, body, raw, at, pointers, link):  # pragma: no cover - compiled
    status = _submit(fn, h, call_i64(fn[capi.FN_STATE_INIT], (h, np.int32(body))), link)
    if status == 0 or call_i32(fn[capi.FN_STATUS_TYPE], (status,)) != _STATE_DONE:
        return False
    if link[LINK_STREAM] != 0:
        q = carray(double_pointer(link[LINK_STREAM]), 7)
        qd = carray(double_pointer(link[LINK_STREAM] + link[LINK_QDOT]), 6)
    else:
        p = pointers.ctypes.data
        call_i32(fn[capi.FN_GET_STATE], (status, np.int64(0), np.int64(0), np.int64(0),
                                         np.int64(0), p, p + 8, np.int64(0)))
        q = carray(double_pointer(pointers[0]), 7)
        qd = carray(double_pointer(pointers[1]), 6)
    for i in range(7):
        raw[at + i] = q[i]
    for i in range(6):
        raw[at + 7 + i] = qd[i]
    return True


@njit(cache=True)
def _read_drive(link, pointers, drive, row, drum, drum_u):  # pragma: no cover - compiled
    """Right after the tub's state read: the drum joint's angle (q[7], after the base's
    pose) and the torque its velocity motor applied in the step, into ``drive[row]``.
    The motor torques follow q, qdot and the joint reaction forces in Bullet's state
    record (SendActualStateSharedMemoryStorage: 1 + 1 + 6 arrays of MAX_DEGREE_OF_FREEDOM
    doubles), so they sit 8 x (qdot's offset from q) bytes past q. With ``drum`` (the
    lump forces' drum state, kernel.DRUM_*; empty: off) the angle and the joint's rate
    (qdot[drum_u]) go there too."""
    if link[LINK_STREAM] != 0:
        q_addr, qd_offset = link[LINK_STREAM], link[LINK_QDOT]
    else:
        q_addr, qd_offset = pointers[0], pointers[1] - pointers[0]
    drive[row, 0] = carray(double_pointer(q_addr + 8 * qd_offset), 1)[0]
    drive[row, 1] = carray(double_pointer(q_addr), 8)[7]
    if drum.size:
        drum[DRUM_ANGLE] = drive[row, 1]
        drum[DRUM_RATE] = carray(double_pointer(q_addr + qd_offset), drum_u + 1)[drum_u]


@njit(cache=True)
def _floor_contact(fn, h, cab, floor, raw, pointers, contact, link):  # pragma: no cover
    """contact.floor_contact from the C API's contact points: each foot's normal force,
    then the floor's total reaction on the cabinet (world frame)."""
    cmd = call_i64(fn[capi.FN_CONTACT_INIT], (h,))
    call_void(fn[capi.FN_FILTER_A], (cmd, np.int32(cab)))
    call_void(fn[capi.FN_FILTER_B], (cmd, np.int32(floor)))
    status = _submit(fn, h, cmd, link)
    if status == 0 or call_i32(fn[capi.FN_STATUS_TYPE], (status,)) != _CONTACT_DONE:
        return False
    call_void(fn[capi.FN_GET_CONTACTS], (h, pointers.ctypes.data))
    count = pointers[0] & 0xFFFFFFFF  # struct b3ContactInformation {int n; ...* points}
    for i in range(7):
        contact[i] = 0.0
    if count == 0:
        return True
    pts = carray(double_pointer(pointers[1]), count * capi.CONTACT_STRIDE)
    x, y, z, w = raw[RAW_CAB + 3], raw[RAW_CAB + 4], raw[RAW_CAB + 5], raw[RAW_CAB + 6]
    ax0, ax1, ax2 = 1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)
    ay0, ay1, ay2 = 2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)
    fx = fy = fz = 0.0
    for k in range(count):
        c = k * capi.CONTACT_STRIDE
        p = c + capi.CONTACT_POSITION_ON_A
        d0 = pts[p] - raw[RAW_CAB]
        d1 = pts[p + 1] - raw[RAW_CAB + 1]
        d2 = pts[p + 2] - raw[RAW_CAB + 2]
        front = d0 * ax0 + d1 * ax1 + d2 * ax2 > 0.0
        left = d0 * ay0 + d1 * ay1 + d2 * ay2 > 0.0
        fn_ = pts[c + capi.CONTACT_NORMAL_FORCE]
        f1 = pts[c + capi.CONTACT_FRICTION_1]
        f2 = pts[c + capi.CONTACT_FRICTION_2]
        n, u, v = c + capi.CONTACT_NORMAL_ON_B, c + capi.CONTACT_FRICTION_DIR_1, \
            c + capi.CONTACT_FRICTION_DIR_2
        contact[(0 if front else 2) + (0 if left else 1)] += fn_
        fx += fn_ * pts[n] + f1 * pts[u] + f2 * pts[v]
        fy += fn_ * pts[n + 1] + f1 * pts[u + 1] + f2 * pts[v + 1]
        fz += fn_ * pts[n + 2] + f1 * pts[u + 2] + f2 * pts[v + 2]
    contact[4], contact[5], contact[6] = fx, fy, fz
    return True


@njit(cache=True)
def _now(clock, timespec):  # pragma: no cover - compiled
    call_i32(clock, (np.int32(CLOCK_MONOTONIC), timespec.ctypes.data))
    return timespec[0] * 1e9 + timespec[1]


#: LoopState.ints: the client's C handle, the bodies, the drum joint's velocity index
#: (u index), and clock_gettime's address for the bench's engine timing (0: off).
INT_HANDLE, INT_CAB, INT_TUB, INT_FLOOR, INT_DRUM_U, INT_CLOCK = range(6)
N_INTS = 6
#: LoopState.settings: the step, gravity, the instability limit on a body's squared
#: speed, the drum motor's torque limit, and two switches (1.0: on).
SET_DT, SET_GRAVITY, SET_MAX_SPEED2, SET_TORQUE, SET_LOCKED, SET_CABINET_FIXED = range(6)
N_SETTINGS = 6


class LoopState(NamedTuple):
    """Everything :func:`run_steps` reads and writes but the step's own inputs, as typed
    arrays that one plant builds once per world and the loop updates in place. numba
    passes the tuple as one argument; its fields are the loop's whole interface."""

    fn: np.ndarray  # int64: capi.function_table()
    ints: np.ndarray  # int64[N_INTS]: INT_* above
    link: np.ndarray  # int64[3]: LINK_* above (capi.stream_layout; zeros: processed reads)
    settings: np.ndarray  # float64[N_SETTINGS]: SET_* above
    times: np.ndarray  # the spin profile's breakpoints (s, rpm)
    rpms: np.ndarray
    constants: np.ndarray  # the suspension's constants (kernel.suspension_kernel)
    geometry: np.ndarray  # IMU and feet points, static weight (kernel.post_step_kernel)
    out: np.ndarray  # the suspension kernel's output (forces, element states)
    bump: np.ndarray  # the bump stop's contact state
    truth: np.ndarray  # the episode's ground-truth accumulators (GroundTruth.acc)
    gyro: np.ndarray  # (rows, 3): the IMU buffer's physics rows
    accel: np.ndarray
    drive: np.ndarray  # (rows, 2): each row's drum motor torque (N m) and angle (rad)
    raw: np.ndarray  # float64[N_RAW]: both bodies' states, RAW_* above
    scratch: np.ndarray  # float64[N_SCRATCH]: the wrench commands' vectors
    pointers: np.ndarray  # int64[4]: answers' addresses, a timespec
    contact: np.ndarray  # float64[7]: each foot's normal force, the floor's reaction
    engine_ns: np.ndarray  # float64[1]: time in Bullet's step command (with INT_CLOCK)
    #: The rotating lumps carried as forces (Plant(lump_model="forces")); both empty for
    #: lumps carried as links, which leaves the loop's every operation as it was.
    lumps: np.ndarray  # float64[kernel.N_LUMP]: their first moments, drum frame
    drum: np.ndarray  # float64[kernel.N_DRUM]: the drum's angle and rates, the tub's
    wrench: np.ndarray  # float64[kernel.N_WRENCH + 6]: their wrench, then the tub's sum
    #: float64[1]: the drum motor's velocity target as last sent (NaN: none since reset)
    motor: np.ndarray


@njit(cache=True)
def run_steps(s, n, t, row, f_left, f_right):  # pragma: no cover - compiled
    """Up to ``n`` physics steps from time ``t`` on the world of LoopState ``s``; returns
    (steps done, code, t, row, squared body speed). Step k takes the damper force limits
    f_left[k], f_right[k]. Row ``row`` of the IMU and drive buffers gets the step's
    physics; the loop stops when the buffers are full (IMU_SAMPLE).

    With ``s.ints[INT_CLOCK]`` the address of libc's clock_gettime (0: off),
    ``s.engine_ns[0]`` accumulates the nanoseconds spent in Bullet's step command alone
    (for the bench).
    """
    fn, ints, link, raw, pointers = s.fn, s.ints, s.link, s.raw, s.pointers
    h, cab, tub, floor = ints[INT_HANDLE], ints[INT_CAB], ints[INT_TUB], ints[INT_FLOOR]
    drum_u, clock = np.int32(ints[INT_DRUM_U]), ints[INT_CLOCK]
    settings = s.settings
    dt, gravity = settings[SET_DT], settings[SET_GRAVITY]
    max_speed2, torque = settings[SET_MAX_SPEED2], settings[SET_TORQUE]
    locked, cabinet_fixed = settings[SET_LOCKED] != 0.0, settings[SET_CABINET_FIXED] != 0.0
    out, gyro, accel = s.out, s.gyro, s.accel
    drum, wrench = s.drum, s.wrench
    lump_forces = drum.size != 0
    block = gyro.shape[0]
    speed2 = 0.0
    for k in range(n):
        suspension_kernel(s.constants, raw[0:3], raw[3:7], raw[7:10], raw[10:13],
                          raw[13:16], raw[16:20], raw[20:23], raw[23:26], f_left[k],
                          f_right[k], s.bump, out)
        if lump_forces:
            # The lumps' wrench with the suspension's on the tub (a welded tub: the lumps'
            # alone), and their torque along the axis on the drum (Plant._apply_lumps).
            lump_wrench(s.lumps, raw[16:20], raw[20:23], raw[23:26], drum, dt, gravity,
                        wrench)
            for i in range(6):
                wrench[N_WRENCH + i] = wrench[i] if locked else out[i] + wrench[i]
            _apply(fn, h, tub, wrench[N_WRENCH:N_WRENCH + 3], raw[13:16],
                   wrench[N_WRENCH + 3:N_WRENCH + 6], s.scratch, link)
            _apply_torque(fn, h, tub, 0, wrench[WRENCH_AXIAL:WRENCH_AXIAL + 3], s.scratch,
                          link)
            if not locked and not cabinet_fixed:
                _apply(fn, h, cab, out[6:9], raw[0:3], out[9:12], s.scratch, link)
            drum[DRUM_PREV_RATE] = drum[DRUM_RATE]
            for i in range(3):
                drum[TUB_PREV_VEL + i] = raw[20 + i]
                drum[TUB_PREV_OMEGA + i] = raw[23 + i]
        elif not locked:  # a welded tub: its constraint carries every load (Plant._apply)
            _apply(fn, h, tub, out[0:3], raw[13:16], out[3:6], s.scratch, link)
            if not cabinet_fixed:
                _apply(fn, h, cab, out[6:9], raw[0:3], out[9:12], s.scratch, link)
        target = _rad_s_at(s.times, s.rpms, t + dt)
        # Bullet keeps a motor's setting: a target the motor already has is not sent again
        # (a plateau, a held set-point), which changes nothing but the loop's cost.
        if target != s.motor[0]:
            cmd = call_i64(fn[capi.FN_JOINT_INIT], (h, np.int32(tub),
                                                    np.int32(capi.CONTROL_MODE_VELOCITY)))
            call_i32(fn[capi.FN_JOINT_VELOCITY], (cmd, drum_u, target))
            call_i32(fn[capi.FN_JOINT_KD], (cmd, drum_u, 1.0))
            call_i32(fn[capi.FN_JOINT_MAX_FORCE], (cmd, drum_u, torque))
            _submit(fn, h, cmd, link)
            s.motor[0] = target
        if clock != 0:
            start = _now(clock, pointers[2:4])
            _submit(fn, h, call_i64(fn[capi.FN_STEP_INIT], (h,)), link)
            s.engine_ns[0] += _now(clock, pointers[2:4]) - start
        else:
            _submit(fn, h, call_i64(fn[capi.FN_STEP_INIT], (h,)), link)
        t += dt
        if not (_read_body(fn, h, cab, raw, RAW_CAB, pointers, link)
                and _read_body(fn, h, tub, raw, RAW_TUB, pointers, link)):
            return k + 1, API_ERROR, t, row, speed2
        _read_drive(link, pointers, s.drive, row, drum, drum_u)
        if not _floor_contact(fn, h, cab, floor, raw, pointers, s.contact, link):
            return k + 1, API_ERROR, t, row, speed2
        speed2 = post_step_kernel(s.geometry, raw[0:3], raw[3:7], raw[7:10], raw[10:13],
                                  raw[20:23], s.contact, out, s.truth, gyro, accel, row, dt,
                                  gravity)
        if not speed2 < max_speed2:  # also catches NaN
            return k + 1, UNSTABLE, t, row, speed2
        row += 1
        if row == block:
            return k + 1, IMU_SAMPLE, t, row, speed2
    return n, DONE, t, row, speed2


def _breakpoints(bps: Sequence[tuple[float, float]]) -> tuple[np.ndarray, np.ndarray]:
    return np.array([b[0] for b in bps]), np.array([b[1] for b in bps])


class CompiledLoop:
    """The compiled loop on one pybullet client: its LoopState, built once per world,
    and what changes it (a new spin profile, an episode's accumulators)."""

    def __init__(self, state: LoopState) -> None:
        self.state = state

    @classmethod
    def open(cls, client: int, ids: WorldIds, profile: SpinProfile, *, settings: np.ndarray,
             constants: np.ndarray, geometry: np.ndarray, out: np.ndarray, bump: np.ndarray,
             gyro: np.ndarray, accel: np.ndarray, drive: np.ndarray,
             lumps: np.ndarray | None = None, drum: np.ndarray | None = None,
             stream: bool = True) -> CompiledLoop:
        """The loop on ``client``'s world, with the plant's own arrays (kept by reference:
        the loop and the plant see the same numbers, LoopState's fields say which is
        which); capi.CApiUnavailable if the C API cannot be reached.
        ``stream=False`` keeps every state read on the C API's processed answers.
        ``lumps`` and ``drum``: the lumps carried as forces (both or neither)."""
        import pybullet as pb

        kw = {"physicsClientId": client}
        # stream_layout reads the direct client's own memory; no other client is searched.
        stream = stream and pb.getConnectionInfo(**kw)["connectionMethod"] == pb.DIRECT
        h = capi.handle(client, ids.cabinet, pb.getBasePositionAndOrientation(ids.cabinet,
                                                                              **kw)[0])
        fn = capi.function_table()
        link = (capi.stream_layout(h, (ids.cabinet, ids.tub), fn) if stream
                else np.zeros(3, dtype=np.int64))
        drum_u = pb.getJointInfo(ids.tub, ids.drum_joint, **kw)[4]
        ints = np.array([h, ids.cabinet, ids.tub, ids.floor, drum_u, 0], dtype=np.int64)
        times, rpms = _breakpoints(profile.breakpoints)
        return cls(LoopState(
            fn=fn, ints=ints, link=link, settings=np.asarray(settings, dtype=np.float64),
            times=times, rpms=rpms, constants=constants, geometry=geometry, out=out,
            bump=bump, truth=np.zeros(0), gyro=gyro, accel=accel, drive=drive,
            raw=np.zeros(N_RAW),
            scratch=np.zeros(N_SCRATCH), pointers=np.zeros(4, dtype=np.int64),
            contact=np.zeros(7), engine_ns=np.zeros(1),
            lumps=np.zeros(0) if lumps is None else lumps,
            drum=np.zeros(0) if drum is None else drum,
            wrench=np.zeros(N_WRENCH + 6 if lumps is not None else 0),
            motor=np.full(1, np.nan)))

    def set_profile(self, profile: SpinProfile) -> None:
        times, rpms = _breakpoints(profile.breakpoints)
        self.state = self.state._replace(times=times, rpms=rpms)

    def set_ramp(self, t0: float, rpm0: float, t1: float, rpm1: float) -> None:
        """The breakpoints of SpinProfile.segment(t0, rpm0, t1, rpm1), without the
        profile."""
        times, rpms = _breakpoints(segment_points(t0, rpm0, t1, rpm1))
        self.state = self.state._replace(times=times, rpms=rpms)

    def forget_motor(self) -> None:
        """A reset: the next step sends the drum motor's target whatever it is."""
        self.state.motor[0] = np.nan

    def set_truth(self, truth: np.ndarray) -> None:
        """The new episode's ground-truth accumulators (a fresh GroundTruth each reset,
        so a finished episode's numbers stay as they were)."""
        self.state = self.state._replace(truth=truth)

    def time_engine(self, clock: int) -> None:
        """Time Bullet's step command from now on (``clock``: clock_gettime's address,
        0: off), from zero."""
        self.state.ints[INT_CLOCK] = clock
        self.state.engine_ns[0] = 0.0

    @property
    def engine_time_ns(self) -> float:
        return float(self.state.engine_ns[0])

    @property
    def handle(self) -> int:
        return int(self.state.ints[INT_HANDLE])

    @property
    def fn(self) -> np.ndarray:
        return self.state.fn

    @property
    def link(self) -> np.ndarray:
        return self.state.link

    @property
    def state_reads(self) -> str:
        """"stream": states read where the server wrote them; "processed": the C API's
        copies (no verified stream layout on this build, or ``stream=False``)."""
        return "stream" if self.state.link[LINK_STREAM] != 0 else "processed"


def clock_gettime_address() -> int:
    """libc's clock_gettime, for the bench's in-loop timing of the engine step."""
    import ctypes
    import ctypes.util

    libc = ctypes.CDLL(ctypes.util.find_library("c"))
    return int(ctypes.cast(libc.clock_gettime, ctypes.c_void_p).value or 0)
