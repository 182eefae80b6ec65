"""The evaluation report: ``DIR/report.md`` from the harness's ``summary.json``.

:func:`write_report` reads ``DIR/summary.json`` (and ``DIR/episodes.csv`` for the
unstable count and termination reasons when the summary lacks them) and writes
``DIR/report.md`` atomically (a temporary file in ``DIR``, then :func:`os.replace`):

* the configuration (loads, episodes, seeds);
* the verdict: the task's headline score, paired differences, P(improvement), the gap to
  the oracle, the normalised score, the score per load;
* SpinControl: what each spin did to the laundry and its catastrophes, then the ground
  truth (the paper's sections below are SpinCycle's alone);
* the paper's **Table 3** layout: J_v (eq. 23) per signal, one column per policy as
  ``mean [ci_low, ci_high]``, beside the paper's controlled and uncontrolled columns;
* the paper's **Table 4** layout: the improvement of J_v over ``uncontrolled`` (%);
* **J_omega** (eq. 22), paper-style and measured, beside the printed 1080.2 rpm;
* the **ground truth** the paper could not measure (slip, drift, yaw, lift-off, tub
  excursion);
* the unstable episodes per policy (excluded from every statistic, never averaged);
* links to ``DIR/figures/*.png`` when they exist.

Learned policies of one training config (``summary["groups"]``) are one column or row
in every table of report.md, their interval a Student-t 95 % interval over the training
seeds; the same tables with one column or row per policy (per model seed) go to
``DIR/per_seed.md``. The tables themselves are :mod:`washenv.evaluation.report.tables`'s. Pure
standard library; no numpy, no matplotlib.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from washenv.evaluation.report.markdown import NA
from washenv.evaluation.report.summary_view import load_summary, policy_groups, policy_names
from washenv.evaluation.report.tables import (
    format_gap_table,
    format_ground_truth_table,
    format_headline_table,
    format_improvement_table,
    format_j_omega_table,
    format_normalized_table,
    format_paired_table,
    format_per_load_table,
    format_probability_table,
    format_results_table,
    format_spin_table,
    format_table,
    format_unstable_table,
    gap_unresolved_reason,
)
from washenv.evaluation.run.schema import SPIN_CONTROL_ID, read_episodes
from washenv.evaluation.stats.normalized import MIN_SPAN
from washenv.io import atomic_write_text
from washenv.metrics import PAPER_J_OMEGA_RPM

#: Figures written by :mod:`washenv.evaluation.report.figures`, in the order the report shows them.
FIGURE_CAPTIONS: dict[str, str] = {
    "theta_x.png": "theta_x over time (cf. paper Fig. 7-8)",
    "theta_y.png": "theta_y over time (cf. paper Fig. 9-10)",
    "theta_z.png": "theta_z over time (cf. paper Fig. 11-12)",
    "alpha_x.png": "alpha_x over time (cf. paper Fig. 13-14)",
    "alpha_y.png": "alpha_y over time (cf. paper Fig. 15-16)",
    "alpha_z.png": "alpha_z over time (cf. paper Fig. 17-18)",
    "omega_walk.png": "omega_walk over time, paper-style and measured (cf. paper Fig. 19)",
    "levels.png": "damper level over time, one panel per policy group",
    "boxplots.png": "per-episode metrics across episodes, one box per policy group",
    "adaptation.png": "each learned group's damper level against drum speed on four loads "
                      "of different unbalance, beside schedule:tuned (does it adapt?)",
    "iqm.png": "headline score IQM with 95 % stratified bootstrap CIs (rliable; lower is "
               "better)",
    "probability_of_improvement.png": "P(X < Y): probability that X scores a lower (better) "
                                      "headline than baseline Y on the same load (rliable)",
    "performance_profile.png": "headline score profiles: fraction of runs x loads below each "
                               "threshold (rliable; higher and further left is better)",
}


def _config_lines(summary: Mapping[str, Any]) -> list[str]:
    cfg = summary.get("config")
    cfg = cfg if isinstance(cfg, Mapping) else {}

    def show(x: Any) -> str:
        if x is None:
            return NA
        if isinstance(x, list | tuple):
            return ", ".join(str(v) for v in x)
        return str(x)

    lines = [
        f"- loads: {show(cfg.get('loads'))}",
        f"- episodes: {show(cfg.get('episodes'))}",
        f"- seeds: {show(cfg.get('seeds'))}",
        f"- policies: {', '.join(policy_names(summary)) or NA}",
    ]
    if cfg.get("load_names"):
        lines.insert(1, f"- loads run: {show(cfg.get('load_names'))}")
    if cfg.get("env_id"):  # SpinCycle's config.json has none: its id is the default
        lines.insert(0, f"- task: `{cfg['env_id']}`")
    env = cfg.get("env")
    if isinstance(env, Mapping):
        lines.append("- the run's env (every policy's machine, profile and score): "
                     + (", ".join(f"{k}={v}" for k, v in env.items()) or "the defaults"))
    own = cfg.get("policy_env")
    if isinstance(own, Mapping):
        lines.append("- each policy's env (what it observes and when it acts):")
        for p, entry in own.items():
            if not isinstance(entry, Mapping) or not isinstance(entry.get("env"), Mapping):
                continue
            timing = {k: v for k, v in entry["env"].items()
                      if not isinstance(env, Mapping) or k not in env}
            shown = ", ".join(f"{k}={v}" for k, v in timing.items()) or "the defaults"
            lines.append(f"  - {p}: {shown} ({entry.get('source', NA)})")
    return lines


def normalized_lines(summary: Mapping[str, Any]) -> list[str]:
    """The report's normalised-score section (empty without a reference and an oracle)."""
    table = format_normalized_table(summary)
    if table is None:
        return []
    n = summary["normalized"]
    undefined = (f" Undefined on {n['n_undefined']} load(s), where {n['reference']} and the "
                 f"oracle are within {100 * n['min_span']:g} % of each other: "
                 f"{', '.join(n['undefined_loads'])}." if n["n_undefined"] else "")
    return ["### Normalised score (0 = the reference, 100 = the oracle)", "",
            f"Per load, {n['formula'].removesuffix(', per load')}: J_ref is {n['reference']} "
            "(the task's no-control reference), J_oracle the privileged oracle, J lower is "
            "better. The IQM is over runs x loads (a run: a training seed; a single policy "
            "is one run), with a 95 % stratified bootstrap CI (runs within each load, and "
            "the loads: rliable's task bootstrap); the optimality gap is rliable's, the mean "
            "shortfall below 100 (a catastrophe's charge makes it large). A group adds each "
            "training seed's IQM." + undefined, "", table, ""]


def gap_lines(summary: Mapping[str, Any]) -> list[str]:
    """The gap closed to the oracle, or "within noise" when its denominator (the best
    baseline minus the oracle) is unresolved."""
    g = summary.get("gap_closed")
    if not isinstance(g, Mapping):
        return []
    denominator = (f"B - oracle = {g['gap']:.4g} [{g['gap_ci_low']:.4g}, "
                   f"{g['gap_ci_high']:.4g}] (paired 95 % bootstrap over the loads; B = "
                   f"{g['baseline']}, {g['baseline_mean']:.4g}; the oracle "
                   f"{g['oracle_mean']:.4g})")
    md = ["### Gap closed to the oracle", ""]
    table = format_gap_table(summary)
    if table is None:
        return md + [f"Within noise: {denominator}; {gap_unresolved_reason(g)}. The gap "
                     "closed, (B - X) / (B - oracle), is printed only where that interval "
                     f"excludes zero and the gap is at least {100 * MIN_SPAN:g} % of B.", ""]
    return md + [f"(B - X) / (B - oracle) of the mean scores over the loads, {denominator}: "
                 "0 ties the best baseline, 1 closes the gap. The oracle is privileged (per "
                 "load the best plan of a grid, over that load's evaluation seeds: it knows "
                 "the load, not the future draws), an upper reference, never ranked; its "
                 "choices are in summary.json (`oracle`). A group's value is the mean over its "
                 "training seeds (Student-t 95 % CI).", "", table, ""]


def _figure_links(out_dir: Path) -> list[str]:
    fig_dir = out_dir / "figures"
    if not fig_dir.is_dir():
        return []
    pngs = {p.name: p for p in fig_dir.glob("*.png") if p.is_file()}
    order = [n for n in FIGURE_CAPTIONS if n in pngs]
    order += sorted(n for n in pngs if n not in FIGURE_CAPTIONS)
    lines = []
    for name in order:
        caption = FIGURE_CAPTIONS.get(name, Path(name).stem)
        lines.append(f"![{caption}](figures/{name})")
        lines.append("")
    return lines


# --------------------------------------------------------------------------- report


def _prose(text: str) -> str:
    """A paragraph written as a wrapped block in the source, as one line of markdown."""
    return " ".join(text.split())


def render_report(out_dir: Path | str) -> str:
    """The text of ``report.md`` for ``out_dir`` (see :func:`write_report`)."""
    out_dir = Path(out_dir)
    summary = load_summary(out_dir)
    episodes = read_episodes(out_dir / "episodes.csv", parse=False)
    md: list[str] = ["# washenv evaluation report", ""]
    md += [f"Output directory: `{out_dir.name}`", ""]
    md += ["## Configuration", ""] + _config_lines(summary) + [""]
    md += [_prose("""Every statistic is over stable episodes only, with seeds as the
        replication unit (`washenv.evaluation.stats.estimators`: each seed's episodes are
        averaged first, then the seeds' means are bootstrapped); `mean [low, high]` is the
        mean with its 95 % bootstrap confidence interval."""), ""]

    cfg = summary.get("config") or {}
    spin = cfg.get("env_id") == SPIN_CONTROL_ID
    headline = format_headline_table(summary)
    if headline is not None:
        md += ["## The verdict: headline score (lower is better)", ""]
        formula = _spin_formula(cfg) if spin else _cycle_formula(cfg)
        md += [formula + ". " + _prose("""A policy's interval is over the evaluation
            loads; the columns `- B` are the paired difference from baseline B on the same
            (load, seed) episodes, mean [95 % bootstrap CI]: negative means better than B.
            An episode that ended in a catastrophe is charged the worst score on its
            load."""), ""]
        md += [headline, ""]
    md += normalized_lines(summary)
    poi = format_probability_table(summary)
    if poi is not None:
        md += [_prose("""P(X < B): the probability that X scores a lower (better)
            headline than baseline B on the same load, averaged over loads (rliable's
            probability of improvement on the negated costs; ties count half). Above 0.5,
            X tends to beat B. Runs: a baseline's one episode per load, a group's training
            seeds; the 95 % interval is rliable's stratified bootstrap over runs (with one
            run on each side it is the point). The IQM column above is rliable's too: the
            25 % trimmed mean with a stratified bootstrap CI over runs (a group: its seeds
            x loads)."""), ""]
        md += [poi, ""]
    md += gap_lines(summary)
    per_load = format_per_load_table(summary)
    if per_load is not None:
        md += ["### Headline score per load", "", "Every policy on every load (a group: "
               "the mean over its training seeds); columns sorted by the mean headline.",
               "", per_load, ""]
    if policy_groups(summary):
        md += [_prose("""Learned policies of one training config are one row or column
            in every table of this report (mean over training seeds, Student-t 95 % CI over
            the seeds); the same tables per model seed are in
            [per_seed.md](per_seed.md)."""), ""]

    if spin:
        md += ["## The spin: what it did to the laundry", ""]
        md += [_prose("""Per policy, over its episodes (mean [95 % CI]): the RMC left,
            the water removed, the top speed, the redistributions, the lumps' static and
            couple unbalance at the end (kg m; the couple |sum m r a e^{i angle}| at the
            drum's ends), and the catastrophes that ended spins early (walked, shook,
            knocked, tipped, unstable; each charged the score's catastrophe charge)."""),
               "", format_spin_table(summary, episodes), ""]
        return _finish(md, summary, episodes, out_dir, "the whole time budget")

    md += ["## J_v per signal (paper Table 3 layout)", ""]
    md += ["J_v = mean |K| over the run (eq. 23; lower is better). The paper's columns "
           "are its printed Table 3 (one run each).", ""]
    md += [format_table(summary), ""]

    results = format_results_table(summary)
    if results is not None:
        md += ["## Learned policies against the baselines", ""]
        md += [_prose("""A baseline's interval is over the evaluation episodes (loads); a
            learned policy's is a Student-t 95 % interval over its training seeds, each
            seed first averaged over the same episodes."""), ""]
        md += [results, ""]
        paired = format_paired_table(summary)
        if paired is not None:
            md += ["Paired on the same (load, seed) episodes (negative: lower J_v than the "
                   "rule):", "", paired, ""]
    md += ["## Improvement of J_v over uncontrolled (paper Table 4 layout)", ""]
    imp = format_improvement_table(summary)
    if imp is None:
        md += [_prose("""Not available: `uncontrolled` (level 0 held) was not evaluated,
            so there is no baseline for the improvement 100 (1 - J_v /
            J_v,uncontrolled)."""), ""]
    else:
        md += ["Improvement = 100 (1 - J_v / J_v,uncontrolled) in %, higher is better. "
               "The paper prints its Table 4 truncated to two decimals.", ""]
        md += [imp, ""]

    md += ["## J_omega (eq. 22)", ""]
    md += [_prose("""Mean walking threshold omega_walk over the run (rpm; higher is
        better). Paper-style: eq. 19 with Table 2 parameters and each element's commanded
        Table 1 force; measured: eq. 19 with the simulated suspension's actual
        forces."""), ""]
    md += [format_j_omega_table(summary), ""]
    md += [_prose(f"""Note: the paper's {PAPER_J_OMEGA_RPM:.1f} rpm cannot come from eq.
        19 with Table 2 parameters, which give about 120 rpm (level 0) to 144 rpm (level
        11); see the `washenv.metrics` docstring."""), ""]

    return _finish(md, summary, episodes, out_dir, "the whole profile")


def _finish(md: list[str], summary: Mapping[str, Any],
            episodes: Sequence[Mapping[str, str]], out_dir: Path,
            span: str) -> str:
    """Both tasks' reports end alike: the ground truth over ``span``, the unstable
    episodes, the figures."""
    md = md + _ground_truth_lines(summary, span) + _unstable_lines(summary, episodes)
    figs = _figure_links(out_dir)
    if figs:
        md += ["## Figures", ""] + figs
    return "\n".join(md).rstrip("\n") + "\n"


def _cycle_formula(cfg: Mapping[str, Any]) -> str:
    """SpinCycle's headline score, written out from its file (the run's ``score``)."""
    from washenv.score import DEFAULT_SCORE, HeadlineScore

    env = cfg.get("env")
    name = (env.get("score") if isinstance(env, Mapping) else None) or DEFAULT_SCORE
    if not isinstance(name, str):  # a score given inline: the run's config.json holds it
        return "headline = the run's own score (config.json: env.score) over the whole profile"
    sc = HeadlineScore.load(name)
    w = sc.weights
    return (f"headline = the {sc.name} score: {w['floor']:g} floor force RMS / "
            f"{sc.floor_force_ref_n:g} N + {w['walk']:g} slip / {sc.walk_tolerance_mm:g} mm + "
            f"{w['strike']:g} strike impulse / {sc.strike_impulse_ref_ns:g} N s over the whole "
            f"spin profile (`configs/score/{sc.name}.yaml`, frozen)")


def _spin_formula(cfg: Mapping[str, Any]) -> str:
    """SpinControl's score, written out from its file (the run's ``score``)."""
    from washenv.score import SPIN_SCORE, SpinScore

    env = cfg.get("env")
    name = (env.get("score") if isinstance(env, Mapping) else None) or SPIN_SCORE
    sc = SpinScore.load(name)
    lim, w = sc.limits, sc.weights
    return (f"headline = the {sc.name} score: {w['extraction']:g} (RMC at the end - "
            f"{sc.rmc_ref:g}) / {sc.rmc_scale:g} + {w['floor']:g} floor force RMS / "
            f"{sc.floor_force_ref_n:g} N + {w['walk']:g} slip / {sc.walk_tolerance_mm:g} mm "
            f"+ {w['strike']:g} strike impulse / {sc.strike_impulse_ref_ns:g} N s over the "
            f"whole time budget; a catastrophe (tipped, unstable, or past a limit: slip "
            f"{lim.slip_mm:g} mm, floor force RMS {lim.floor_force_rms_n:g} N, strike "
            f"impulse {lim.strike_impulse_ns:g} N s) ends the spin as wet as it came and "
            f"adds {sc.catastrophe_charge:g}, more than any whole spin within the limits "
            f"can score ({sc.whole_spin_bound():.2f}) (`configs/score/{sc.name}.yaml`, "
            "frozen)")


def _ground_truth_lines(summary: Mapping[str, Any], span: str) -> list[str]:
    return ["## Ground truth (what the paper could not measure)", "",
            f"From the simulator, over every physics step of {span}: floor "
            "force = RMS of the dynamic floor reaction (total minus static weight), "
            "IMU accel/rate = RMS true acceleration and angular rate at the IMU point, "
            "excursion = radial tub offset relative to the cabinet, strikes = contacts "
            "with the bump stop beyond the clearance (impulse = integral of its force, "
            "penetration past the clearance), slip = path length of the feet sliding on "
            "the floor, drift = net horizontal displacement of the cabinet, lift-off = "
            "time with at least one foot unloaded.", "", format_ground_truth_table(summary),
            ""]


def _unstable_lines(summary: Mapping[str, Any],
                    episodes: Sequence[Mapping[str, str]]) -> list[str]:
    return ["## Unstable episodes", "",
            "Unstable episodes (flagged by the harness: the simulation did not give "
            "meaningful metric values) are excluded from all statistics above, never "
            "averaged; they are counted here. Termination reasons are counted over all "
            "episodes of episodes.csv.", "", format_unstable_table(summary, episodes), ""]


def render_per_seed(out_dir: Path | str) -> str:
    """The text of ``per_seed.md``: the report's tables with one row or column per policy
    (each model seed its own), for runs with groups of learned policies."""
    out_dir = Path(out_dir)
    summary = load_summary(out_dir)
    episodes = read_episodes(out_dir / "episodes.csv", parse=False)
    md = ["# washenv evaluation: per model seed", "",
          f"Output directory: `{out_dir.name}`. The tables of [report.md](report.md) with "
          "every policy, each training seed of a learned config, as its own row or column; "
          "intervals over the evaluation episodes.", ""]
    headline = format_headline_table(summary, grouped=False)
    if headline is not None:
        md += ["## Headline score (lower is better)", "", headline, ""]
    poi = format_probability_table(summary, grouped=False)
    if poi is not None:
        md += ["## P(X < baseline) on the same loads", "", poi, ""]
    md += ["## J_v per signal (paper Table 3 layout)", "",
           format_table(summary, grouped=False), ""]
    imp = format_improvement_table(summary, grouped=False)
    if imp is not None:
        md += ["## Improvement of J_v over uncontrolled (paper Table 4 layout)", "", imp, ""]
    md += ["## J_omega (eq. 22)", "", format_j_omega_table(summary, grouped=False), ""]
    md += ["## Ground truth", "", format_ground_truth_table(summary, grouped=False), ""]
    md += ["## Unstable episodes", "", format_unstable_table(summary, episodes, grouped=False),
           ""]
    return "\n".join(md).rstrip("\n") + "\n"


def write_report(out_dir: Path | str) -> Path:
    """Write ``out_dir/report.md`` atomically and return its path.

    Reads ``out_dir/summary.json`` (FileNotFoundError naming it when missing, ValueError
    when malformed) and ``out_dir/episodes.csv`` if present. The text goes to a
    temporary file in ``out_dir`` that replaces ``report.md`` in one
    :func:`os.replace`, so a reader never sees a half-written report and no temporary
    file is left behind, even on error. When the summary has groups of learned policies,
    ``out_dir/per_seed.md`` (:func:`render_per_seed`) is written the same way.
    """
    out_dir = Path(out_dir)
    text = render_report(out_dir)
    target = out_dir / "report.md"
    if policy_groups(load_summary(out_dir)):
        atomic_write_text(out_dir / "per_seed.md", render_per_seed(out_dir))
    atomic_write_text(target, text)
    return target
