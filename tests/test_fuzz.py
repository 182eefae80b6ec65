"""Property-based fuzzing (hypothesis) of every input a user hands the benchmark.

Invalid configs, loads, profiles and actions must raise ValueError naming the field;
valid ones must run with finite observations, rewards and info. Each test counts the
cases it tried in ``CASES`` and prints the totals (``pytest -s``).
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from washenv.envs.spin_cycle_v0 import SpinCycleEnv
from washenv.loads import LoadSpec
from washenv.params import MachineParams
from washenv.profiles import SpinProfile

CASES: Counter[str] = Counter()
SHORT = {"ramp": {"start_rpm": 300.0, "end_rpm": 500.0, "duration": 1.2}}
FAST = settings(max_examples=300, deadline=None, derandomize=True)
PHYSICS = settings(max_examples=12, deadline=None, derandomize=True,
                   suppress_health_check=[HealthCheck.too_slow])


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


def test_zz_report_case_counts(capsys) -> None:
    """Runs last in this module: prints how many cases each property tried."""
    with capsys.disabled():
        print("\nfuzz cases tried: " + ", ".join(f"{k} {v}" for k, v in sorted(CASES.items()))
              + f" (total {sum(CASES.values())})")
    assert sum(CASES.values()) > 0
