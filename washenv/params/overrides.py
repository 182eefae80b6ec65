"""The override engine: dotted or nested keys applied to frozen dataclasses.

Presets, ``--params`` files and ``overrides=`` dicts all go through :func:`apply_overrides`,
so every one of them names an unknown key (with the allowed ones) the same way.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields, is_dataclass, replace
from typing import Any


def _nest(overrides: Mapping[str, Any]) -> dict[str, Any]:
    """Turn dotted keys ("damper.angle_deg") into nested dicts."""
    nested: dict[str, Any] = {}
    for key, value in overrides.items():
        if not isinstance(key, str):
            raise ValueError(f"override key {key!r}: must be a string")
        parts = key.split(".")
        node = nested
        for p in parts[:-1]:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise ValueError(f"override {key!r}: conflicts with another override")
        if isinstance(value, Mapping) and isinstance(node.get(parts[-1]), dict):
            node[parts[-1]].update(value)
        else:
            node[parts[-1]] = dict(value) if isinstance(value, Mapping) else value
    return nested


def apply_overrides(obj: Any, overrides: Mapping[str, Any], *, source: str = "overrides",
                    prefix: str = "") -> Any:
    """Return a copy of the frozen dataclass ``obj`` with ``overrides`` applied recursively.

    Unknown keys raise ValueError naming the key and the allowed ones; the dataclasses'
    own validation names out-of-range values.
    """
    if not isinstance(overrides, Mapping):
        raise ValueError(f"{source}: {prefix or 'overrides'} must be a mapping, "
                         f"got {type(overrides).__name__}")
    allowed = {f.name: f for f in fields(obj) if f.name != "preset"}
    changes: dict[str, Any] = {}
    for key, value in _nest(overrides).items():
        name = f"{prefix}{key}"
        if key not in allowed:
            raise ValueError(f"{source}: unknown parameter {name!r}; allowed under "
                             f"{prefix.rstrip('.') or 'top level'}: {sorted(allowed)}")
        current = getattr(obj, key)
        if is_dataclass(current):
            changes[key] = apply_overrides(current, value, source=source, prefix=f"{name}.")
        else:
            if isinstance(value, list):
                value = tuple(value)
            changes[key] = value
    return replace(obj, **changes)
