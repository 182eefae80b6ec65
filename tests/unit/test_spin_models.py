"""SpinControl's models without the plant: water extraction, the wet laundry's lumps,
static and couple unbalance, redistribution, the set-point drive."""

from __future__ import annotations

import math

import numpy as np
import pytest

from washenv.envs.spin_control.control_config import SET_POINTS_RPM, DrumDrive, drum_commands
from washenv.envs.spin_control.interface import DOWN, HOLD, RUN, TUMBLE, UP, DrumCommand
from washenv.laundry import (
    ExtractionParams,
    Laundry,
    RedistributionParams,
    equilibrium_rmc,
    g_level,
)
from washenv.laundry.wet_laundry import extract
from washenv.loads.wet import WetLoad, WetLump

P = ExtractionParams()


@pytest.mark.parametrize("rpm, lo, hi", [(1000, 0.50, 0.60), (1600, 0.44, 0.49)])
def test_the_equilibrium_rmc_meets_its_reference_points(rpm, lo, hi):
    """Manufacturer figures: 50-60 % at 1,000 rpm, 44-49 % at 1,600 rpm (0.24 m drum)."""
    assert lo <= equilibrium_rmc(g_level(rpm, 0.24), P) <= hi


def test_the_rmc_approaches_its_equilibrium_first_order_and_never_passes_the_limit():
    g = g_level(1400, 0.24)
    eq = equilibrium_rmc(g, P)
    rmc = 1.2
    after = extract(rmc, g, P.tau_s, P)  # one time constant: 1/e of the way left
    assert after - eq == pytest.approx((rmc - eq) / math.e, rel=1e-12)
    for rpm in (0, 93, 400, 1400, 1e6):  # any speed, any time
        eq = equilibrium_rmc(g_level(rpm, 0.24), P)
        assert eq >= P.rmc_limit
        assert extract(1.0, g_level(rpm, 0.24), 1e9, P) >= P.rmc_limit
    assert extract(0.4, g_level(200, 0.24), 10.0, P) == 0.4  # water never comes back


def _load(*lumps: WetLump) -> WetLoad:
    return WetLoad(4.0, 1.0, lumps or (WetLump(0.4, 0.2, 0.3, 30.0),))


def test_the_plant_carries_the_lumps_where_they_lie_and_the_total_wet_mass():
    lumps = (WetLump(0.4, 0.2, 0.3, 30.0), WetLump(0.25, 0.23, -0.6, 250.0))
    laundry = Laundry(_load(*lumps), P, RedistributionParams())
    spread, carried = laundry.rotating()
    assert spread + sum(lp.mass for lp in carried) == pytest.approx(laundry.wet_mass, rel=1e-12)
    for lp, wet in zip(lumps, carried, strict=True):
        assert (wet.mass, wet.radius, wet.axial, wet.angle_deg) == (
            pytest.approx(lp.dry_mass * 2.0), lp.radius, lp.axial, lp.angle_deg)


def test_a_couple_has_no_static_unbalance_and_dominates():
    """Two equal lumps at the drum's ends on opposite sides: static 0, couple 2 m r a."""
    couple = WetLoad(4.0, 1.0, (WetLump(0.4, 0.22, -0.8, 10.0), WetLump(0.4, 0.22, 0.8, 190.0)))
    assert couple.unbalance_moment() == pytest.approx(0.0, abs=1e-12)
    assert couple.couple_moment() == pytest.approx(2 * 0.8 * 0.22 * 0.8)
    assert couple.couple_dominated
    same_side = WetLoad(4.0, 1.0, (WetLump(0.4, 0.22, -0.8, 10.0),
                                   WetLump(0.4, 0.22, 0.8, 10.0)))
    assert same_side.couple_moment() == pytest.approx(0.0, abs=1e-12)
    assert not same_side.couple_dominated
    laundry = Laundry(couple, P, RedistributionParams())
    assert laundry.couple_kgm() == pytest.approx(couple.couple_moment())
    assert laundry.unbalance_kgm() == pytest.approx(0.0, abs=1e-12)


def test_extraction_lightens_the_laundry_and_lumps_dry_at_their_own_rate():
    slow = WetLump(0.4, 0.22, 0.0, 0.0, release=0.5)
    laundry = Laundry(_load(slow), P, RedistributionParams())
    wet0, u0 = laundry.wet_mass, laundry.unbalance_kgm()
    removed = laundry.extract(20.0, g_level(1200, 0.24))
    assert removed > 0 and laundry.wet_mass == pytest.approx(wet0 - removed, rel=1e-12)
    assert laundry.lumps[0].rmc > laundry.spread.rmc  # the slow lump keeps its water longer
    assert laundry.unbalance_kgm() < u0


def test_redistribution_is_seeded_bounded_and_conserves_dry_mass_and_water():
    outcomes = []
    for seed in (3, 3, 4):
        laundry = Laundry(_load(), P, RedistributionParams())
        dry, water = laundry.dry_mass, laundry.water_kg
        laundry.tumble()
        assert laundry.lumps == [] and laundry.unbalance_kgm() == 0.0
        # Floats even with no lumps: episodes.csv writes '0.0', as a resume reads it back.
        assert repr(laundry.unbalance_kgm()) == repr(laundry.couple_kgm()) == "0.0"
        assert laundry.wet_mass == pytest.approx(dry + water)  # the lumps are still there
        laundry.replaster(np.random.default_rng(seed))
        assert laundry.dry_mass == pytest.approx(dry) and laundry.water_kg == pytest.approx(water)
        lump = laundry.lumps[0]
        assert 0 < lump.dry <= 3.0 and -0.8 <= lump.axial <= 0.8 and 0 <= lump.angle_deg < 360
        outcomes.append((lump.dry, lump.axial, lump.angle_deg))
    assert outcomes[0] == outcomes[1] != outcomes[2]
    ratios = []
    for seed in range(400):
        laundry = Laundry(_load(), P, RedistributionParams())
        laundry.tumble()
        laundry.replaster(np.random.default_rng(seed))
        ratios.append(laundry.lumps[0].dry / 0.4)
    assert np.median(ratios) == pytest.approx(0.55, rel=0.1)
    assert min(ratios) >= 0.05 - 1e-12 and max(ratios) <= 1.6 + 1e-12


def test_a_set_point_is_reached_at_the_drives_rates_and_hold_stops_the_ramp():
    drive = DrumDrive()
    d = DrumCommand(drive, 0.3)
    assert d.names == drum_commands(drive) and d.names[0] == "hold"
    assert d.names[1:-1] == tuple(f"to:{v:g}" for v in SET_POINTS_RPM)
    to = {v: i + 1 for i, v in enumerate(SET_POINTS_RPM)}
    speeds = [d.step(to[1400.0]).rpm_end for _ in range(150)]
    # 93 -> 1400 rpm at 30 rpm/s, 9 rpm a step of 0.3 s: the top in step 146, then held.
    assert speeds[0] == pytest.approx(93.0 + 9.0)
    assert np.diff(speeds[:145]) == pytest.approx(9.0)
    assert speeds.index(1400.0) + 1 == math.ceil((1400.0 - 93.0) / 9.0) == 146
    assert set(speeds[145:]) == {1400.0}
    d.reset()
    for _ in range(60):
        d.step(to[1400.0])
    d.step(HOLD)
    held = d.commanded
    assert d.set_point == held and d.step(HOLD).rpm_end == held  # hold stops where it is
    seg = d.step(to[200.0])  # down at 60 rpm/s, not below the set-point
    assert seg.rpm_end == pytest.approx(held - 18.0)
    for _ in range(40):
        seg = d.step(to[200.0])
    assert d.commanded == 200.0 and d.set_point == 200.0


def test_the_drum_command_runs_a_redistribution_by_itself():
    drive = DrumDrive()
    d = DrumCommand(drive, 0.3)
    d.step(d.redistribute)
    assert d.allowed == (True,) + (False,) * (len(d.names) - 1)  # only "hold" applies now
    modes, started, replastered = [], 0, 0
    for _ in range(40):
        seg = d.step(len(d.names) - 2)  # a set-point: ignored while it runs
        modes.append(d.mode)
        started += seg.tumble_started
        replastered += seg.replastered
        if d.mode == RUN:
            break
    assert modes[0] in (DOWN, TUMBLE) and TUMBLE in modes and UP in modes and d.mode == RUN
    assert started == replastered == 1 and d.redistributions == 1
    assert d.commanded == d.set_point == 93.0 and all(d.allowed)
    tumbling = modes.count(TUMBLE)
    assert tumbling * 0.3 == pytest.approx(drive.tumble_s, abs=0.3)
    with pytest.raises(ValueError, match="drum command"):
        d.step(len(d.names))


def test_an_unknown_set_point_names_the_field_and_the_allowed_speeds():
    with pytest.raises(ValueError, match=r"cap = 750 rpm: not a set-point .*93, 200"):
        DrumDrive().set_point_index(750.0, "cap")
    with pytest.raises(ValueError, match="set_points_rpm"):
        DrumDrive(set_points_rpm=(93.0, 500.0, 400.0))
    with pytest.raises(ValueError, match="set_points_rpm"):
        DrumDrive(set_points_rpm=(100.0, 500.0))  # must start at the plateau


@pytest.mark.parametrize("field, value", [
    ("drive", {"accel_rpm_s": 0.0}), ("drive", {"set_points_rpm": [93, 2000]}),
    ("drive", {"plateau_rpm": 40.0}), ("water", {"rmc_limit": 2.0}),
    ("water", {"tau_s": -1.0}), ("redistribution", {"sigma": -0.1}),
    ("budget_s", 1.0), ("budget_s", 90.1), ("drive", {"colour": 1.0}),
    ("max_slip_mm", 80.0), ("max_slip_mm", 0.0)])
def test_bad_parameters_name_the_field(field, value):
    from washenv.envs.spin_control.control_config import resolve_config

    key = next(iter(value)) if isinstance(value, dict) else field
    with pytest.raises(ValueError, match=key):
        resolve_config({field: value})
