"""The field validators every parameter and load dataclass calls in ``__post_init__``.

Each raises ``ValueError`` naming the field and what it allows; the messages are pinned
by tests and quoted in users' error reports, so they are part of the interface.

A section declares its scalar fields' bounds beside their defaults, as typed, bounded
features (``mass: float = bounded(25.0, 0, 200, lo_open=True, unit="kg")``), and
checks them all with one :func:`check_bounds` call; only the checks that relate two
fields are written out.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np


@dataclasses.dataclass(frozen=True)
class Bound:
    """The interval a field's value must lie in (every item's, for a ``size``-vector)."""

    lo: float
    hi: float
    lo_open: bool = False
    unit: str = ""
    #: None for a scalar; n for a list of n numbers.
    size: int | None = None
    #: None is allowed and skips the check.
    optional: bool = False


def bounded(default: Any, lo: float, hi: float, *, lo_open: bool = False, unit: str = "",
            size: int | None = None, optional: bool = False) -> Any:
    """A dataclass field with its default (``dataclasses.MISSING``: none, it must be
    given) and the bounds :func:`check_bounds` enforces."""
    bound = Bound(lo, hi, lo_open=lo_open, unit=unit, size=size, optional=optional)
    return dataclasses.field(default=default, metadata={"bound": bound})


def required(lo: float, hi: float, *, lo_open: bool = False, unit: str = "") -> Any:
    """A bounded scalar field without a default."""
    return bounded(dataclasses.MISSING, lo, hi, lo_open=lo_open, unit=unit)


def check_bounds(obj: Any, section: str) -> None:
    """Check every field of ``obj`` declared with :func:`bounded`, in declaration order,
    naming each as ``section.field`` (``field`` where section is empty)."""
    for f in dataclasses.fields(obj):
        bound = f.metadata.get("bound")
        if bound is None:
            continue
        value = getattr(obj, f.name)
        if value is None and bound.optional:
            continue
        name = f"{section}.{f.name}" if section else f.name
        if bound.size is None:
            check_range(name, value, bound.lo, bound.hi, lo_open=bound.lo_open,
                        unit=bound.unit)
            continue
        if not (isinstance(value, tuple | list) and len(value) == bound.size):
            alternative = " or null" if bound.optional else ""
            raise ValueError(f"{name} = {value!r}: must be a list of {bound.size} "
                             f"numbers{alternative}")
        for i, v in enumerate(value):
            check_range(f"{name}[{i}]", v, bound.lo, bound.hi, lo_open=bound.lo_open,
                        unit=bound.unit)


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


def check_keys(where: str, keys: Any, allowed: Any) -> None:
    """ValueError naming ``where`` and the allowed keys if ``keys`` holds any other."""
    unknown = sorted(map(str, set(keys) - set(allowed)))
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")


def check_section(name: str, value: Any, cls: Any, *, nullable: bool = False) -> None:
    """ValueError naming ``name`` unless ``value`` is a mapping of some of dataclass
    ``cls``'s fields (or None, where ``nullable``)."""
    names = [f.name for f in dataclasses.fields(cls)]
    if not isinstance(value, Mapping):
        raise ValueError(f"{name} = {value!r}: must be a mapping of {names}"
                         + (" or null" if nullable else ""))
    check_keys(name, value, names)
