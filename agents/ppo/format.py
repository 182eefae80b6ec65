"""The ``model.json`` of a weights-only PPO export: its format name and file names, and
the validation of every field before anything is built from it (an untrusted file: a
wrong or missing field raises ValueError naming the file and the field)."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from washenv_agents.ppo.network import ACTIVATIONS
from washenv_agents.ppo.residual import ResidualSpec

FORMAT = "washenv-ppo-weights/1"
# A residual export's actions are offsets, not levels: a reader that knows only /1 must
# refuse it rather than send the offsets to the dampers as levels.
FORMAT_RESIDUAL = "washenv-ppo-weights/2"
FORMATS = (FORMAT, FORMAT_RESIDUAL)
WEIGHTS = "policy.pt"
METADATA = "model.json"


def _field(meta: Mapping[str, Any], key: str, kind: type | tuple[type, ...], path: Path) -> Any:
    if key not in meta or not isinstance(meta[key], kind) or isinstance(meta[key], bool):
        raise ValueError(f"{path}: field {key!r} is missing or not a {kind}")
    return meta[key]


def read_metadata(path: Path) -> dict[str, Any]:
    try:
        meta = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: not a readable JSON file ({exc})") from None
    if not isinstance(meta, dict) or meta.get("format") not in FORMATS:
        raise ValueError(f"{path}: field 'format' must be one of {list(FORMATS)}")
    dim = _field(meta, "observation_dim", int, path)
    if not 1 <= dim <= 100_000:
        raise ValueError(f"{path}: observation_dim = {dim}: must be in [1, 100000]")
    bounds = _field(meta, "observation_bounds", list, path)
    if not (len(bounds) == 2 and all(isinstance(b, int | float) and not isinstance(b, bool)
                                     for b in bounds) and bounds[0] < bounds[1]):
        raise ValueError(f"{path}: observation_bounds = {bounds!r}: must be [low, high], "
                         "two numbers with low < high")
    lo, hi = bounds
    action = _field(meta, "action_space", dict, path)
    if action.get("type") == "Discrete":
        if not isinstance(action.get("n"), int) or not 1 <= action["n"] <= 1000:
            raise ValueError(f"{path}: action_space.n must be an integer in [1, 1000]")
    elif action.get("type") == "MultiDiscrete":
        nvec = action.get("nvec")
        if not isinstance(nvec, list) or not all(isinstance(n, int) and n >= 1 for n in nvec):
            raise ValueError(f"{path}: action_space.nvec must be a list of positive integers")
    else:
        raise ValueError(f"{path}: action_space.type must be 'Discrete' or 'MultiDiscrete'")
    arch = _field(meta, "net_arch", (list, dict), path)
    lists = [arch] if isinstance(arch, list) else list(arch.values())
    if not all(isinstance(v, list) for v in lists) or not all(
            isinstance(n, int) and not isinstance(n, bool) and 1 <= n <= 4096
            for v in lists for n in v):
        raise ValueError(f"{path}: net_arch must hold layer widths in [1, 4096]")
    if _field(meta, "activation", str, path) not in ACTIVATIONS:
        raise ValueError(f"{path}: activation must be one of {list(ACTIVATIONS)}")
    norm = meta.get("obs_normalization")
    if norm is not None:
        for key in ("mean", "var"):
            v = norm.get(key) if isinstance(norm, dict) else None
            if not (isinstance(v, list) and len(v) == dim
                    and all(isinstance(x, int | float) and math.isfinite(x) for x in v)):
                raise ValueError(f"{path}: obs_normalization.{key} must be {dim} finite "
                                 "numbers")
        for key in ("clip", "epsilon"):
            if not isinstance(norm.get(key), int | float) or not norm[key] > 0:
                raise ValueError(f"{path}: obs_normalization.{key} must be a positive number")
    residual = meta.get("residual")
    if (residual is not None) != (meta["format"] == FORMAT_RESIDUAL):
        raise ValueError(f"{path}: format {meta['format']!r} with residual = {residual!r}: "
                         f"a residual export is {FORMAT_RESIDUAL!r}, any other {FORMAT!r}")
    if residual is not None:
        try:
            spec = ResidualSpec.from_mapping(residual)
        except ValueError as exc:
            raise ValueError(f"{path}: {exc}") from None
        space = spec.action_space()
        want = ({"type": "Discrete", "n": spec.n_actions} if spec.kind == "schedule" else
                {"type": "MultiDiscrete", "nvec": [int(n) for n in space.nvec]})
        if action != want:
            raise ValueError(f"{path}: residual.span = {spec.span} needs action_space "
                             f"{space}, not {action!r}")
        env = meta.get("env")
        if isinstance(env, Mapping) and env.get("per_side"):
            raise ValueError(f"{path}: residual with env.per_side: the base schedule "
                             "commands one level for both dampers")
    meta["observation_bounds"] = [float(lo), float(hi)]
    return meta
