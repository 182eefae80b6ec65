"""How an evaluation figure is made, coloured, labelled and saved.

Figures are built as :class:`matplotlib.figure.Figure` with an Agg canvas, not through
pyplot, so nothing accumulates in pyplot's figure list; matplotlib is imported inside the
functions, so importing this module (and ``washenv``) stays light. Every figure module
saves through :func:`save_figure` (called through this module, so one spy on it sees
every figure).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

UNCONTROLLED = "uncontrolled"

#: The colour cycle without its grey (C7), which is uncontrolled's.
CYCLE = ("C0", "C1", "C2", "C3", "C4", "C5", "C6", "C8", "C9")


def new_figure(figsize: tuple[float, float], nrows: int = 1, ncols: int = 1,
               layout: Any = "constrained", **kw: Any) -> tuple[Any, Any]:
    """A figure on an Agg canvas and its axes (always a 2-D array)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout=layout)
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axes


#: Legend entries and tick labels longer than this are wrapped at their commas.
LABEL_WIDTH = 44


def wrap_label(text: str, width: int = LABEL_WIDTH) -> str:
    """``text`` broken after commas into lines of at most ``width`` characters where it
    can be: a tuning candidate's spec (``firmware:KEY=VALUE,...``) as a legend entry would
    otherwise squeeze the axes to nothing."""
    if len(text) <= width or "," not in text:
        return text
    lines, line = [], ""
    for part in text.split(","):
        piece = part if not line else f"{line},{part}"
        if line and len(piece) > width:
            lines.append(line + ",")
            line = part
        else:
            line = piece
    return "\n".join([*lines, line])


def _wrap_long_labels(fig: Any) -> None:
    legends = [*fig.legends, *(ax.get_legend() for ax in fig.axes)]
    for text in (t for leg in legends if leg is not None for t in leg.get_texts()):
        text.set_text(wrap_label(text.get_text()))
    for ax in fig.axes:
        for get, put in ((ax.get_yticklabels, ax.set_yticklabels),
                         (ax.get_xticklabels, ax.set_xticklabels)):
            labels = [t.get_text() for t in get()]
            if any(len(label) > LABEL_WIDTH for label in labels):
                put([wrap_label(label) for label in labels])


def save_figure(fig: Any, path: Path, **savefig: Any) -> Path:
    """A PNG written atomically: a reader never sees half an image. Long legend entries
    and tick labels are wrapped first (:func:`wrap_label`)."""
    import io

    from washenv.io import atomic_write_bytes

    _wrap_long_labels(fig)
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=110, **savefig)
    finally:
        fig.clear()
    atomic_write_bytes(path, buf.getvalue())
    return path


def cycle_color(index: int) -> str:
    """The ``index``-th colour of :data:`CYCLE` (it wraps round)."""
    return CYCLE[index % len(CYCLE)]


def policy_colors(names: Sequence[str]) -> dict[str, str]:
    """Uncontrolled grey, the others through the cycle in order."""
    out, k = {}, 0
    for n in names:
        if n == UNCONTROLLED:
            out[n] = "0.55"
        else:
            out[n] = cycle_color(k)
            k += 1
    return out


def groups_by_policy(summary: Mapping[str, Any]) -> dict[str, str]:
    """policy -> its group label (``PPO-<config>``) for the learned policies in groups."""
    groups = summary.get("groups")
    if not isinstance(groups, Mapping):
        return {}
    return {m: label for label, g in groups.items() if isinstance(g, Mapping)
            for m in g.get("policies", []) if isinstance(m, str)}


def short_label(policy: str, group_of: Mapping[str, str] | None = None) -> str:
    """A policy's label in figures: its group's (``PPO-j_v``), ``ppo:NAME`` for a model
    path in no group, else the spec itself."""
    if group_of and policy in group_of:
        return group_of[policy]
    if policy.startswith("ppo:"):
        return "ppo:" + Path(policy[4:]).name
    return policy


def ordered_unique(items: Iterable[str]) -> list[str]:
    """The items without repeats, in their first order."""
    seen: dict[str, None] = {}
    for i in items:
        seen.setdefault(i, None)
    return list(seen)
