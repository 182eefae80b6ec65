"""What policies chose against the true load: SpinCycle's levels against drum speed
(adaptation) and SpinControl's top speed and redistributions (spin decisions).

Does a learned policy adapt to the load? The level it picks against drum speed, for
loads of different unbalance (``figures/adaptation.png``).

One panel per trained group (its lowest training seed; every seed's levels are in
``traces/``), one line per load: four loads spread over the set's range of unbalance
m r (the lowest, the highest and two between), the same four in every panel. The tuned
schedule, a function of drum speed alone, is drawn dashed where the evaluation ran it:
a policy whose lines lie on one another does not adapt, whatever its score.

SpinControl: what each policy chose against the true unbalance
(``figures/spin_decisions.png``).

Two panels, one point per episode: the top speed reached, and the redistributions done,
against the load's true static unbalance at the start (kg m; what the firmware
estimates from the torque ripple). Policies of one training config share a colour; the
privileged oracle is drawn in black. A policy that infers the load draws a rising or
falling curve; one that does not, a flat line.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from washenv.evaluation.report.canvas import cycle_color, new_figure, save_figure, short_label
from washenv.evaluation.run.oracle import ORACLE, is_plan

N_LOADS = 4
SCHEDULE = "schedule:tuned"


def unbalance_kgm(load: Any) -> float:
    """The load's static unbalance, |sum of m r e^(i angle)| over its lumps (kg m); a wet
    load's at the start (its own ``unbalance_moment``)."""
    if hasattr(load, "unbalance_moment"):
        return float(load.unbalance_moment())
    z = sum(lp.mass * lp.radius * np.exp(1j * np.deg2rad(lp.angle_deg)) for lp in load.lumps)
    return float(abs(z))


def load_unbalance(out_dir: Path) -> dict[str, float]:
    """Load name -> unbalance of the loads an evaluation ran (its config.json's set, draws
    and seed, as the harness planned them); {} when config.json cannot tell."""
    import json

    from washenv.loads import load_set

    try:
        config = json.loads((out_dir / "config.json").read_text(encoding="utf-8"))
        specs = load_set(config["loads"]).evaluation_loads(config.get("episodes"),
                                                           int(config.get("seed", 0)))
    except (OSError, ValueError, KeyError, TypeError):
        return {}
    return {spec.name: unbalance_kgm(spec) for spec in specs}


def spread_loads(unbalance: Mapping[str, float], n: int = N_LOADS) -> list[str]:
    """``n`` load names spread over the range of unbalance: the lowest, the highest and
    evenly spaced ranks between (all of them when there are at most ``n``)."""
    ranked = sorted(unbalance, key=lambda name: (unbalance[name], name))
    if len(ranked) <= n:
        return ranked
    picks = np.linspace(0, len(ranked) - 1, n).round().astype(int)
    return [ranked[i] for i in dict.fromkeys(picks.tolist())]


def _first_seeds(traces: Sequence[Mapping[str, Any]], group_of: Mapping[str, str]
                 ) -> dict[str, str]:
    """Group label -> its member policy with the lowest training seed (the name sorts)."""
    members: dict[str, list[str]] = {}
    for tr in traces:
        label = group_of.get(tr["policy"])
        if label is not None:
            members.setdefault(label, []).append(tr["policy"])
    return {label: min(set(policies), key=_seed_order)
            for label, policies in sorted(members.items())}


def _seed_order(policy: str) -> tuple[int, str]:
    """Sort ``...seed10`` after ``...seed2``: by the trailing number, then the name."""
    digits = re.search(r"(\d+)$", policy)
    return (int(digits.group(1)) if digits else -1, policy)


def adaptation_figure(traces: Sequence[Mapping[str, Any]], unbalance: Mapping[str, float],
                      group_of: Mapping[str, str], path: Path, title: str = ""
                      ) -> Path | None:
    """Write the figure; None (nothing written) without a trained group or a load."""
    groups = _first_seeds(traces, group_of)
    loads = spread_loads({k: v for k, v in unbalance.items()
                          if any(tr["load"] == k for tr in traces)})
    if not groups or not loads:
        return None
    by_key = {(tr["policy"], tr["load"]): tr for tr in traces}
    fig, axes = new_figure((7.5, 2.4 * len(groups)), len(groups), 1)
    for row, (label, policy) in enumerate(groups.items()):
        ax = axes[row, 0]
        for k, load in enumerate(loads):
            colour = f"C{k}"
            tr = by_key.get((policy, load))
            if tr is not None and "level" in tr:
                ax.step(tr["drum_rpm"], tr["level"][:, 0], where="post", color=colour,
                        label=f"{load} (m r = {1000 * unbalance[load]:.0f} g m)")
            sched = by_key.get((SCHEDULE, load))
            if sched is not None and "level" in sched and k == 0:
                ax.step(sched["drum_rpm"], sched["level"][:, 0], where="post", color="k",
                        linestyle="--", linewidth=1.0, label=SCHEDULE)
        ax.set(ylabel="damper level", ylim=(-0.5, 11.5), title=f"{label} ({policy})")
        ax.legend(fontsize=7, loc="lower right")
    axes[-1, 0].set_xlabel("drum speed (rpm)")
    if title:
        fig.suptitle(title)
    return save_figure(fig, path)


def spin_decisions_figure(episodes: Sequence[Mapping[str, Any]], path: Path,
                          group_of: Mapping[str, str] | None = None,
                          oracle_choices: Mapping[str, Any] | None = None) -> Path | None:
    rows = [r for r in episodes if "top_rpm" in r and str(r.get("unstable")) != "True"]
    if not rows:
        return None
    group_of = group_of or {}
    chosen = {(ld, c["plan"]) for ld, c in (oracle_choices or {}).items()}
    by_label: dict[str, list[Mapping[str, Any]]] = {}
    for r in rows:
        policy = str(r["policy"])
        if is_plan(policy):
            if (str(r["load"]), policy) not in chosen:
                continue
            label = ORACLE
        else:
            label = short_label(policy, group_of)
        by_label.setdefault(label, []).append(r)
    fig, axes = new_figure((9.5, 6.5), 2, 1, sharex=True)
    ax_top, ax_red = axes[:, 0]
    for i, (label, rs) in enumerate(by_label.items()):
        color = "black" if label == ORACLE else cycle_color(i)
        x = [float(r["unbalance0_kgm"]) for r in rs]
        jitter = [(int(r["seed"]) % 7 - 3) * 0.03 for r in rs]  # overlapping points apart
        ax_top.scatter(x, [float(r["top_rpm"]) for r in rs], s=14, color=color, alpha=0.7,
                       label=f"{label} (privileged)" if label == ORACLE else label)
        ax_red.scatter(x, [float(r["redistributions"]) + j for r, j in zip(rs, jitter,
                                                                           strict=True)],
                       s=14, color=color, alpha=0.7)
    ax_top.set_ylabel("top speed (rpm)")
    ax_red.set_ylabel("redistributions")
    ax_red.set_xlabel("true static unbalance at the start (kg m)")
    ax_top.set_title("SpinControl: decisions against the true unbalance, one point per episode")
    for ax in (ax_top, ax_red):
        ax.grid(True, alpha=0.3)
    ax_top.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="x-small")
    return save_figure(fig, path)
