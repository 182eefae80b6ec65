"""SpinCycle's action: one damper level for both sides, or one per side (Table 1's
levels, 0 = stiffest), and its checking."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from washenv.params import N_LEVELS


def action_space(per_side: bool) -> spaces.Space:
    return spaces.MultiDiscrete([N_LEVELS, N_LEVELS]) if per_side else spaces.Discrete(N_LEVELS)


def validate_action(action: Any, per_side: bool) -> tuple[int, int]:
    """The (left, right) levels of ``action``; ValueError naming what is allowed."""
    if per_side:
        arr = np.asarray(action)
        if arr.shape != (2,) or not np.issubdtype(arr.dtype, np.integer):
            raise ValueError(f"action = {action!r}: must be 2 integer levels (left, right) "
                             f"in [0, {N_LEVELS - 1}]")
        left, right = int(arr[0]), int(arr[1])
    else:
        arr = np.asarray(action)
        if arr.shape not in ((), (1,)) or not np.issubdtype(arr.dtype, np.integer) \
                or isinstance(action, bool):
            raise ValueError(f"action = {action!r}: must be one integer level in "
                             f"[0, {N_LEVELS - 1}] (got dtype {arr.dtype}, shape {arr.shape})")
        left = right = int(arr.reshape(-1)[0])
    for v in (left, right):
        if not 0 <= v < N_LEVELS:
            raise ValueError(f"action = {action!r}: levels must be in [0, {N_LEVELS - 1}]")
    return left, right
