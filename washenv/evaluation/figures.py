"""Figures of an evaluation directory, in the manner of the paper's Figures 7-19.

:func:`write_figures` reads ``DIR/traces/*.npz`` (and ``DIR/episodes.csv``) and writes
PNGs to ``DIR/figures/``:

* ``theta_<axis>.png``, ``alpha_<axis>.png`` (axis x, y, z): each policy's trace against
  ``uncontrolled`` over time, for one load (the first recorded one) and seed 0, like the
  paper's Figures 7-18 (which show controlled and uncontrolled in separate figures);
* ``omega_walk.png``: omega_walk over time per policy, paper-style and measured (two
  panels), like Figure 19;
* ``levels.png``: the damper level over time, small multiples: one panel per policy
  group (a baseline, or the seeds of one learned config overlaid);
* ``boxplots.png``: each metric of episodes.csv across stable episodes, one box per
  policy group (a learned config's seeds pooled), with short labels;
* ``adaptation.png``: each learned group's level against drum speed on four loads spread
  over the set's unbalance, beside the tuned schedule (does the policy adapt?);
* ``spin_decisions.png`` (SpinControl): each policy's top speed and redistributions
  against the load's true unbalance, the oracle's beside them;
* ``iqm.png``, ``probability_of_improvement.png``, ``performance_profile.png``: the
  headline score's rliable aggregates from summary.json (IQM with stratified bootstrap
  CIs, P(X < Y) of each policy or group against each baseline, performance profiles),
  drawn with ``rliable.plot_utils``.

Groups come from ``summary.json`` (``groups``: the ``ppo:DIR`` exports of one training
config); the time-series figures draw a group's seeds in one colour with one legend
entry. The figures themselves are drawn in :mod:`~washenv.evaluation.trace_figures`,
:mod:`~washenv.evaluation.episode_figures` and :mod:`~washenv.evaluation.aggregate_figures`;
matplotlib (and rliable) are imported only when one is drawn, so importing this module
(and ``washenv``) stays light.
"""

from __future__ import annotations

from pathlib import Path

from washenv.evaluation.adaptation_figure import adaptation_figure, load_unbalance
from washenv.evaluation.aggregate_figures import read_summary, write_aggregate_figures
from washenv.evaluation.canvas import groups_by_policy
from washenv.evaluation.episode_figures import boxplots_figure
from washenv.evaluation.schema import read_episodes
from washenv.evaluation.spin_figure import spin_decisions_figure
from washenv.evaluation.trace_figures import AXES, levels_figure, omega_figure, signal_figure
from washenv.evaluation.traces import load_trace, select_traces


def write_figures(out_dir: Path | str) -> list[Path]:
    """Write the evaluation figures of ``out_dir`` to ``out_dir/figures/``.

    Returns the paths written (see the module docstring for the list). Returns [] and
    writes nothing when ``out_dir/traces/`` holds no ``*.npz``.
    """
    out_dir = Path(out_dir)
    trace_paths = sorted((out_dir / "traces").glob("*.npz"))
    if not trace_paths:
        return []
    traces = [load_trace(p) for p in trace_paths]
    episodes = read_episodes(out_dir / "episodes.csv", parse=False)
    summary = read_summary(out_dir)
    group_of = groups_by_policy(summary)
    load, sel = select_traces(traces, episodes)
    fig_dir = out_dir / "figures"
    written: list[Path | None] = []
    for key, kind, unit in (("theta_deg", "theta", "deg"), ("alpha_dps2", "alpha", "deg/s$^2$")):
        for col, axis in enumerate(AXES):
            signal = f"{kind}_{axis}"
            written.append(signal_figure(sel, load, key, col, signal, unit,
                                         fig_dir / f"{signal}.png", group_of))
    written.append(omega_figure(sel, load, fig_dir / "omega_walk.png", group_of))
    written.append(levels_figure(sel, load, fig_dir / "levels.png", group_of))
    written.append(boxplots_figure(episodes, fig_dir / "boxplots.png", group_of))
    written.append(adaptation_figure(traces, load_unbalance(out_dir), group_of,
                                     fig_dir / "adaptation.png", title=out_dir.name))
    written.append(spin_decisions_figure(episodes, fig_dir / "spin_decisions.png", group_of,
                                         (summary.get("oracle") or {}).get("choices")))
    written += write_aggregate_figures(out_dir, summary)
    return [p for p in written if p is not None]
