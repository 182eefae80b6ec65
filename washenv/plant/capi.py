"""Bullet's client C API, reached from compiled code on pybullet's own clients.

The ``pybullet`` extension module is a build of Bullet with its client C API
(``PhysicsClientC_API.h``) exported from the same shared object: ``nm -D`` lists
``b3SubmitClientCommandAndWaitStatus``, ``b3InitStepSimulationCommand``, ... So the
inner step loop can run in numba against the very world that ``washenv.plant.world``
built through pybullet's Python API, with no second world to keep in step:

- the C handle of a pybullet client id is entry ``id`` of pybullet's static array
  ``sPhysicsClients1``; its address is read from the module's ELF symbol table (a
  local symbol, present in the wheel), relative to an exported symbol's address;
- functions are called through their addresses with :func:`call_i64`,
  :func:`call_i32` and :func:`call_void`, numba intrinsics that cast an int64 to a
  function pointer of the arguments' types. Addresses are runtime data, so the
  compiled loop stays cacheable across processes (ASLR moves them every run).

:func:`stream_layout` finds where a submitted state request's answer lies in the
client's own memory, and checks it, so that the loop can skip the client's copy of it.

C ``int`` arguments are passed as ``np.int32``, pointers and handles as ``np.int64``,
``double`` as ``float``. :func:`handle` checks the handle it finds before handing it
out; :class:`CApiUnavailable` says why when it cannot (the caller then falls back to
the interpreted loop).
"""

from __future__ import annotations

import ctypes
import functools
import mmap
import struct
from typing import Any

import numpy as np
from llvmlite import ir
from numba import types
from numba.core.extending import intrinsic

# Functions the step loop calls, in the order of the address table (FN_* below).
FUNCTIONS = (
    "b3SubmitClientCommandAndWaitStatus",
    "b3InitStepSimulationCommand",
    "b3RequestActualStateCommandInit",
    "b3GetStatusActualState",
    "b3ApplyExternalForceCommandInit",
    "b3ApplyExternalForce",
    "b3ApplyExternalTorque",
    "b3InitRequestContactPointInformation",
    "b3SetContactFilterBodyA",
    "b3SetContactFilterBodyB",
    "b3GetContactPointInformation",
    "b3JointControlCommandInit2",
    "b3JointControlSetDesiredVelocity",
    "b3JointControlSetKd",
    "b3JointControlSetMaximumForce",
    "b3GetStatusType",
    "b3SubmitClientCommand",
)
(FN_SUBMIT, FN_STEP_INIT, FN_STATE_INIT, FN_GET_STATE, FN_FORCE_INIT, FN_APPLY_FORCE,
 FN_APPLY_TORQUE, FN_CONTACT_INIT, FN_FILTER_A, FN_FILTER_B, FN_GET_CONTACTS,
 FN_JOINT_INIT, FN_JOINT_VELOCITY, FN_JOINT_KD, FN_JOINT_MAX_FORCE,
 FN_STATUS_TYPE, FN_SUBMIT_ONLY) = range(len(FUNCTIONS))

# SharedMemoryPublic.h
EF_WORLD_FRAME = 2
CONTROL_MODE_VELOCITY = 0
CMD_ACTUAL_STATE_UPDATE_COMPLETED = 21
CMD_CONTACT_POINT_INFORMATION_COMPLETED = 39
# struct b3ContactPointData as doubles: five ints padded to 24 bytes, then 19 doubles.
CONTACT_STRIDE = 22
CONTACT_POSITION_ON_A = 3
CONTACT_NORMAL_ON_B = 9
CONTACT_NORMAL_FORCE = 13
CONTACT_FRICTION_1 = 14
CONTACT_FRICTION_2 = 15
CONTACT_FRICTION_DIR_1 = 16
CONTACT_FRICTION_DIR_2 = 19

# A state record (struct SendActualStateSharedMemoryStorage) starts with the base's
# position and quaternion; the velocities follow at an offset read from the API itself.
STATE_Q = 7
STATE_QDOT = 6
# How far past the status record the client's stream buffer is looked for (bytes).
STREAM_SEARCH_BYTES = 1 << 21

_CLIENTS_SYMBOL = "sPhysicsClients1"
_ANCHOR_SYMBOL = "b3ConnectPhysicsDirect"
MAX_CLIENTS = 1024  # pybullet's MAX_PHYSICS_CLIENTS


class CApiUnavailable(RuntimeError):
    """Bullet's C API cannot be reached from this pybullet build."""


def _elf_symbols(path: str, names: set[str]) -> dict[str, int]:
    """Values of the named symbols in an ELF64 shared object (symtab and dynsym).

    The file (about 140 MB for pybullet) is mapped, not read: only its section headers
    and symbol tables are touched."""
    with open(path, "rb") as f, mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as data:
        return _symbols_in(data, path, names)


def _symbols_in(data: Any, path: str, names: set[str]) -> dict[str, int]:
    if data[:4] != b"\x7fELF" or data[4] != 2 or data[5] != 1:
        raise CApiUnavailable(f"{path}: not a little-endian ELF64 shared object")
    shoff, = struct.unpack_from("<Q", data, 0x28)
    shentsize, shnum = struct.unpack_from("<HH", data, 0x3A)
    sections = [struct.unpack_from("<IIQQQQIIQQ", data, shoff + i * shentsize)
                for i in range(shnum)]
    found: dict[str, int] = {}
    for _, kind, _, _, offset, size, link, _, _, _ in sections:
        if kind not in (2, 11):  # SHT_SYMTAB, SHT_DYNSYM
            continue
        strtab = sections[link][4]
        for i in range(size // 24):
            st_name, _, _, _, value, _ = struct.unpack_from("<IBBHQQ", data, offset + 24 * i)
            start = strtab + st_name
            name = data[start:data.find(b"\0", start)].decode(errors="replace")
            if name in names and value:
                found[name] = value
    return found


@functools.lru_cache(maxsize=1)
def _library() -> tuple[ctypes.CDLL, int, np.ndarray]:
    """pybullet's shared object, the address of its client array, the function table."""
    import pybullet

    path = pybullet.__file__
    try:
        lib = ctypes.CDLL(path)  # the already-loaded module: dlopen returns it
        anchor = ctypes.cast(getattr(lib, _ANCHOR_SYMBOL), ctypes.c_void_p).value
        table = np.array([ctypes.cast(getattr(lib, name), ctypes.c_void_p).value
                          for name in FUNCTIONS], dtype=np.int64)
    except (OSError, AttributeError) as exc:
        raise CApiUnavailable(f"{path}: Bullet's C API is not exported ({exc})") from None
    try:
        symbols = _elf_symbols(path, {_CLIENTS_SYMBOL, _ANCHOR_SYMBOL})
    except (OSError, ValueError, struct.error) as exc:
        raise CApiUnavailable(f"{path}: its symbol table cannot be read ({exc})") from None
    if set(symbols) != {_CLIENTS_SYMBOL, _ANCHOR_SYMBOL} or anchor is None:
        raise CApiUnavailable(f"{path}: no {_CLIENTS_SYMBOL} in its symbol table")
    clients = anchor - symbols[_ANCHOR_SYMBOL] + symbols[_CLIENTS_SYMBOL]
    return lib, clients, table


def function_table() -> np.ndarray:
    """Addresses of :data:`FUNCTIONS` (int64), for the compiled loop."""
    return _library()[2]


def handle(client: int, body: int, expected_pos: Any) -> int:
    """The C handle of pybullet client ``client``, checked: the C API must report
    ``body``'s base position as ``expected_pos`` (pybullet's own reading)."""
    lib, clients, table = _library()
    if not 0 <= client < MAX_CLIENTS:
        raise CApiUnavailable(f"client id {client} outside pybullet's table")
    h = ctypes.c_int64.from_address(clients + 8 * client).value
    if h == 0:
        raise CApiUnavailable(f"pybullet client {client} has no C handle")
    pos = read_base_position(h, body, table)
    if pos is None or tuple(pos) != tuple(expected_pos):
        raise CApiUnavailable(f"the C handle of client {client} reads body {body} at {pos}, "
                              f"pybullet at {tuple(expected_pos)}")
    return h


def _ctypes_api(table: np.ndarray) -> dict[str, Any]:
    fn = ctypes.CFUNCTYPE
    i64, i32 = ctypes.c_int64, ctypes.c_int
    return {
        "submit": fn(i64, i64, i64)(int(table[FN_SUBMIT])),
        "submit_only": fn(i32, i64, i64)(int(table[FN_SUBMIT_ONLY])),
        "init": fn(i64, i64, i32)(int(table[FN_STATE_INIT])),
        "status_type": fn(i32, i64)(int(table[FN_STATUS_TYPE])),
        "get": fn(i32, i64, i64, i64, i64, i64, i64, i64, i64)(int(table[FN_GET_STATE])),
    }


def _read_state(api: dict[str, Any], h: int, body: int) -> tuple[int, int, int] | None:
    """(status address, address of q, address of qdot) of a processed state request."""
    status = api["submit"](h, api["init"](h, body))
    if status == 0 or api["status_type"](status) != CMD_ACTUAL_STATE_UPDATE_COMPLETED:
        return None
    q = ctypes.POINTER(ctypes.c_double)()
    qd = ctypes.POINTER(ctypes.c_double)()
    api["get"](status, 0, 0, 0, 0, ctypes.addressof(q), ctypes.addressof(qd), 0)
    return status, ctypes.addressof(q.contents), ctypes.addressof(qd.contents)


def read_base_position(h: int, body: int, table: np.ndarray) -> tuple[float, ...] | None:
    """A body's base position through the C API (ctypes; for the handle check)."""
    state = _read_state(_ctypes_api(table), h, body)
    if state is None:
        return None
    return tuple((ctypes.c_double * 3).from_address(state[1]))


def stream_layout(h: int, bodies: tuple[int, ...], table: np.ndarray) -> np.ndarray:
    """Where a state request's answer can be read without the client's copy of it.

    pybullet's direct client answers ``b3SubmitClientCommandAndWaitStatus`` for a state
    request by copying the server's whole state record (about 28 KB, sized for 128
    degrees of freedom) from its stream buffer into a cache, and ``b3GetStatusActualState``
    points into that cache. ``b3SubmitClientCommand`` alone leaves the answer where the
    server wrote it, so the compiled loop can read the few doubles it needs from the
    stream buffer, and the status type from the status record, and skip both the copy
    and the wait loop's clock reads.

    Returns int64 (status address, stream buffer address, byte offset of qdot from q).
    The buffer is looked for as a copy of a freshly read state past the status record
    (the first candidate that passes; a state record can repeat the pose further in, as
    a link's state). A candidate passes only if, for each of the (two or more, distinct)
    ``bodies``, a submitted request reads that body's state there right after the other
    body's processed request left its own there: so only a client that answers a
    command before ``b3SubmitClientCommand`` returns (pybullet's direct client; not the
    GUI's shared memory) passes. Otherwise all three are 0 and the loop takes the
    processed path.
    """
    api = _ctypes_api(table)
    none = np.zeros(3, dtype=np.int64)
    if len(bodies) < 2:
        return none
    candidates = _candidates(api, h, bodies[-1])
    if candidates is None:
        return none
    (status, q, qd), found = candidates
    # Each body's state as the processed path reads it (the cache is reused: copy).
    expected = []
    for body in bodies:
        got = _read_state(api, h, body)
        if got is None or got[0] != status:
            return none
        expected.append(ctypes.string_at(got[1], 8 * STATE_Q)
                        + ctypes.string_at(got[2], 8 * STATE_QDOT))
    if len(set(expected)) != len(bodies):
        return none  # bodies at the same state could not tell a fresh read from a stale one
    for offset in found:  # the buffer's start first; later copies lie inside it
        if _answers_in_place(api, h, bodies, expected, status, status + offset, qd - q):
            return np.array([status, status + offset, qd - q], dtype=np.int64)
    return none


def stream_candidates(h: int, body: int, table: np.ndarray) -> list[int]:
    """The offsets past the status record that :func:`stream_layout` tries, in order."""
    candidates = _candidates(_ctypes_api(table), h, body)
    return candidates[1] if candidates is not None else []


def _candidates(api: dict[str, Any], h: int,
                body: int) -> tuple[tuple[int, int, int], list[int]] | None:
    """A processed read of ``body`` and the aligned copies of its pose found past the
    status record (offsets from it, in address order)."""
    state = _read_state(api, h, body)
    if state is None:
        return None
    status, q, _ = state
    # The status record and the cache are members of one allocation, the stream buffer
    # between them, so every byte searched here is the client's own memory.
    region = ctypes.string_at(status, min(STREAM_SEARCH_BYTES, q - status) if q > status else 0)
    return state, [i for i in _all_matches(region, ctypes.string_at(q, 8 * STATE_Q))
                   if (status + i) % 8 == 0]


def _answers_in_place(api: dict[str, Any], h: int, bodies: tuple[int, ...],
                      expected: list[bytes], status: int, stream: int,
                      qdot_offset: int) -> bool:
    for i, body in enumerate(bodies):
        if _read_state(api, h, bodies[i - 1]) is None:  # the other body's answer is there now
            return False
        if api["submit_only"](h, api["init"](h, body)) != 1 or \
                api["status_type"](status) != CMD_ACTUAL_STATE_UPDATE_COMPLETED:
            return False
        read = (ctypes.string_at(stream, 8 * STATE_Q)
                + ctypes.string_at(stream + qdot_offset, 8 * STATE_QDOT))
        if read != expected[i]:
            return False
    # The cache is a copy of the buffer: the whole q and qdot arrays (joints and unused
    # entries too) must agree byte for byte, which also pins the velocities' offset (a
    # freshly built world is at rest, so the velocities checked above are zeros).
    last = _read_state(api, h, bodies[-1])
    span = 2 * qdot_offset  # q[MAX_DEGREE_OF_FREEDOM], then qdot[MAX_DEGREE_OF_FREEDOM]
    return last is not None and ctypes.string_at(stream, span) == ctypes.string_at(last[1], span)


def _all_matches(region: bytes, pattern: bytes) -> list[int]:
    out, i = [], region.find(pattern)
    while i >= 0:
        out.append(i)
        i = region.find(pattern, i + 1)
    return out


# ----------------------------------------------------------------- numba intrinsics
def _caller(result: Any) -> Any:
    @intrinsic
    def call(typingctx: Any, address: Any, args: Any) -> Any:
        if not isinstance(address, types.Integer) or not isinstance(args, types.BaseTuple):
            return None
        sig = result(types.int64, args)

        def codegen(context: Any, builder: Any, signature: Any, llargs: Any) -> Any:
            addr, packed = llargs
            arg_types = list(signature.args[1])
            values = [builder.extract_value(packed, i) for i in range(len(arg_types))]
            ret = ir.VoidType() if result is types.void else context.get_value_type(result)
            fnty = ir.FunctionType(ret, [context.get_value_type(t) for t in arg_types])
            ptr = builder.inttoptr(addr, fnty.as_pointer())
            out = builder.call(ptr, values)
            return context.get_dummy_value() if result is types.void else out

        return sig, codegen

    return call


call_i64 = _caller(types.int64)
call_i32 = _caller(types.int32)
call_void = _caller(types.void)


@intrinsic
def double_pointer(typingctx: Any, address: Any) -> Any:
    """An int64 address as a ``double*`` (for ``numba.carray``)."""
    if not isinstance(address, types.Integer):
        return None
    target = types.CPointer(types.float64)

    def codegen(context: Any, builder: Any, signature: Any, llargs: Any) -> Any:
        return builder.inttoptr(llargs[0], context.get_value_type(target))

    return target(types.int64), codegen
