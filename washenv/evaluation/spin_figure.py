"""SpinControl: what each policy chose against the true unbalance
(``figures/spin_decisions.png``).

Two panels, one point per episode: the top speed reached, and the redistributions done,
against the load's true static unbalance at the start (kg m; what the firmware
estimates from the torque ripple). Policies of one training config share a colour; the
privileged oracle is drawn in black. A policy that infers the load draws a rising or
falling curve; one that does not, a flat line.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from washenv.evaluation.canvas import cycle_color, new_figure, save_figure, short_label
from washenv.evaluation.oracle import ORACLE, is_plan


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
