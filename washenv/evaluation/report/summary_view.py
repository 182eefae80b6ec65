"""How the report reads a summary.json: the file checked, its policies and groups, and
the entries of a table (each group of learned policies as one entry, or every policy).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from washenv.evaluation.run.schema import finite_number


def load_summary(out_dir: Path | str) -> dict[str, Any]:
    """Read and check ``out_dir/summary.json``.

    Raises FileNotFoundError (naming the path) when it does not exist, and ValueError
    (naming the path) when it is not JSON or lacks a ``policies`` mapping.
    """
    path = Path(out_dir) / "summary.json"
    if not path.is_file():
        raise FileNotFoundError(
            f"{path}: no summary.json here; run the evaluation harness "
            "(washenv evaluate) with this output directory first")
    try:
        with path.open(encoding="utf-8") as fh:
            summary = json.load(fh)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(summary, dict) or not isinstance(summary.get("policies"), dict):
        raise ValueError(f"{path}: expected a JSON object with a 'policies' mapping "
                         "(policy -> metric -> statistics)")
    return summary


def policy_names(summary: Mapping[str, Any]) -> list[str]:
    """The evaluated policies, in the summary's order."""
    return list(summary.get("policies", {}).keys())


def policy_groups(summary: Mapping[str, Any]) -> dict[str, Mapping[str, Any]]:
    """The summary's groups of learned policies (label -> group), well-formed ones only."""
    groups = summary.get("groups")
    if not isinstance(groups, Mapping):
        return {}
    return {k: g for k, g in groups.items()
            if isinstance(g, Mapping) and isinstance(g.get("policies"), list)}


def table_entries(summary: Mapping[str, Any], grouped: bool = True
                  ) -> list[tuple[str, list[str]]]:
    """(label, member policies): with ``grouped``, each group of learned policies as one
    entry at its first member's place, every other policy as itself; else every policy."""
    pols = policy_names(summary)
    if not grouped:
        return [(p, [p]) for p in pols]
    group_of = {m: label for label, g in policy_groups(summary).items() for m in g["policies"]}
    out: list[tuple[str, list[str]]] = []
    seen: set[str] = set()
    for p in pols:
        label = group_of.get(p)
        if label is None:
            out.append((p, [p]))
        elif label not in seen:
            seen.add(label)
            members = policy_groups(summary)[label]["policies"]
            out.append((label, [m for m in members if m in pols]))
    return out


def entry_label(summary: Mapping[str, Any], label: str) -> str:
    g = policy_groups(summary).get(label)
    if g is None:
        return label
    n = len(g.get("training_seeds") or g["policies"])
    return f"{label} ({n} seed{'' if n == 1 else 's'})"


def entry_stat(summary: Mapping[str, Any], label: str, metric: str
               ) -> Mapping[str, Any] | None:
    """A group's statistic over its training seeds, or a policy's own."""
    g = policy_groups(summary).get(label)
    if g is not None:
        s = (g.get("metrics") or {}).get(metric)
        return s if isinstance(s, Mapping) else None
    return policy_stat(summary, label, metric)


def policy_stat(summary: Mapping[str, Any], policy: str, metric: str
                ) -> Mapping[str, Any] | None:
    stats = summary.get("policies", {}).get(policy)
    if not isinstance(stats, Mapping):
        return None
    s = stats.get(metric)
    return s if isinstance(s, Mapping) else None


def by_headline(summary: Mapping[str, Any], policies: Sequence[str]) -> list[str]:
    """Policies (or group labels) sorted by their mean headline score, best (lowest)
    first."""
    def key(p: str) -> float:
        v = finite_number((entry_stat(summary, p, "headline") or {}).get("mean"))
        return math.inf if v is None else v
    return sorted(policies, key=key)
