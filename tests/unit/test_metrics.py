"""Tests of washenv.metrics: the paper's equations 14, 19-23 and Tables 3-4."""

from __future__ import annotations

import math

import numpy as np
import pytest

from washenv import metrics as m
from washenv.params import N_LEVELS, TABLE1_LEFT_N, TABLE1_RIGHT_N, PaperIndexParams

P = PaperIndexParams()
LEVELS = list(zip(TABLE1_LEFT_N, TABLE1_RIGHT_N, strict=True))


def _hand_rpm(f_sum: float, p3: float = 0.0) -> float:
    """Eq. 19 evaluated from the printed formula with Table 2's literal numbers."""
    s, c = math.sin(math.radians(55.0)), math.cos(math.radians(55.0))
    a = -f_sum * s - 2 * 250.0 * p3 * s
    b = -f_sum * c - 2 * 250.0 * p3 * c
    num = 5.0 * (67.0 * 9.81 * 0.2 + 10.0 * 9.81 * 0.34 + a * 0.34) - b * 0.34
    den = 10.0 * 0.2 * 0.34 * math.sqrt(5.0**2 + 1.0)
    return math.sqrt(num / den) * 60.0 / (2.0 * math.pi)


# ----------------------------------------------------------------------------- eq. 19


@pytest.mark.parametrize(("level", "fl", "fr", "expected"),
                         [(0, 120.0, 112.0, 119.9), (11, 16.0, 11.0, 144.3)])
def test_omega_walk_paper_hand_evaluation(level, fl, fr, expected):
    assert (TABLE1_LEFT_N[level], TABLE1_RIGHT_N[level]) == (fl, fr)
    hand = _hand_rpm(fl + fr)
    got = m.omega_walk_paper(0.0, fl, fr, P)
    assert hand == pytest.approx(expected, abs=0.3)
    assert got == pytest.approx(expected, abs=0.3)
    assert got == pytest.approx(hand, rel=1e-9)


def test_omega_walk_paper_passive_trajectory_matches_hand():
    t = 0.7
    p3 = 0.1 * math.sin(5.0 * t)
    assert m.omega_walk_paper(t, 55.0, 51.0, P) == pytest.approx(_hand_rpm(106.0, p3), rel=1e-9)


def test_paper_suspension_ab_signs():
    a, b = m.paper_suspension_ab(0.0, 120.0, 112.0, P)
    assert a == pytest.approx(-232.0 * math.sin(math.radians(55)), rel=1e-12)
    assert b == pytest.approx(-232.0 * math.cos(math.radians(55)), rel=1e-12)
    # p3 = 0.1 at 5 t = pi/2: the two passive springs add 2 * 250 * 0.1 = 50 N.
    a2, b2 = m.paper_suspension_ab(math.pi / 10, 0.0, 0.0, P)
    assert a2 == pytest.approx(-50.0 * math.sin(math.radians(55)), rel=1e-12)
    assert b2 == pytest.approx(-50.0 * math.cos(math.radians(55)), rel=1e-12)


def test_eq14_rigid_value():
    w = m.omega_walk(5.0, 9.81, 67.0, 0.2, 0.34, 10.0, 0.2, 0.0, 0.0)
    eq14 = math.sqrt(5.0 * 9.81 * (67.0 * 0.2 / 0.34 + 10.0) / (10.0 * 0.2 * math.sqrt(26.0)))
    assert w == pytest.approx(eq14, rel=1e-12)
    assert w * m.RAD_S_TO_RPM == pytest.approx(147.2, abs=0.3)


def test_omega_walk_paper_decreases_with_commanded_force():
    """n sin(beta) > cos(beta) (n = 5, beta = 55): more force, lower threshold.

    So the J_omega-optimal policy is always the softest level (11)."""
    forces = np.linspace(0.0, 300.0, 31)
    for t in (0.0, 0.3, 1.0):
        w_left = [m.omega_walk_paper(t, f, 50.0, P) for f in forces]
        w_right = [m.omega_walk_paper(t, 50.0, f, P) for f in forces]
        assert np.all(np.diff(w_left) < 0)
        assert np.all(np.diff(w_right) < 0)
        by_level = [m.omega_walk_paper(t, fl, fr, P) for fl, fr in LEVELS]
        assert np.all(np.diff(by_level) > 0)  # Table 1's forces fall with the level
        assert int(np.argmax(by_level)) == N_LEVELS - 1


def test_monotonicity_flips_when_n_sin_beta_below_cos_beta():
    # n = 0.5, beta = 55 deg: 0.41 < 0.57, so eq. 19 rises with the force instead.
    p = PaperIndexParams(friction_n=0.5)
    w = [m.omega_walk_paper(0.0, f, f, p) for f in (0.0, 50.0, 100.0)]
    assert w[0] < w[1] < w[2]


def test_paper_j_omega_unreachable_from_printed_parameters():
    """The paper reports J_omega = 1080.2 rpm, but eq. 19 with Table 2 cannot give it.

    Over all 12 x 12 left/right level combinations and one full period of the passive
    trajectory 0.1 sin(5 t), the threshold never exceeds about 150 rpm (the softest level
    with the springs at p3 = -0.1 m). Even omitting the 2 pi of the rpm conversion
    (omega in rad/s times 60) it stays below about 940 rpm.
    """
    period = 2 * math.pi / P.passive_omega
    ts = np.append(np.linspace(0.0, period, 101), 3 * math.pi / 10)  # p3 = -0.1 at 3 pi/10
    best = max(m.omega_walk_paper(t, fl, fr, P)
               for t in ts for fl in TABLE1_LEFT_N for fr in TABLE1_RIGHT_N)
    assert best < 200.0
    assert best < m.PAPER_J_OMEGA_RPM / 5
    assert best == pytest.approx(_hand_rpm(16.0 + 11.0, -0.1), rel=1e-9)
    assert best == pytest.approx(149.65, abs=0.05)
    assert best * 2 * math.pi < m.PAPER_J_OMEGA_RPM


def test_omega_walk_numerator_non_positive_returns_zero():
    assert m.omega_walk(5.0, 9.81, 67.0, 0.2, 0.34, 10.0, 0.2, -1e6, 0.0) == 0.0
    assert m.omega_walk(0.0, 9.81, 67.0, 0.2, 0.34, 10.0, 0.2, 0.0, 0.0) == 0.0


def test_omega_walk_measured_matches_paper_and_sign_convention():
    geo = m.WalkGeometry(machine_mass=67.0, x1=0.2, x2=0.34, friction_n=5.0,
                         unbalance_mass=10.0, unbalance_radius=0.2)
    a, b = m.paper_suspension_ab(0.4, 86.0, 81.0, P)
    assert m.omega_walk_measured(a, b, geo, 9.81) == pytest.approx(
        m.omega_walk_paper(0.4, 86.0, 81.0, P), rel=1e-12)
    rigid = m.omega_walk_measured(0.0, 0.0, geo, 9.81)
    assert rigid == pytest.approx(147.2, abs=0.3)
    # A enters with its own sign: positive A raises the threshold, positive B lowers it.
    assert m.omega_walk_measured(100.0, 0.0, geo, 9.81) > rigid
    assert m.omega_walk_measured(0.0, 100.0, geo, 9.81) < rigid


@pytest.mark.parametrize("kwargs", [dict(m_d=0.0), dict(m_d=-1.0), dict(r_d=0.0),
                                    dict(r_d=-0.2), dict(x2=0.0), dict(x2=-0.1),
                                    dict(A=math.nan), dict(n=-1.0)])
def test_omega_walk_bad_inputs(kwargs):
    args = dict(n=5.0, g=9.81, machine_mass=67.0, x1=0.2, x2=0.34, m_d=10.0, r_d=0.2,
                A=0.0, B=0.0)
    args.update(kwargs)
    with pytest.raises(ValueError):
        m.omega_walk(**args)


def test_walk_geometry_and_paper_bad_inputs():
    with pytest.raises(ValueError):
        m.WalkGeometry(machine_mass=67.0, x1=0.2, x2=0.0, friction_n=5.0,
                       unbalance_mass=10.0, unbalance_radius=0.2)
    with pytest.raises(ValueError):
        m.paper_suspension_ab(0.0, -1.0, 10.0, P)


# -------------------------------------------------------------------------- eq. 20-21


def test_vibration_j_signed_angles_squared_accelerations():
    assert m.vibration_j((-1.0, 0.0, 0.0), (0.0, 0.0, 0.0)) == -1.0
    assert m.vibration_j((1.0, 2.0, -3.0), (1.0, -2.0, 3.0)) == pytest.approx(0.0 + 14.0)
    assert m.vibration_j((0.0, 0.0, 0.0), (-2.0, 0.0, 0.0)) == 4.0
    with pytest.raises(ValueError):
        m.vibration_j((1.0, 2.0), (0.0, 0.0, 0.0))
    with pytest.raises(ValueError):
        m.vibration_j((1.0, 2.0, math.inf), (0.0, 0.0, 0.0))


def test_gradient_g():
    assert m.gradient_g(30.0, 15.0, 0.3) == pytest.approx(50.0)
    assert m.gradient_g(10.0, 25.0, 0.5) == pytest.approx(-30.0)
    for bad in (0.0, -0.3, math.nan):
        with pytest.raises(ValueError):
            m.gradient_g(1.0, 0.0, bad)


# -------------------------------------------------------------------------- eq. 22-23


def test_j_omega_and_j_v():
    assert m.j_omega([100.0, 120.0, 140.0]) == pytest.approx(120.0)
    assert m.j_v(np.array([-3.0, 1.0, -2.0, 2.0])) == pytest.approx(2.0)
    for f in (m.j_omega, m.j_v):
        with pytest.raises(ValueError):
            f([])
        with pytest.raises(ValueError):
            f([1.0, math.nan])


def test_j_v_per_signal():
    theta = np.array([[1.0, -2.0, 0.0], [-3.0, 2.0, 4.0]])
    alpha = np.array([[0.5, 0.0, -1.0], [-0.5, -6.0, 1.0]])
    out = m.j_v_per_signal(theta, alpha)
    assert tuple(out) == m.SIGNALS == ("theta_x", "theta_y", "theta_z",
                                       "alpha_x", "alpha_y", "alpha_z")
    assert out == pytest.approx({"theta_x": 2.0, "theta_y": 2.0, "theta_z": 2.0,
                                 "alpha_x": 0.5, "alpha_y": 3.0, "alpha_z": 1.0})
    with pytest.raises(ValueError):
        m.j_v_per_signal(theta, alpha[:1])
    with pytest.raises(ValueError):
        m.j_v_per_signal(theta[:, :2], alpha[:, :2])
    with pytest.raises(ValueError):
        m.j_v_per_signal(np.zeros((0, 3)), np.zeros((0, 3)))


# ----------------------------------------------------------------------- Tables 3-4


def test_improvement_percent_example():
    assert m.improvement_percent(0.31, 21.13) == pytest.approx(98.53, abs=0.005)
    with pytest.raises(ValueError):
        m.improvement_percent(0.3, 0.0)


@pytest.mark.parametrize("signal", m.SIGNALS)
def test_table4_from_table3(signal):
    """Table 4 = 100 (1 - c/u) of Table 3, truncated (not rounded) to two decimals.

    All six agree within 0.05 points. alpha_y (0.23/0.95 -> 75.789) and alpha_z
    (0.23/0.57 -> 59.649) would round to 75.79 and 59.65, but the paper prints 75.78 and
    59.64: every entry is reproduced exactly by truncation to two decimals.
    """
    c, u = m.PAPER_TABLE3[signal]
    got = m.improvement_percent(c, u)
    assert got == pytest.approx(m.PAPER_TABLE4[signal], abs=0.05)
    assert math.floor(got * 100 + 1e-9) / 100 == pytest.approx(m.PAPER_TABLE4[signal], abs=1e-9)


def test_paper_constants():
    assert set(m.PAPER_TABLE3) == set(m.PAPER_TABLE4) == set(m.SIGNALS)
    assert m.PAPER_J_OMEGA_RPM == 1080.2
