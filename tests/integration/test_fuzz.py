"""Property-based fuzzing (hypothesis) of every input a user hands the benchmark.

Invalid configs, loads, profiles and actions must raise ValueError naming the field;
valid ones must run with finite observations, rewards and info. Each test counts the
cases it tried in ``CASES`` and prints the totals (``pytest -s``).

Size: ``WASHENV_FUZZ_EXAMPLES=N`` gives every cheap target (no episode, or one step)
``max_examples=N`` and every whole-episode target ``max(today's count, N // 25)``;
without it, the sizes below are kept (CI's time). ``WASHENV_FUZZ_COUNTS=FILE`` appends
the per-target counts of the run to FILE as one JSON line (the long run of
benchmarks/fuzz-10k.txt).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import time
from collections import Counter
from typing import Any

import numpy as np
import pytest
from _support import make_env
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from washenv.envs.spin_cycle_v0 import SpinCycleEnv
from washenv.loads import LoadSpec
from washenv.params import MachineParams
from washenv.spin_profiles import SpinProfile

CASES: Counter[str] = Counter()
#: Not cases: what the valid-physics targets saw (strikes, unstable ends), for the report.
SEEN: Counter[str] = Counter()
SHORT = {"ramp": {"start_rpm": 300.0, "end_rpm": 500.0, "duration": 1.2}}


def fuzz_examples() -> int | None:
    """``$WASHENV_FUZZ_EXAMPLES`` as a positive int, or None when unset or empty."""
    raw = os.environ.get("WASHENV_FUZZ_EXAMPLES", "").strip()
    if not raw:
        return None
    try:
        n = int(raw)
    except ValueError:
        n = 0
    if n < 1:
        raise ValueError(f"WASHENV_FUZZ_EXAMPLES = {raw!r}: must be a positive integer")
    return n


def sized(default: int, *, episodes: bool = False, n: int | None = None) -> settings:
    """Settings for a target of ``default`` examples: N for a cheap target, and
    max(default, N // 25) for a whole-episode one, under WASHENV_FUZZ_EXAMPLES=N."""
    n = fuzz_examples() if n is None else n
    count = default if n is None else (max(default, n // 25) if episodes else n)
    return settings(max_examples=count, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


FAST = sized(300)
PHYSICS = sized(12, episodes=True)


def _numeric_fields(obj: Any, prefix: str = "") -> list[str]:
    out = []
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        name = f"{prefix}{f.name}"
        if dataclasses.is_dataclass(value):
            out += _numeric_fields(value, f"{name}.")
        elif isinstance(value, int | float) and not isinstance(value, bool):
            out.append(name)
    return out


FIELDS = _numeric_fields(MachineParams.from_preset())
ANY_VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**9, 10**9),
    st.booleans(), st.none(), st.text(max_size=5), st.lists(st.floats(), max_size=3))


def _finite(value: Any) -> bool:
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    if isinstance(value, list | tuple | np.ndarray):
        return all(_finite(v) for v in np.asarray(value, dtype=object).ravel())
    if isinstance(value, float | np.floating):
        return math.isfinite(value)
    return True


def _run_episode(env: SpinCycleEnv, actions: list[int], seed: int = 0) -> None:
    obs, info = env.reset(seed=seed)
    assert np.all(np.isfinite(obs))
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        assert np.all(np.isfinite(obs)) and math.isfinite(r)
        assert _finite({k: v for k, v in info.items() if k != "episode_summary"}), info
        if term or trunc:
            assert _finite(info["episode_summary"]) or info["episode_summary"]["unstable"]
            break


@FAST
@given(field=st.sampled_from(FIELDS), value=ANY_VALUE)
def test_any_parameter_override_is_valid_or_names_the_field(field: str, value: Any) -> None:
    CASES["parameter overrides"] += 1
    try:
        MachineParams.from_preset(overrides={field: value})
    except ValueError as exc:
        assert field.split(".")[-1] in str(exc), (field, value, str(exc))
    # Any other exception type fails the test.


@FAST
@given(data=st.dictionaries(
    st.sampled_from(["laundry_mass", "lumps", "foot_mu", "name", "colour"]),
    st.one_of(ANY_VALUE, st.lists(st.dictionaries(
        st.sampled_from(["mass", "radius", "axial", "angle_deg", "shape"]), ANY_VALUE,
        max_size=4), max_size=3)), max_size=4))
def test_any_load_spec_is_valid_or_names_the_field(data: dict) -> None:
    CASES["load specs"] += 1
    try:
        LoadSpec.from_dict(data)
    except ValueError as exc:
        msg = str(exc)
        assert "load" in msg or any(k in msg for k in data), (data, msg)


@FAST
@given(bps=st.lists(st.tuples(ANY_VALUE, ANY_VALUE), max_size=4))
def test_any_profile_is_valid_or_names_the_field(bps: list) -> None:
    CASES["profiles"] += 1
    try:
        profile = SpinProfile.from_spec({"breakpoints": bps})
    except ValueError as exc:
        assert "profile" in str(exc) or "breakpoints" in str(exc), (bps, str(exc))
    else:
        assert profile.duration > 0 and all(0 <= r for _, r in profile.breakpoints)


@FAST
@given(action=st.one_of(ANY_VALUE, st.integers(-5, 20), st.lists(st.integers(-2, 14),
                                                                   max_size=3)))
def test_any_action_is_valid_or_refused_by_name(action: Any, env) -> None:
    CASES["actions"] += 1
    env.reset(seed=0)
    try:
        obs, r, *_ = env.step(action)
    except ValueError as exc:
        assert "action" in str(exc), (action, str(exc))
    else:
        assert np.all(np.isfinite(obs)) and math.isfinite(r)


@pytest.fixture(scope="module")
def env():
    e = SpinCycleEnv(profile=SHORT)
    yield e
    e.close()


@PHYSICS
@given(stiffness=st.floats(9e3, 3e4), foot_mu=st.floats(0.3, 0.9),
       lump=st.floats(0.05, 1.2), radius=st.floats(0.1, 0.24), axial=st.floats(-1.0, 1.0),
       laundry=st.floats(0.5, 8.0), damper_v0=st.floats(0.005, 0.1),
       actions=st.lists(st.integers(0, 11), min_size=2, max_size=2))
def test_valid_machines_and_loads_run_finite(stiffness, foot_mu, lump, radius, axial,
                                             laundry, damper_v0, actions) -> None:
    CASES["valid physics episodes"] += 1
    load = LoadSpec.from_dict({"laundry_mass": laundry, "foot_mu": foot_mu,
                               "lumps": [{"mass": lump, "radius": radius, "axial": axial}]})
    env = SpinCycleEnv(profile=SHORT, load=load,
                       overrides={"spring.stiffness": stiffness,
                                  "damper.stick_velocity": damper_v0})
    try:
        _run_episode(env, actions)
    finally:
        env.close()


# ---------------------------------------------------------------- gym.make targets
def _make(**kwargs: Any) -> Any:
    return make_env(max_episode_steps=-1, **kwargs)


def _check_step(obs: Any, r: float, info: dict) -> None:
    """Observation and reward always finite; info numbers finite unless unstable."""
    assert np.all(np.isfinite(obs)) and math.isfinite(r), (obs, r)
    rest = {k: v for k, v in info.items() if k != "episode_summary"}
    assert _finite(rest) or info.get("unstable") is True, info


def _check_end(info: dict) -> dict:
    summary = info["episode_summary"]
    assert _finite(summary) or summary["unstable"], summary
    assert summary["unstable"] == bool(info.get("unstable")), info
    SEEN["unstable ends"] += bool(summary["unstable"])
    return summary


def _log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    """lo..hi spread over the decades, both ends included."""
    return st.one_of(st.sampled_from([lo, hi]), st.floats(math.log10(lo), math.log10(hi))
                     .map(lambda e: min(hi, max(lo, 10.0 ** e))))


BUMP_RANGES = {"tub.bump_stiffness": (1e3, 1e10), "tub.bump_exponent": (1.0, 2.0),
               "tub.bump_restitution": (0.05, 1.0), "tub.bump_min_approach_speed": (1e-3, 1.0),
               "tub.clearance": (0.002, 0.2)}
BUMP_SHORT = {"ramp": {"duration": 2.0}}  # 200 -> 900 rpm in 2 s: 4 control steps
HEAVY_LUMPS = st.lists(st.fixed_dictionaries({
    "mass": st.floats(0.8, 3.0), "radius": st.floats(0.15, 0.24),
    "axial": st.floats(-1.0, 1.0), "angle_deg": st.floats(0.0, 360.0)}), min_size=1, max_size=2)


@sized(10, episodes=True)
@given(stiffness=_log_uniform(1e3, 1e10), exponent=st.floats(1.0, 2.0),
       restitution=st.floats(0.05, 1.0), v_min=_log_uniform(1e-3, 1.0),
       clearance=st.one_of(st.floats(0.002, 0.01), st.floats(0.002, 0.2)),
       lumps=HEAVY_LUMPS, laundry=st.floats(0.5, 8.0),
       actions=st.lists(st.integers(0, 11), min_size=1, max_size=4))
def test_bump_stop_valid_parameters_run_finite_or_report_unstable(
        stiffness, exponent, restitution, v_min, clearance, lumps, laundry, actions) -> None:
    CASES["bump stop episodes"] += 1
    env = _make(profile=BUMP_SHORT, load={"laundry_mass": laundry, "lumps": lumps},
                overrides={"tub.bump_stiffness": stiffness, "tub.bump_exponent": exponent,
                           "tub.bump_restitution": restitution,
                           "tub.bump_min_approach_speed": v_min, "tub.clearance": clearance})
    try:
        obs, info = env.reset(seed=0)
        assert np.all(np.isfinite(obs))
        for k in range(env.unwrapped.episode_steps):
            obs, r, term, trunc, info = env.step(actions[k % len(actions)])
            _check_step(obs, r, info)
            if term or trunc:
                break
        assert term or trunc
        summary = _check_end(info)
        SEEN["bump episodes that struck"] += bool(summary.get("strikes", 0) > 0
                                                  or summary["unstable"])
    finally:
        env.close()


@sized(300)
@given(data=st.data(), field=st.sampled_from(sorted(BUMP_RANGES)))
def test_bump_stop_parameters_out_of_range_name_the_field(data, field: str) -> None:
    CASES["bump stop out-of-range"] += 1
    lo, hi = BUMP_RANGES[field]
    value = data.draw(st.one_of(
        st.floats(max_value=lo, exclude_max=True), st.floats(min_value=hi, exclude_min=True),
        st.sampled_from([math.nan, math.inf, -math.inf, math.nextafter(lo, -math.inf),
                         math.nextafter(hi, math.inf), -lo, 0.0])).filter(
        lambda v: not lo <= v <= hi), label="value")
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        MachineParams.from_preset(overrides={field: value})
    if CASES["bump stop out-of-range"] % 10 == 1:  # and through the env (no world built)
        with pytest.raises(ValueError, match=field.replace(".", r"\.")):
            _make(profile=BUMP_SHORT, overrides={field: value})


VALID_MACHINE = {
    "spring.stiffness": st.floats(9e3, 3e4), "damper.stick_velocity": st.floats(0.005, 0.1),
    "tub.clearance": st.floats(0.005, 0.05), "tub.bump_restitution": st.floats(0.05, 1.0),
    "tub.bump_stiffness": _log_uniform(1e5, 1e9)}
VALID_LOAD = st.fixed_dictionaries({
    "laundry_mass": st.floats(0.5, 8.0), "foot_mu": st.floats(0.3, 0.9),
    "lumps": st.lists(st.fixed_dictionaries({
        "mass": st.floats(0.05, 2.0), "radius": st.floats(0.1, 0.24),
        "axial": st.floats(-1.0, 1.0)}), min_size=1, max_size=2)})


@sized(8, episodes=True)
@given(overrides=st.fixed_dictionaries(VALID_MACHINE), load=VALID_LOAD,
       imu_period=st.sampled_from([0.05, 0.1, 0.2]), k=st.integers(1, 3),
       history=st.integers(1, 3), actions=st.lists(st.integers(0, 11), min_size=1, max_size=6))
def test_window_rms_fields_are_finite_and_non_negative(overrides, load, imu_period, k,
                                                       history, actions) -> None:
    CASES["window-RMS episodes"] += 1
    env = _make(profile={"ramp": {"duration": 1.2}}, load=load, overrides=overrides,
                window_rms=True, imu_period=imu_period, control_period=k * imu_period,
                history=history)
    try:
        base = env.unwrapped
        rms = [i for i, n in enumerate(base.observation_names) if "_rms_" in n]
        assert len(rms) == 6 * history
        obs, info = env.reset(seed=1)
        for step in range(base.episode_steps):
            obs, r, term, trunc, info = env.step(actions[step % len(actions)])
            _check_step(obs, r, info)
            assert np.all(obs[rms] >= 0.0), obs[rms]
            if not info.get("unstable"):
                for smp in base._observation.samples[-history:]:  # deg/s and g
                    phys = np.concatenate([np.asarray(smp.gyro_rms_dps, dtype=float),
                                           np.asarray(smp.accel_rms_g, dtype=float)])
                    assert np.all(np.isfinite(phys)) and np.all(phys >= 0.0), phys
            if term or trunc:
                break
        assert term or trunc
        _check_end(info)
    finally:
        env.close()


@sized(8, episodes=True)
@given(overrides=st.fixed_dictionaries(VALID_MACHINE), load=VALID_LOAD,
       duration=st.floats(3.0, 5.0), start=st.floats(150.0, 400.0), end=st.floats(400.0, 1200.0),
       control_period=st.sampled_from([0.6, 0.3, 0.2, 0.1]), per_side=st.booleans(),
       reward=st.sampled_from(["j_v", "combined", "headline", "j_omega_measured"]),
       actions=st.lists(st.integers(0, 11), min_size=1, max_size=40), seed=st.integers(0, 99))
def test_random_actions_over_whole_episodes_on_random_machines(
        overrides, load, duration, start, end, control_period, per_side, reward, actions,
        seed) -> None:
    CASES["whole random-action episodes"] += 1
    env = _make(profile={"ramp": {"start_rpm": start, "end_rpm": end, "duration": duration}},
                load=load, overrides=overrides, control_period=control_period,
                imu_period=min(control_period, 0.3), per_side=per_side, reward=reward)
    try:
        n = env.unwrapped.episode_steps
        obs, info = env.reset(seed=seed)
        assert np.all(np.isfinite(obs))
        steps = 0
        while True:
            a = actions[steps % len(actions)]
            obs, r, term, trunc, info = env.step(
                [a, actions[(steps + 1) % len(actions)]] if per_side else a)
            steps += 1
            _check_step(obs, r, info)
            if term or trunc:
                break
            assert steps < n, "the episode did not end at the profile's end"
        summary = _check_end(info)
        assert trunc == (steps == n and not term), (steps, n, term, trunc)
        assert summary["unstable"] or summary["duration_s"] > 0
    finally:
        env.close()


# --------------------------------------------------------------------------- SpinControl

SPIN_LOAD = {"dry_mass": 4.0, "rmc0": 1.1, "foot_mu": 0.55, "name": "fuzz",
             "lumps": [{"dry_mass": 0.4, "radius": 0.22, "axial": 0.5, "angle_deg": 0.0,
                        "release": 1.0}]}


@pytest.fixture(scope="module")
def spin_env():
    from washenv.envs.spin_control_v1 import SpinControlEnv

    e = SpinControlEnv(budget_s=6.0)
    yield e
    e.close()


@FAST
@given(action=st.one_of(ANY_VALUE, st.integers(-5, 20),
                        st.lists(st.integers(-2, 18), max_size=3)))
def test_any_spin_control_action_is_valid_or_refused_by_name(action: Any, spin_env) -> None:
    CASES["spin actions"] += 1
    spin_env.reset(seed=0, options={"load": SPIN_LOAD})
    try:
        obs, r, *_ = spin_env.step(np.asarray(action) if isinstance(action, list) else action)
    except ValueError as exc:
        assert "action" in str(exc), (action, str(exc))
    else:
        assert np.all(np.isfinite(obs)) and math.isfinite(r)


SPIN_FIELDS = {"drive": ("accel_rpm_s", "decel_rpm_s", "plateau_rpm", "tumble_rpm",
                         "tumble_s", "set_points_rpm"),
               "water": ("rmc_limit", "span", "g_half", "tau_s", "drum_radius"),
               "redistribution": ("median_ratio", "sigma", "min_ratio", "max_ratio",
                                  "axial_span")}


@FAST
@given(group=st.sampled_from(sorted(SPIN_FIELDS)), data=st.data(),
       value=st.one_of(st.floats(-1e4, 1e4), st.floats(allow_nan=True), ANY_VALUE))
def test_any_spin_control_parameter_is_valid_or_names_the_field(group, data, value) -> None:
    from washenv.envs.spin_control.control_config import resolve_config

    CASES["spin parameters"] += 1
    key = data.draw(st.sampled_from(SPIN_FIELDS[group]))
    try:
        resolve_config({group: {key: value}, "budget_s": 6.0})
    except ValueError as exc:
        assert key in str(exc) or group in str(exc), (group, key, value, str(exc))


@FAST
@given(value=st.one_of(st.floats(-1e4, 1e4), st.floats(allow_nan=True), ANY_VALUE))
def test_any_spin_control_slip_limit_is_valid_or_names_the_field(value) -> None:
    from washenv.envs.spin_control.control_config import resolve_config

    CASES["spin slip limits"] += 1
    try:
        resolve_config({"max_slip_mm": value, "budget_s": 6.0})
    except ValueError as exc:
        assert "max_slip_mm" in str(exc), (value, str(exc))


@sized(8, episodes=True)
@given(actions=st.lists(st.tuples(st.integers(0, 11), st.integers(0, 15)), min_size=1,
                        max_size=12),
       accel=st.floats(5.0, 200.0), tau=st.floats(1.0, 100.0), sigma=st.floats(0.0, 1.5),
       lump=st.floats(0.05, 1.5), mu=st.floats(0.3, 0.9), sync=st.floats(0.0, 2.0),
       couple=st.booleans(), slip=st.floats(1.0, 50.0))
def test_random_spin_control_episodes_run_finite_with_the_return_identity(
        actions, accel, tau, sigma, lump, mu, sync, couple, slip) -> None:
    from washenv.envs.spin_control_v1 import SpinControlEnv

    CASES["spin episodes"] += 1
    lumps = [{**SPIN_LOAD["lumps"][0], "dry_mass": lump}]
    if couple:  # a second lump at the other end, opposite: a couple
        lumps.append({**lumps[0], "axial": -0.5, "angle_deg": 180.0})
    load = {**SPIN_LOAD, "dry_mass": 4.0 + lump, "foot_mu": mu, "lumps": lumps}
    env = SpinControlEnv(budget_s=6.0, drive={"accel_rpm_s": accel}, water={"tau_s": tau},
                         redistribution={"sigma": sigma}, max_slip_mm=slip,
                         overrides={"drive_sensor.sync_error_nm": sync})
    try:
        obs, info = env.reset(seed=len(actions), options={"load": load})
        total, k = 0.0, 0
        while True:
            obs, r, term, trunc, info = env.step(np.array(actions[k % len(actions)]))
            assert np.all(np.isfinite(obs)) and math.isfinite(r)
            total += r
            k += 1
            if term or trunc:
                break
        summary = info["episode_summary"]
        assert total == pytest.approx(-summary["headline"], rel=1e-9, abs=1e-9)
        assert 0.35 <= summary["rmc_end"] <= summary["rmc0"]
        if summary["catastrophe"]:  # whatever ended it: charged above every whole spin
            assert summary["headline"] > env.score.whole_spin_bound()
            SEEN[f"spin {summary['catastrophe']}"] += 1
        else:
            assert summary["headline"] < env.score.whole_spin_bound()
        SEEN["spin redistributions"] += int(summary["redistributions"])
    finally:
        env.close()


def test_fuzz_examples_variable_scales_every_target() -> None:
    assert sized(300, n=None).max_examples in (300, fuzz_examples())
    assert sized(300, n=2000).max_examples == 2000
    assert sized(12, episodes=True, n=2000).max_examples == 80
    assert sized(12, episodes=True, n=100).max_examples == 12  # never below today's


def test_zz_report_case_counts(capsys) -> None:
    """Runs last in this module: prints how many cases each property tried."""
    total = sum(CASES.values())
    with capsys.disabled():
        print("\nfuzz cases tried: " + ", ".join(f"{k} {v}" for k, v in sorted(CASES.items()))
              + f" (total {total}); seen: "
              + ", ".join(f"{k} {v}" for k, v in sorted(SEEN.items())))
    path = os.environ.get("WASHENV_FUZZ_COUNTS")
    if path:
        with open(path, "a") as f:
            f.write(json.dumps({"time": time.strftime("%Y-%m-%dT%H:%M:%S"),
                                "WASHENV_FUZZ_EXAMPLES": fuzz_examples(),
                                "cases": dict(sorted(CASES.items())), "total": total,
                                "seen": dict(sorted(SEEN.items()))}) + "\n")
    assert total > 0
