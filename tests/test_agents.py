"""Policies: the Table 1 rule's bins, the baselines, the registry's errors."""

from __future__ import annotations

import numpy as np
import pytest

from agents.base import PolicyContext
from agents.baselines import ResonanceSwitch, resonance_band_rpm
from agents.registry import make_policy
from agents.rule import GradientRule, table1_level
from washenv.envs.spin_cycle_v0 import SIGNAL_SCALES
from washenv.params import MachineParams
from washenv.plant.linear import plant_modes


@pytest.mark.parametrize("level", range(12))
def test_every_table1_bin_and_both_edges(level):
    lo, hi = 50.0 * level, 50.0 * (level + 1)
    assert table1_level(lo) == level  # lower edge belongs to the bin
    assert table1_level(lo + 25.0) == level
    assert table1_level(np.nextafter(hi, 0)) == level  # just below the upper edge
    if level < 11:
        assert table1_level(hi) == level + 1


def test_table1_clamps_negative_and_huge_gradients():
    assert table1_level(-1e-9) == 0 and table1_level(-1e9) == 0
    assert table1_level(600.0) == 11 and table1_level(1e12) == 11
    assert table1_level(0.07, bin_width=0.05) == 1  # a calibrated variant
    with pytest.raises(ValueError, match="bin_width"):
        table1_level(1.0, bin_width=0.0)
    with pytest.raises(ValueError, match="NaN"):
        table1_level(float("nan"))


def _context(names, per_side=False):
    return PolicyContext(tuple(names), dict(SIGNAL_SCALES), MachineParams(), 0.3, 0.6, per_side)


def test_rule_computes_g_from_the_observation_alone():
    names = [f"{s}[t-1]" for s in SIGNAL_SCALES] + list(SIGNAL_SCALES) + ["drum_rpm"]
    rule = GradientRule()
    rule.reset(0, _context(names))
    obs = np.zeros(len(names), dtype=np.float32)
    # theta_x rises from 0 to 60 deg over one 0.3 s sample: J rises by 60, G = 200.
    obs[6] = 60.0 / SIGNAL_SCALES["theta_x"]
    assert rule.gradient(obs) == pytest.approx(200.0)
    assert rule.act(obs, {}) == 4
    obs[6] = -obs[6]  # J falls: G < 0 -> level 0
    assert rule.act(obs, {}) == 0


def test_resonance_band_comes_from_the_plants_modes():
    params = MachineParams()
    lo, hi = resonance_band_rpm(params, 0.0)
    from washenv.loads import LoadSpec
    from washenv.plant import Plant
    from washenv.profiles import SpinProfile

    plant = Plant(params, LoadSpec(), SpinProfile.constant(0.0, 1.0))
    f = plant_modes(plant).frequencies_hz
    plant.close()
    assert lo == pytest.approx(60 * f.min()) and hi == pytest.approx(60 * f.max())
    assert 150 < lo < hi < 500
    pol = ResonanceSwitch(margin=0.0)
    pol.reset(0, _context(["drum_rpm"]))
    levels = [pol.act(np.array([rpm / 1000.0], dtype=np.float32), {})
              for rpm in (100, 110, lo + 5, hi - 5, 700, 705)]
    assert levels[2] == 0 and levels[-1] == 11


def test_registry_names_and_errors(tmp_path):
    assert make_policy("uncontrolled").name == "uncontrolled"
    assert make_policy("fixed:7").name == "fixed:7"
    assert make_policy("rule:bin=0.1").bin_width == pytest.approx(0.1)
    for bad, match in (("dance", "unknown"), ("fixed:12", r"0\.\.11|\[0, 11\]"),
                       ("rule:width=3", "bin="), ("ppo:nowhere/model.zip", "does not exist")):
        with pytest.raises(ValueError, match=match):
            make_policy(bad)
    fake = tmp_path / "model.zip"
    fake.write_bytes(b"PK\x05\x06" + b"\x00" * 18)
    with pytest.raises(ValueError, match="trust-model"):
        make_policy(f"ppo:{fake}")
