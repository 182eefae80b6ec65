"""The field validators every parameter and load dataclass calls in ``__post_init__``.

Each raises ``ValueError`` naming the field and what it allows; the messages are pinned
by tests and quoted in users' error reports, so they are part of the interface.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def is_finite_number(value: Any) -> bool:
    """A finite real number, numpy scalars included (a bool is not a number here)."""
    return (isinstance(value, int | float | np.integer | np.floating)
            and not isinstance(value, bool) and math.isfinite(float(value)))


def check_range(name: str, value: float, lo: float, hi: float, *, lo_open: bool = False,
                unit: str = "") -> None:
    """Raise ValueError naming ``name`` unless lo (<|<=) value <= hi and value is finite."""
    ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        ok = (value > lo if lo_open else value >= lo) and value <= hi
    if not ok:
        bracket = "(" if lo_open else "["
        suffix = f" {unit}" if unit else ""
        raise ValueError(f"{name} = {value!r}: must be a number in {bracket}{lo}, {hi}]{suffix}")


def check_choice(name: str, value: Any, allowed: tuple[Any, ...]) -> None:
    if value not in allowed:
        raise ValueError(f"{name} = {value!r}: must be one of {list(allowed)}")


def check_vec3(name: str, value: Any, bound: float) -> None:
    if not (isinstance(value, tuple | list) and len(value) == 3):
        raise ValueError(f"{name} = {value!r}: must be a list of 3 numbers")
    for i, v in enumerate(value):
        check_range(f"{name}[{i}]", v, -bound, bound, unit="m")
