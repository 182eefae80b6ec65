"""Markdown text of the report: aligned tables and ``mean [low, high]`` cells.

Pure standard library; the tables read in a terminal as well as rendered.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from washenv.evaluation.run.schema import finite_number

#: A cell whose value is missing (e.g. every episode was unstable).
NA = "n/a"


def _decimals(v: float, default: int = 2) -> int:
    """``default`` decimals, more for small magnitudes (3 significant digits), fewer
    for large ones (one decimal from 100 up)."""
    a = abs(v)
    if a == 0.0:
        return default
    if a >= 100.0:
        return min(default, 1)
    if a < 10.0 ** (-(default - 1)):
        return min(8, -math.floor(math.log10(a)) + 2)
    return default


def format_ci(stat: Mapping[str, Any] | None, decimals: int = 2) -> str:
    """``mean [ci_low, ci_high]`` of a statistics dict, e.g. ``0.31 [0.25, 0.40]``.

    All three numbers share the number of decimals the mean's magnitude calls for.
    Returns ``n/a`` when the mean is missing (e.g. every episode was unstable), and the
    mean alone when the interval is missing.
    """
    if not isinstance(stat, Mapping):
        return NA
    mean = finite_number(stat.get("mean"))
    if mean is None:
        return NA
    d = _decimals(mean, decimals)
    lo, hi = finite_number(stat.get("ci_low")), finite_number(stat.get("ci_high"))
    if lo is None or hi is None:
        return f"{mean:.{d}f}"
    return f"{mean:.{d}f} [{lo:.{d}f}, {hi:.{d}f}]"


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def md_table(headers: Sequence[str], rows: Iterable[Sequence[str]],
             align: Sequence[str] | None = None) -> str:
    """A markdown table padded to aligned columns (readable as plain text too).

    ``align`` holds ``"l"`` or ``"r"`` per column (default: first left, rest right).
    """
    body = [[_cell(c) for c in r] for r in rows]
    head = [_cell(h) for h in headers]
    ncol = len(head)
    if align is None:
        align = ["l"] + ["r"] * (ncol - 1)
    widths = [max([len(head[i]), 3] + [len(r[i]) for r in body]) for i in range(ncol)]

    def line(cells: Sequence[str]) -> str:
        out = []
        for i, c in enumerate(cells):
            out.append(c.ljust(widths[i]) if align[i] == "l" else c.rjust(widths[i]))
        return "| " + " | ".join(out) + " |"

    sep = []
    for i in range(ncol):
        dash = "-" * widths[i]
        sep.append(":" + dash[1:] if align[i] == "l" else dash[:-1] + ":")
    lines = [line(head), "| " + " | ".join(sep) + " |"]
    lines += [line(r) for r in body]
    return "\n".join(lines)
