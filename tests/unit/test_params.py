"""Parameters, presets, overrides, loads and profiles: values and bad input."""

from __future__ import annotations

import pytest

from washenv.loads import LoadSpec, UnbalanceLump
from washenv.params import TABLE1_LEFT_N, TABLE1_RIGHT_N, MachineParams
from washenv.spin_profiles import SpinProfile


def test_table1_levels_are_the_printed_table():
    assert TABLE1_LEFT_N == (120, 105, 95, 86, 76, 65, 55, 39, 28, 21, 18, 16)
    assert TABLE1_RIGHT_N == (112, 105, 90, 81, 72, 61, 51, 39, 28, 19, 13, 11)
    from washenv.plant.damper_drive import DamperBank

    p = MachineParams.from_preset()
    bank = DamperBank(p.damper, p.sim)
    assert [bank.applied((k, k)) for k in (0, 11)] == [(120.0, 112.0), (16.0, 11.0)]
    released = MachineParams.from_preset(overrides={"damper.mode": "released"})
    assert DamperBank(released.damper, released.sim).commanded((0, 0)) == (0.0, 0.0)


def test_realistic_is_the_default_and_fully_resolved():
    p = MachineParams.from_preset()
    assert p.preset == "realistic"
    assert p == MachineParams.from_preset("realistic")
    d = p.to_dict()
    assert d["spring"]["stiffness"] == p.spring.stiffness
    assert len(p.cabinet.principal_inertia()) == 3


def test_nested_and_dotted_overrides_agree():
    a = MachineParams.from_preset(overrides={"cabinet": {"foot_mu": 0.7}})
    b = MachineParams.from_preset(overrides={"cabinet.foot_mu": 0.7})
    assert a == b and a.cabinet.foot_mu == 0.7


@pytest.mark.parametrize(("overrides", "field"), [
    ({"cabinet.mass": -1.0}, "cabinet.mass"),
    ({"tub.mass": 0.0}, "tub.mass"),
    ({"cabinet.foot_mu": 0.0}, "cabinet.foot_mu"),
    ({"cabinet.foot_mu": -0.2}, "cabinet.foot_mu"),
    ({"sim.dt": 0.1}, "sim.dt"),
    ({"damper.mode": "magic"}, "damper.mode"),
    ({"damper.left_forces": [1, 2, 3]}, "damper.left_forces"),
    ({"cabinet.masss": 3.0}, "cabinet.masss"),
    ({"nonsense": 1}, "nonsense"),
    ({"sim.solver_iterations": 3}, "sim.solver_iterations"),
])
def test_bad_parameters_name_the_field(overrides, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        MachineParams.from_preset(overrides=overrides)


def test_unknown_key_in_yaml_override_file(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("spring:\n  stiffnes: 1000\n")
    with pytest.raises(ValueError, match=r"spring\.stiffnes.*allowed"):
        MachineParams.from_yaml(f)
    with pytest.raises(ValueError, match="no such file"):
        MachineParams.from_yaml(tmp_path / "missing.yaml")


def test_unknown_preset():
    with pytest.raises(ValueError, match=r"preset = 'nope'.*realistic"):
        MachineParams.from_preset("nope")


def test_profile_ramp_and_breakpoints():
    p = SpinProfile.ramp()
    assert (p.rpm_at(0.0), p.rpm_at(30.0), p.rpm_at(60.0), p.rpm_at(99.0)) == (200, 550, 900, 900)
    s = SpinProfile.stepped([(400, 10), (900, 5)], ramp_time=5.0)
    assert s.rpm_at(5.0) == 400 and s.rpm_at(15.0) == 400 and s.rpm_at(20.0) == 900
    assert s.duration == 25.0
    assert SpinProfile.from_spec({"ramp": {"end_rpm": 1000, "duration": 30}}).rpm_at(30) == 1000


@pytest.mark.parametrize(("bps", "match"), [
    (((0, 200), (0, 900)), "strictly increasing"),
    (((0, 200), (10, 1500)), r"rpm = 1500.*\[0, 1400"),
    (((1, 200), (10, 900)), "must be 0"),
    (((0, -5), (10, 900)), "rpm"),
    (((0, 200),), "at least 2"),
])
def test_bad_profiles(bps, match):
    with pytest.raises(ValueError, match=match):
        SpinProfile(bps)


def test_bad_loads_name_the_field():
    with pytest.raises(ValueError, match="lump.mass"):
        UnbalanceLump(mass=-0.5)
    with pytest.raises(ValueError, match="lump.axial"):
        UnbalanceLump(axial=1.5)
    with pytest.raises(ValueError, match="load.laundry_mass"):
        LoadSpec(laundry_mass=-1)
    with pytest.raises(ValueError, match="load.lumps"):
        LoadSpec(lumps=())
    with pytest.raises(ValueError, match="unknown key"):
        LoadSpec.from_dict({"laundry": 3})
    spec = LoadSpec.from_dict({"laundry_mass": 3, "lumps": [{"mass": 0.4, "axial": 0.5}]})
    assert spec.lumps[0].mass == 0.4 and LoadSpec.from_dict(spec.to_dict()) == spec


def test_static_unbalance_of_opposed_lumps_cancels():
    one = LoadSpec(lumps=(UnbalanceLump(mass=0.5, radius=0.2),))
    opposed = LoadSpec(lumps=(UnbalanceLump(mass=0.5, radius=0.2, axial=0.4, angle_deg=0),
                              UnbalanceLump(mass=0.5, radius=0.2, axial=-0.4, angle_deg=180)))
    assert one.unbalance_moment() == pytest.approx(0.1)
    assert opposed.unbalance_moment() == pytest.approx(0.0, abs=1e-12)
    assert opposed.unbalance_mass == pytest.approx(1.0)
