"""Laundry loads: what goes in the drum, how loads are drawn, and the named load sets.

The package, one job a module:

- :mod:`~washenv.loads.spec`: :class:`LoadSpec` (laundry mass and up to ``MAX_LUMPS``
  lumped unbalance masses, :class:`UnbalanceLump`), validated and bounded.
- :mod:`~washenv.loads.distribution`: typed, bounded features (:class:`UniformFeature`,
  :class:`ChoiceFeature`) and :class:`LoadDistribution`, a CARL-style task distribution.
- :mod:`~washenv.loads.sets`: :class:`LoadSet` (a distribution or a fixed list) read from
  ``configs/loads/<name>.yaml`` by :func:`load_set`: ``train`` (a distribution),
  ``validation``, ``test`` and ``paper``.

Import from the package (``from washenv.loads import load_set``); the modules' layout is
not part of the interface.
"""

from __future__ import annotations

from washenv.loads.distribution import (
    DISTRIBUTION_FEATURES,
    PHYSICAL_BOUNDS,
    ChoiceFeature,
    Feature,
    LoadDistribution,
    UniformFeature,
    draw_name,
)
from washenv.loads.sets import (
    LOAD_DIR,
    LOAD_SET_KINDS,
    LoadSet,
    available_load_sets,
    is_test_split,
    load_set,
)
from washenv.loads.spec import DEFAULT_FOOT_MU, DEFAULT_LOAD, MAX_LUMPS, LoadSpec, UnbalanceLump

__all__ = [
    "DEFAULT_FOOT_MU",
    "DEFAULT_LOAD",
    "DISTRIBUTION_FEATURES",
    "LOAD_DIR",
    "LOAD_SET_KINDS",
    "MAX_LUMPS",
    "PHYSICAL_BOUNDS",
    "ChoiceFeature",
    "Feature",
    "LoadDistribution",
    "LoadSet",
    "LoadSpec",
    "UnbalanceLump",
    "UniformFeature",
    "available_load_sets",
    "is_test_split",
    "draw_name",
    "load_set",
]
