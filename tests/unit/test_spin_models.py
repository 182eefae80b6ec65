"""SpinControl's models without the plant: water extraction, the wet laundry's slots,
redistribution, the drum command."""

from __future__ import annotations

import math

import numpy as np
import pytest

from washenv.envs.spin_control.control_config import DrumDrive
from washenv.envs.spin_control.drum import DOWN, RUN, TUMBLE, UP, DrumCommand
from washenv.loads.wet import WetLoad, WetLump
from washenv.spin import ExtractionParams, Laundry, RedistributionParams, equilibrium_rmc, g_level
from washenv.spin.laundry import SLOT_ANGLES_DEG, SLOT_PLANES, SLOT_RADIUS
from washenv.spin.water import extract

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


def test_the_slots_keep_each_planes_first_moment_and_the_total_mass():
    lumps = (WetLump(0.4, 0.2, 0.3, 30.0), WetLump(0.25, 0.23, -0.6, 250.0))
    laundry = Laundry(_load(*lumps), P, RedistributionParams())
    spread, slots = laundry.slots()
    assert spread + sum(slots) == pytest.approx(laundry.wet_mass, rel=1e-12)
    na = len(SLOT_ANGLES_DEG)
    for plane in (0, 1):
        got = sum(m * SLOT_RADIUS * np.exp(1j * math.radians(a))
                  for m, a in zip(slots[plane * na:(plane + 1) * na], SLOT_ANGLES_DEG,
                                  strict=True))
        want = 0
        for lp in lumps:
            front = (lp.axial - SLOT_PLANES[0]) / (SLOT_PLANES[1] - SLOT_PLANES[0])
            w = front if plane else 1 - front
            want += w * lp.dry_mass * 2.0 * lp.radius * np.exp(1j * math.radians(lp.angle_deg))
        assert abs(got - want) < 1e-3 * abs(want) + 1e-6  # the 0.1 g floor of empty slots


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


def test_the_drum_command_ramps_and_runs_a_redistribution_by_itself():
    drive = DrumDrive()
    d = DrumCommand(drive, 0.3)
    seg = d.step(1)
    assert (seg.rpm_start, seg.rpm_end) == (93.0, pytest.approx(93.0 + 9.0))
    d.step(2)
    d.step(2)
    assert d.target == 93.0  # slower stops at the plateau
    assert d.allowed == (True, True, False, True)
    d.step(3)  # redistribute
    modes, started, replastered = [], 0, 0
    for _ in range(40):
        seg = d.step(1)  # ignored while it runs
        modes.append(d.mode)
        started += seg.tumble_started
        replastered += seg.replastered
        if d.mode == RUN:
            break
    assert modes[0] in (DOWN, TUMBLE) and TUMBLE in modes and UP in modes and d.mode == RUN
    assert started == replastered == 1 and d.redistributions == 1 and d.target == 93.0
    tumbling = modes.count(TUMBLE)
    assert tumbling * 0.3 == pytest.approx(drive.tumble_s, abs=0.3)
    with pytest.raises(ValueError, match="drum command"):
        d.step(4)


@pytest.mark.parametrize("field, value", [
    ("drive", {"accel_rpm_s": 0.0}), ("drive", {"max_rpm": 2000.0}),
    ("drive", {"plateau_rpm": 40.0}), ("water", {"rmc_limit": 2.0}),
    ("water", {"tau_s": -1.0}), ("redistribution", {"sigma": -0.1}),
    ("budget_s", 1.0), ("budget_s", 90.1), ("drive", {"colour": 1.0})])
def test_bad_parameters_name_the_field(field, value):
    from washenv.envs.spin_control.control_config import resolve_config

    key = next(iter(value)) if isinstance(value, dict) else field
    with pytest.raises(ValueError, match=key):
        resolve_config({field: value})
