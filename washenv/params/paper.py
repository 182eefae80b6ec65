"""The paper's tables (Yalcin & Erol 2015): Table 1's damper force levels and Table 2's
inputs of the walking index. The damper and metrics read them; nothing here is a plant.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from washenv.params.checks import check_range

# Table 1 of Yalcin & Erol (2015): maximum force (N) of the left and right semi-active
# elements at each of the 12 levels. Level 0 is the stiffest (the "uncontrolled" machine).
TABLE1_LEFT_N: tuple[float, ...] = (120, 105, 95, 86, 76, 65, 55, 39, 28, 21, 18, 16)
TABLE1_RIGHT_N: tuple[float, ...] = (112, 105, 90, 81, 72, 61, 51, 39, 28, 19, 13, 11)
N_LEVELS = len(TABLE1_LEFT_N)


@dataclass(frozen=True)
class PaperIndexParams:
    """Table 2 of the paper: the inputs of its walking index (eq. 19), not a plant."""

    foot_spacing_d: float = 0.54
    x1: float = 0.2
    x2: float = 0.34
    machine_mass: float = 67.0
    friction_n: float = 5.0
    passive_stiffness: float = 250.0  # k3 = k4, N/m
    passive_amplitude: float = 0.1  # p3 = p4 = 0.1 sin(5 t), m
    passive_omega: float = 5.0  # rad/s
    unbalance_radius: float = 0.2
    unbalance_mass: float = 10.0
    beta_deg: float = 55.0

    def __post_init__(self) -> None:
        for f in fields(self):
            check_range(f"paper_index.{f.name}", getattr(self, f.name), 0, 1e4)

