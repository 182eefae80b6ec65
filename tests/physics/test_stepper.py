"""The compiled step loop (numba over Bullet's C API) against the interpreted one."""

from __future__ import annotations

import ctypes

import numpy as np
import pybullet as pb
import pytest
from _support import make_env

from washenv.loads import LoadSpec, UnbalanceLump, load_set
from washenv.params import MachineParams
from washenv.plant import Plant, PlantUnstable, capi
from washenv.plant.plant import STEP_LOOP_ENV, STREAM_ENV, resolve_step_loop
from washenv.spin_profiles import SpinProfile

TEST_LOADS = {ld.name: ld for ld in load_set("test").loads}


def _episode(load: LoadSpec, step_loop: str, overrides: dict | None = None,
             level=lambda k: (5 * k) % 12):
    """A 12 s ramp with a level change every 0.6 s; everything the plant records."""
    params = MachineParams.from_preset("realistic", overrides or {})
    plant = Plant(params, load, SpinProfile.ramp(200.0, 900.0, 12.0), step_loop=step_loop)
    try:
        assert plant.step_loop == step_loop
        plant.reset(np.random.default_rng(7))
        levels, samples = [], []
        for k in range(20):
            plant.command(level(k))
            state = plant.advance(0.6)
            levels.append(state.levels)
            samples += [np.concatenate([s.theta_deg, s.alpha_dps2, s.gyro_rms_dps])
                        for s in state.imu_samples]
        return (plant.truth.acc.copy(), np.array(samples), plant.body_states(), levels,
                plant.last_output, plant.drum_rpm(), plant.state_reads)
    finally:
        plant.close()


@pytest.mark.parametrize("name", ["heavy-front-1.2kg", "two-lumps-opposed"])
def test_compiled_and_interpreted_loops_give_the_same_episode(name: str) -> None:
    compiled = _episode(TEST_LOADS[name], "compiled")
    interpreted = _episode(TEST_LOADS[name], "python")
    # The same C calls on the same doubles in the same order: identical, not just close.
    np.testing.assert_array_equal(compiled[0], interpreted[0])
    np.testing.assert_array_equal(compiled[1], interpreted[1])
    assert compiled[2:-1] == interpreted[2:-1]
    assert (compiled[-1], interpreted[-1]) == ("stream", "python")
    assert compiled[0][0:4].sum() > 0  # the feet carried load: contacts were read


def test_the_loop_reads_states_from_the_stream_buffer_and_the_processed_path_agrees(
        monkeypatch) -> None:
    """The default compiled loop reads each state where the server wrote it
    (capi.stream_layout found it on this wheel); WASHENV_STATE_STREAM=0 takes the C
    API's processed answers instead. Both give the interpreted loop's episode exactly."""
    load = TEST_LOADS["heavy-front-1.2kg"]
    plant = Plant(MachineParams.from_preset(), load, SpinProfile.ramp(duration=2.0))
    try:
        assert plant.state_reads == "stream"
        status, stream, qdot = plant.loop.link.tolist()
        assert stream > status > 0 and qdot == 8 * 128  # MAX_DEGREE_OF_FREEDOM doubles
    finally:
        plant.close()
    monkeypatch.setenv(STREAM_ENV, "0")
    processed = _episode(load, "compiled")
    monkeypatch.delenv(STREAM_ENV)
    streamed = _episode(load, "compiled")
    np.testing.assert_array_equal(processed[0], streamed[0])
    np.testing.assert_array_equal(processed[1], streamed[1])
    assert processed[2:-1] == streamed[2:-1]
    assert (processed[-1], streamed[-1]) == ("processed", "stream")


def test_a_stream_layout_that_cannot_be_verified_is_not_used() -> None:
    plant = Plant(MachineParams.from_preset(), LoadSpec(), SpinProfile.ramp(duration=2.0))
    try:
        assert plant.state_reads == "stream"
        h, table = plant.loop.handle, plant.loop.fn
        # No unbalance and the drum at angle 0 (as when the world is built): the drum
        # link's state repeats the tub's pose inside the state record, so the tub's pose
        # has a candidate past the buffer's start, which must not be taken. Copies can lie
        # before it too, what the client's memory held earlier (CI once saw 12992 and
        # 23232 before 43752 and 53992): those are not rewritten by a fresh request, so
        # they fail the check and are passed over as well.
        pb.resetJointState(plant.ids.tub, plant.ids.drum_joint, 0.0,
                           physicsClientId=plant.client)
        candidates = capi.stream_candidates(h, plant.ids.tub, table)
        taken = int(plant.loop.link[1] - plant.loop.link[0])
        assert taken in candidates and max(candidates) > taken
        assert capi.stream_layout(h, (plant.ids.cabinet, plant.ids.tub), table)[1] == \
            plant.loop.link[1]
        # A stale copy (memory no request writes) holds one body's state whatever was
        # asked: it fails, while the buffer the layout found passes the same check.
        api, bodies = capi._ctypes_api(table), (plant.ids.cabinet, plant.ids.tub)
        status, stream, qdot_offset = (int(v) for v in plant.loop.link)
        expected = []
        for body in bodies:
            _, q, qdot = capi._read_state(api, h, body)
            expected.append(ctypes.string_at(q, 8 * capi.STATE_Q)
                            + ctypes.string_at(qdot, 8 * capi.STATE_QDOT))
        stale = ctypes.create_string_buffer(2 * qdot_offset)  # the tub's answer, kept
        ctypes.memmove(stale, stream, 2 * qdot_offset)
        assert not capi._answers_in_place(api, h, bodies, expected, status,
                                          ctypes.addressof(stale), qdot_offset)
        assert capi._answers_in_place(api, h, bodies, expected, status, stream, qdot_offset)
        # The layout is the first candidate that passes, the ones before it failed.
        passing = [c for c in candidates if capi._answers_in_place(
            api, h, bodies, expected, status, status + c, qdot_offset)]
        assert passing[0] == taken
        # No such body: no state to find, so no layout (the loop keeps the processed path).
        assert capi.stream_layout(h, (plant.ids.cabinet, 999), table).tolist() == [0, 0, 0]
        assert capi.stream_layout(h, (999,), table).tolist() == [0, 0, 0]
        # One body, or the same body twice, cannot tell a fresh answer from a stale one.
        assert capi.stream_layout(h, (plant.ids.tub,), table).tolist() == [0, 0, 0]
        assert capi.stream_layout(h, (plant.ids.tub, plant.ids.tub), table).tolist() \
            == [0, 0, 0]
        assert capi.stream_layout(h, (plant.ids.cabinet, plant.ids.tub),
                                  table).tolist() == plant.loop.link.tolist()
    finally:
        plant.close()


def test_a_repeated_command_takes_the_idle_motor_shortcut_and_changes_nothing() -> None:
    # The same level commanded every step leaves the motor idle, so the compiled path
    # computes the step's force limits once; a level change part-way must still act.
    def level(k: int) -> int:
        return 2 if k < 9 else 9

    load = TEST_LOADS["front-0.9"]
    a = _episode(load, "compiled", level=level)
    b = _episode(load, "python", level=level)
    np.testing.assert_array_equal(a[0], b[0])
    assert a[3] == b[3] and a[3][-1] == (9, 9) and a[3][8] == (2, 2)


def test_the_loops_agree_through_strikes_and_a_locked_suspension() -> None:
    heavy = LoadSpec(laundry_mass=2.0, lumps=(UnbalanceLump(1.4, 0.24),))
    a = _episode(heavy, "compiled")
    b = _episode(heavy, "python")
    np.testing.assert_array_equal(a[0], b[0])
    locked = {"sim.suspension_locked": True}
    np.testing.assert_array_equal(_episode(heavy, "compiled", locked)[0],
                                  _episode(heavy, "python", locked)[0])


def test_both_loops_report_instability_alike() -> None:
    bad = {"gasket.rotational_stiffness": [1e7, 1e7, 1e7]}
    messages = []
    for loop in ("compiled", "python"):
        plant = Plant(MachineParams.from_preset("realistic", bad), LoadSpec(),
                      SpinProfile.ramp(), step_loop=loop)
        try:
            plant.reset(np.random.default_rng(0))
            with pytest.raises(PlantUnstable, match="max_body_speed") as info:
                plant.advance(0.6)
            messages.append(str(info.value))
        finally:
            plant.close()
    assert messages[0] == messages[1]


def test_the_loop_is_chosen_by_argument_or_environment(monkeypatch) -> None:
    monkeypatch.delenv(STEP_LOOP_ENV, raising=False)
    assert resolve_step_loop(None) == "compiled"
    monkeypatch.setenv(STEP_LOOP_ENV, "python")
    assert resolve_step_loop(None) == "python"
    assert resolve_step_loop("compiled") == "compiled"
    with pytest.raises(ValueError, match="step_loop"):
        resolve_step_loop("fast")
    monkeypatch.setenv(STEP_LOOP_ENV, "numba")
    with pytest.raises(ValueError, match=STEP_LOOP_ENV):
        resolve_step_loop(None)


def test_an_env_episode_is_the_same_on_both_loops() -> None:

    import washenv  # noqa: F401

    runs = []
    for loop in ("compiled", "python"):
        env = make_env(step_loop=loop,
                       profile={"ramp": {"duration": 6.0}})
        obs, _ = env.reset(seed=11, options={"load": TEST_LOADS["front-0.9"]})
        trace = [obs]
        for k in range(10):
            obs, reward, term, trunc, info = env.step(k % 12)
            trace += [obs, np.array([reward])]
        runs.append((np.concatenate(trace), info["episode_summary"]))
        env.close()
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    assert runs[0][1] == runs[1][1]


def test_a_closed_plant_refuses_to_advance() -> None:
    plant = Plant(MachineParams.from_preset(), LoadSpec(), SpinProfile.ramp(duration=2.0))
    plant.reset(np.random.default_rng(0))
    plant.close()
    with pytest.raises(RuntimeError, match="closed"):
        plant.advance(0.1)
