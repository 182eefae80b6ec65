"""Where SpinCycle's loads come from: one fixed load, or a load set drawn at each reset.

``reset(options={"load": spec})`` fixes the next load instead.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from washenv.loads import LoadSet, LoadSpec, load_set

LoadSource = LoadSpec | LoadSet


def resolve_load_source(load: Any) -> LoadSource:
    """The ``load`` argument: a LoadSpec, a mapping, "default" or a load set's name."""
    if isinstance(load, LoadSpec):
        return load
    if isinstance(load, Mapping):
        return LoadSpec.from_dict(load)
    if isinstance(load, str):
        if load == "default":
            return LoadSpec()
        return load_set(load)
    raise ValueError(f"load = {load!r}: must be a LoadSpec, a mapping, 'default' or the "
                     "name of a load set in configs/loads/")


def draw_load(source: LoadSource, options: Mapping[str, Any] | None,
              rng: np.random.Generator) -> LoadSpec:
    """The load of the next episode: ``options["load"]``, else the source's (a set draws
    one from ``rng``, the env's generator)."""
    if options and set(options) - {"load"}:
        raise ValueError(f"reset options {sorted(set(options) - {'load'})}: only 'load' "
                         "is allowed")
    if options and "load" in options:
        spec = options["load"]
        return spec if isinstance(spec, LoadSpec) else LoadSpec.from_dict(spec)
    if isinstance(source, LoadSpec):
        return source
    seed = int(rng.integers(2**31))
    return source.loads_for(1, seed)[0]
