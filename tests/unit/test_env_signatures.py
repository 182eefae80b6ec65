"""The envs' constructors name every argument they take (Gymnasium MuJoCo style), the
same names their configs resolve, each listed in the docstring's Arguments section."""

from __future__ import annotations

import inspect
import re

import pytest

from washenv.envs.core.env_arguments import RUN_ARGUMENTS
from washenv.envs.spin_control import control_config
from washenv.envs.spin_control_v1 import SpinControlEnv
from washenv.envs.spin_cycle import cycle_config
from washenv.envs.spin_cycle_v0 import SpinCycleEnv

CASES = [(SpinCycleEnv, cycle_config.ARGUMENTS),
         (SpinControlEnv, (*control_config.CONFIG_FIELDS, *RUN_ARGUMENTS))]


@pytest.mark.parametrize("env_cls,allowed", CASES, ids=["SpinCycle-v0", "SpinControl-v1"])
def test_the_constructor_names_exactly_the_resolved_arguments(env_cls, allowed):
    params = inspect.signature(env_cls.__init__).parameters
    named = [n for n, p in params.items() if p.kind is p.KEYWORD_ONLY]
    assert sorted(named) == sorted(allowed)
    assert [n for n, p in params.items() if p.kind is p.VAR_KEYWORD] == ["unknown"]
    section = env_cls.__doc__.split("## Arguments", 1)[1].split("## ", 1)[0]
    listed = re.findall(r"^\s*- ``(\w+)``", section, flags=re.M)
    assert sorted(listed) == sorted(allowed)


@pytest.mark.parametrize("env_cls", [SpinCycleEnv, SpinControlEnv])
def test_a_misspelt_argument_is_refused_with_the_closest_name(env_cls):
    with pytest.raises(TypeError, match=r"'histroy': did you mean 'history'\?"):
        env_cls(histroy=3)


@pytest.mark.parametrize("kwargs,message", [
    ({"history": 0}, r"^history = 0: must be an integer in \[1, 64\]$"),
    ({"render_mode": "human3d"}, r"^render_mode = 'human3d': must be one of \[.*'rgb_array'"),
    ({"step_loop": "fast"}, r"^step_loop = 'fast': must be one of \['compiled', 'python'\]$"),
])
@pytest.mark.parametrize("env_cls", [SpinCycleEnv, SpinControlEnv])
def test_both_envs_refuse_a_shared_argument_in_the_same_words(env_cls, kwargs, message):
    # One resolver (envs.core.env_arguments) splits off the run arguments and checks the
    # fields both configs have, so a bad value reads the same whichever task got it.
    with pytest.raises(ValueError, match=message):
        env_cls(**kwargs)
