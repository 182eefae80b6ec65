"""The metrics of Yalcin & Erol (2015) as pure functions (floats and numpy, no state).

Shared by the environment (per-step info and reward) and the evaluation harness.
Equation numbers are the paper's; ``shared/design/paper-notes.md`` gives them in order.

* Eq. 12-14, the rigid machine's walking threshold: the drum speed at which the
  unbalance force (load ``m_d`` at radius ``r_d``) overcomes the friction ``n`` of the
  front feet, with cabinet mass ``M_c`` at depth ``x1`` and load at depth ``x2``,
  made independent of the load angle by its worst case ``tan(alpha) = -1/n`` (eq. 13):
  ``omega^2 = n g (M_c x1/x2 + m_d) / (m_d r_d sqrt(1 + n^2))`` (eq. 14).
* Eq. 15-19, the same with a suspension: the vertical and lateral unbalance forces lose
  the suspension parts ``A`` (vertical) and ``B`` (lateral), and
  ``omega^2 = (n (M_c g x1 + m_d g x2 + A x2) - B x2) / (m_d r_d x2 sqrt(n^2 + 1))``
  (eq. 19; :func:`omega_walk`). The paper evaluates it with each semi-active element's
  ``k p + b dp/dt`` set to its commanded maximum force (Table 1), the passive springs'
  ``p3 = p4 = 0.1 sin(5 t)`` m and every ``beta = 55`` deg (:func:`paper_suspension_ab`,
  :func:`omega_walk_paper`); :func:`omega_walk_measured` feeds it the simulated
  suspension's actual forces instead.
* Eq. 20, the vibration function ``J = alpha_x^2 + alpha_y^2 + alpha_z^2 + theta_x +
  theta_y + theta_z`` (angles in deg, signed; angular accelerations in deg/s^2, squared).
* Eq. 21, its gradient ``G = (J(t) - J(t - T_s)) / T_s``, which picks the level (Table 1).
* Eq. 22, ``J_omega``: the mean of omega_walk over the run (rpm; higher = better).
* Eq. 23, ``J_v``: the mean of ``|K|`` for each signal K (lower = better); Tables 3-4.

Where the paper does not add up: eq. 19 with Table 2's numbers gives about 120 rpm at
level 0 to 144 rpm at level 11 (the rigid eq. 14 gives 147 rpm), and no more than
about 150 rpm anywhere in the passive trajectory's period, so the reported
``J_omega = 1080.2`` rpm cannot come from the printed formulas and parameters (even
forgetting the 2 pi of the rpm conversion gives at most about 940). Because
``n sin(beta) > cos(beta)`` for n = 5 and beta = 55 deg, eq. 19 decreases as the
commanded force grows, so a policy that maximises J_omega always picks the softest
level. The suspension forces are internal between tub and cabinet, yet eq. 15-19 subtract
them from the load reaching the feet; ``n = 5`` is no real foot friction coefficient and
k3 = k4 = 250 N/m could not hold a tub. J adds signed degrees to squared deg/s^2, so a
tilt one way lowers J, and G's Table 1 intervals (0-600) say nothing for G < 0 or
G >= 600. Table 4 is Table 3's ``100 (1 - c/u)`` truncated (not rounded) to two decimals.
These functions implement the equations as printed and do not tune anything to the
paper's numbers; :data:`PAPER_TABLE3`, :data:`PAPER_TABLE4` and
:data:`PAPER_J_OMEGA_RPM` are the printed results, to be reported beside ours.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from washenv.params import PaperIndexParams

__all__ = [
    "PAPER_J_OMEGA_RPM",
    "PAPER_TABLE3",
    "PAPER_TABLE4",
    "RAD_S_TO_RPM",
    "REFERENCE_IMU_PERIOD",
    "SIGNALS",
    "WalkGeometry",
    "gradient_g",
    "improvement_percent",
    "j_omega",
    "j_v",
    "j_v_per_signal",
    "omega_walk",
    "omega_walk_measured",
    "omega_walk_paper",
    "paper_suspension_ab",
    "vibration_j",
]

RAD_S_TO_RPM = 60.0 / (2.0 * math.pi)

#: The host period (s) of the reference measurement chain: the paper's 300 ms. Every
#: reported J_v, J_omega and G is computed from the IMU read at this period, whatever
#: period the policy reads it at, so policies in different timings compare on one chain.
REFERENCE_IMU_PERIOD = 0.3

#: The six signals of eq. 23 and Tables 3-4, in the paper's order.
SIGNALS: tuple[str, ...] = ("theta_x", "theta_y", "theta_z", "alpha_x", "alpha_y", "alpha_z")

#: Table 3: J_v as printed, signal -> (controlled, uncontrolled); deg and deg/s^2.
PAPER_TABLE3: dict[str, tuple[float, float]] = {
    "theta_x": (0.31, 21.13),
    "theta_y": (0.23, 19.36),
    "theta_z": (1.29, 2.11),
    "alpha_x": (0.29, 0.53),
    "alpha_y": (0.23, 0.95),
    "alpha_z": (0.23, 0.57),
}

#: Table 4: improvement of J_v (%) as printed.
PAPER_TABLE4: dict[str, float] = {
    "theta_x": 98.53,
    "theta_y": 98.81,
    "theta_z": 38.86,
    "alpha_x": 45.28,
    "alpha_y": 75.78,
    "alpha_z": 59.64,
}

#: J_omega of the controlled run as printed (rpm). Not reachable from eq. 19 and Table 2.
PAPER_J_OMEGA_RPM = 1080.2


def _finite(name: str, value: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a finite number") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} = {value!r}: must be a finite number")
    return v


def _positive(name: str, value: Any) -> float:
    v = _finite(name, value)
    if v <= 0:
        raise ValueError(f"{name} = {value!r}: must be > 0")
    return v


def _non_negative(name: str, value: Any) -> float:
    v = _finite(name, value)
    if v < 0:
        raise ValueError(f"{name} = {value!r}: must be >= 0")
    return v


def _finite_array(name: str, values: Any) -> np.ndarray:
    try:
        a = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be an array of numbers") from None
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: must hold only finite numbers")
    return a


# --------------------------------------------------------------------------- eq. 20-21


def vibration_j(theta_deg: Any, alpha_dps2: Any) -> float:
    """Eq. 20: ``J = alpha_x^2 + alpha_y^2 + alpha_z^2 + theta_x + theta_y + theta_z``.

    ``theta_deg`` is the 3-axis angular position (deg) and ``alpha_dps2`` the 3-axis
    angular acceleration (deg/s^2). Exactly as printed: the accelerations are squared but
    the angles enter *signed* (not squared, not absolute), so a negative tilt lowers J;
    e.g. ``vibration_j((-1, 0, 0), (0, 0, 0)) == -1``.
    """
    th = _finite_array("theta_deg", theta_deg)
    al = _finite_array("alpha_dps2", alpha_dps2)
    if th.shape != (3,) or al.shape != (3,):
        raise ValueError(f"theta_deg and alpha_dps2: must be 3 numbers each, got shapes "
                         f"{th.shape} and {al.shape}")
    return float(np.sum(al * al) + np.sum(th))


def gradient_g(j_now: float, j_prev: float, period: float) -> float:
    """Eq. 21: ``G = (J(t) - J(t - T_s)) / T_s``; ``period`` is T_s in seconds (> 0)."""
    jn = _finite("j_now", j_now)
    jp = _finite("j_prev", j_prev)
    ts = _positive("period", period)
    return (jn - jp) / ts


# --------------------------------------------------------------------------- eq. 14, 19


def omega_walk(n: float, g: float, machine_mass: float, x1: float, x2: float,
               m_d: float, r_d: float, A: float, B: float) -> float:
    """Eq. 19, the walking threshold in rad/s, in its general form.

    ``omega^2 = (n (M_c g x1 + m_d g x2 + A x2) - B x2) / (m_d r_d x2 sqrt(n^2 + 1))``

    with friction coefficient ``n``, cabinet mass ``machine_mass`` (M_c) at depth ``x1``,
    unbalance ``m_d`` (kg) at radius ``r_d`` (m) and depth ``x2``, and ``A``, ``B`` (N) the
    suspension parts of the vertical and lateral unbalance force, with the sign they have
    in eq. 15-19 (the paper's commanded elements give negative A and B). With
    ``A = B = 0`` this is the rigid machine's eq. 14,
    ``omega^2 = n g (M_c x1/x2 + m_d) / (m_d r_d sqrt(1 + n^2))``.

    If the numerator is <= 0 the friction cannot hold the machine even at rest, i.e. it
    walks at any speed: the threshold is then 0.0 (not NaN). Raises ValueError for
    non-positive ``m_d``, ``r_d`` or ``x2``, negative ``n``, ``g``, ``machine_mass`` or
    ``x1``, and non-finite inputs.
    """
    n = _non_negative("n", n)
    g = _non_negative("g", g)
    mc = _non_negative("machine_mass", machine_mass)
    x1 = _non_negative("x1", x1)
    x2 = _positive("x2", x2)
    m_d = _positive("m_d", m_d)
    r_d = _positive("r_d", r_d)
    a = _finite("A", A)
    b = _finite("B", B)
    numerator = n * (mc * g * x1 + m_d * g * x2 + a * x2) - b * x2
    if numerator <= 0.0:
        return 0.0
    denominator = m_d * r_d * x2 * math.sqrt(n * n + 1.0)
    return math.sqrt(numerator / denominator)


def paper_suspension_ab(t: float, force_left: float, force_right: float,
                        p: PaperIndexParams) -> tuple[float, float]:
    """The paper's A and B of eq. 15-19 (N), with their minus signs.

    Each semi-active element's ``k_i p_i + b_i dp_i/dt`` (i = 1, 2) is taken equal to its
    commanded maximum force (``force_left``, ``force_right``, N, >= 0), the passive
    springs' displacement is ``p3 = p4 = passive_amplitude * sin(passive_omega * t)`` with
    stiffness ``k3 = k4 = passive_stiffness``, and every ``beta_i = beta_deg``:

    ``A = -(F_L + F_R) sin(beta) - (k3 p3 + k4 p4) sin(beta)``
    ``B = -(F_L + F_R) cos(beta) - (k3 p3 + k4 p4) cos(beta)``
    """
    t = _finite("t", t)
    fl = _non_negative("force_left", force_left)
    fr = _non_negative("force_right", force_right)
    beta = math.radians(p.beta_deg)
    p3 = p.passive_amplitude * math.sin(p.passive_omega * t)
    total = fl + fr + 2.0 * p.passive_stiffness * p3
    return -total * math.sin(beta), -total * math.cos(beta)


def omega_walk_paper(t: float, force_left: float, force_right: float,
                     p: PaperIndexParams, g: float = 9.81) -> float:
    """Eq. 19 with Table 2's numbers and :func:`paper_suspension_ab`'s A, B; in rpm.

    This is the paper's walking index of a level (``force_left``, ``force_right`` from
    Table 1) at time ``t`` (s) of the passive trajectory. With the defaults it gives about
    119.9 rpm at level 0 and 144.3 rpm at level 11 at t = 0, far below the reported
    J_omega of 1080.2 rpm (see the module docstring).
    """
    a, b = paper_suspension_ab(t, force_left, force_right, p)
    w = omega_walk(p.friction_n, g, p.machine_mass, p.x1, p.x2, p.unbalance_mass,
                   p.unbalance_radius, a, b)
    return w * RAD_S_TO_RPM


@dataclass(frozen=True)
class WalkGeometry:
    """The simulated machine's inputs of eq. 19 (SI units).

    ``machine_mass`` is the cabinet mass M_c (kg) that the feet carry besides the load;
    ``x1`` and ``x2`` are the depths (m, along the drum axis x) of the cabinet's centre of
    mass and of the unbalance, both measured from the back feet (the paper's convention,
    under which walking starts at the front feet when x1 < d/2 < x2); ``friction_n`` is the
    foot-floor friction coefficient; ``unbalance_mass`` (kg) and ``unbalance_radius`` (m)
    are m_d and r_d.
    """

    machine_mass: float
    x1: float
    x2: float
    friction_n: float
    unbalance_mass: float
    unbalance_radius: float

    def __post_init__(self) -> None:
        _non_negative("WalkGeometry.machine_mass", self.machine_mass)
        _non_negative("WalkGeometry.x1", self.x1)
        _positive("WalkGeometry.x2", self.x2)
        _non_negative("WalkGeometry.friction_n", self.friction_n)
        _positive("WalkGeometry.unbalance_mass", self.unbalance_mass)
        _positive("WalkGeometry.unbalance_radius", self.unbalance_radius)


def omega_walk_measured(vertical_force: float, lateral_force: float,
                        geometry: WalkGeometry, g: float) -> float:
    """Eq. 19 with the simulated suspension's actual forces as A and B; in rpm.

    Sign convention: ``vertical_force`` is A and ``lateral_force`` is B exactly as they
    enter eq. 18-19 (no sign is flipped here), i.e. the suspension's signed contribution
    to the vertical (+z) and lateral (+y) force N_z, N_y of eq. 15-16. In the paper an
    element carrying a positive (compressive, load-bearing) force F at angle beta gives
    ``A = -F sin(beta)`` and ``B = -F cos(beta)``; the caller, which computes the forces
    from the plant, must pass them with that sign. Returns 0.0 where eq. 19's numerator
    is <= 0 (the machine walks at any speed).
    """
    w = omega_walk(geometry.friction_n, g, geometry.machine_mass, geometry.x1, geometry.x2,
                   geometry.unbalance_mass, geometry.unbalance_radius,
                   vertical_force, lateral_force)
    return w * RAD_S_TO_RPM


# --------------------------------------------------------------------------- eq. 22-23


def j_omega(omega_walk_rpm_samples: Any) -> float:
    """Eq. 22: ``J_omega = (1/N) sum_i omega_walk,i``, the mean threshold (rpm)."""
    a = _finite_array("omega_walk_rpm_samples", omega_walk_rpm_samples).ravel()
    if a.size == 0:
        raise ValueError("omega_walk_rpm_samples: must hold at least one sample")
    return float(np.mean(a))


def j_v(signal_samples: Any) -> float:
    """Eq. 23: ``J_v = (1/N) sum_i |K_i|``, the mean magnitude of one signal's samples."""
    a = _finite_array("signal_samples", signal_samples).ravel()
    if a.size == 0:
        raise ValueError("signal_samples: must hold at least one sample")
    return float(np.mean(np.abs(a)))


def j_v_per_signal(theta: Any, alpha: Any) -> dict[str, float]:
    """Eq. 23 for each of :data:`SIGNALS`: ``theta`` (N, 3) deg and ``alpha`` (N, 3) deg/s^2."""
    th = _finite_array("theta", theta)
    al = _finite_array("alpha", alpha)
    if th.ndim != 2 or th.shape[1] != 3 or th.shape[0] == 0 or al.shape != th.shape:
        raise ValueError(f"theta and alpha: must both have shape (N, 3) with N >= 1, got "
                         f"{th.shape} and {al.shape}")
    out: dict[str, float] = {}
    for i, axis in enumerate("xyz"):
        out[f"theta_{axis}"] = float(np.mean(np.abs(th[:, i])))
    for i, axis in enumerate("xyz"):
        out[f"alpha_{axis}"] = float(np.mean(np.abs(al[:, i])))
    return {name: out[name] for name in SIGNALS}


def improvement_percent(controlled: float, uncontrolled: float) -> float:
    """Table 4's improvement of a J_v value: ``100 (1 - controlled / uncontrolled)``.

    The paper prints this truncated to two decimals (0.23 vs 0.95 gives 75.789..., printed
    75.78); this function returns the unrounded value.
    """
    c = _non_negative("controlled", controlled)
    u = _positive("uncontrolled", uncontrolled)
    return 100.0 * (1.0 - c / u)
