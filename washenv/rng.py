"""The one way washenv turns a seed into randomness: never the global numpy RNG."""

from __future__ import annotations

import numpy as np


def as_rng(rng: np.random.Generator | int | None, *, default_seed: int | None = None
           ) -> np.random.Generator:
    """A numpy Generator from a Generator or an int seed (or None, when a default seed
    is given); TypeError for anything else."""
    if rng is None and default_seed is not None:
        return np.random.default_rng(default_seed)
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, int | np.integer) and not isinstance(rng, bool):
        return np.random.default_rng(int(rng))
    allowed = "a numpy.random.Generator or an int seed"
    if default_seed is not None:
        allowed += f" or None (seed {default_seed})"
    raise TypeError(f"rng = {rng!r}: must be {allowed}; the global numpy RNG is never used")
