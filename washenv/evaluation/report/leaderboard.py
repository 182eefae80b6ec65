"""The leaderboard (``docs/leaderboard.md``), generated from the committed results.

One table per task, one row per policy (a learned config: its seeds as one row), with
the env it ran in, its training budget and seeds, its score on each held-out split
(mean with its 95 % interval) and the gap it closes to the task's oracle. Every number
is read from ``docs/results/<split>/summary.json``; ``washenv leaderboard`` rewrites the
page and a test checks that the committed page is what the committed results give.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from washenv import ENV_ID, SPIN_CONTROL_ID
from washenv.evaluation.report.markdown import format_ci
from washenv.evaluation.report.tables import gap_unresolved_reason
from washenv.evaluation.run.schema import BASELINES

#: task -> (its env id, its splits in the order shown: in-distribution, then extrapolation)
TASKS: dict[str, tuple[str, tuple[str, ...]]] = {
    ENV_ID.split("/")[1]: (ENV_ID, ("test-id", "test")),
    SPIN_CONTROL_ID.split("/")[1]: (SPIN_CONTROL_ID, ("spin-test-id", "spin-test")),
}
ORACLE = "oracle"


def _ci(stat: Mapping[str, Any] | None) -> str:
    if not isinstance(stat, Mapping) or not isinstance(stat.get("mean"), int | float):
        return ""
    m = float(stat["mean"])
    d = 2 if abs(m) < 100 else 1
    lo, hi = stat.get("ci_low"), stat.get("ci_high")
    if not isinstance(lo, int | float) or not isinstance(hi, int | float):
        return f"{m:.{d}f}"
    return f"{m:.{d}f} [{lo:.{d}f}, {hi:.{d}f}]"


def _timing(entry: Mapping[str, Any] | None, spin: bool) -> str:
    """What a policy observed and when it acted, from config.json's policy_env."""
    if spin:
        return "0.3 s (the task's)"
    env = (entry or {}).get("env") or {}
    cp, ip = env.get("control_period", 0.6), env.get("imu_period", 0.3)
    return f"{cp:g} s, IMU {ip:g} s, history {env.get('history', 2)}"


def _entries(summary: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """label -> what a row shows of it: score, normalised score, env, budget, seeds, gap
    closed."""
    groups = summary.get("groups") or {}
    grouped = {m for g in groups.values() for m in g["policies"]}
    envs = (summary.get("config") or {}).get("policy_env") or {}
    spin = (summary.get("config") or {}).get("env_id") == TASKS["SpinControl-v1"][0]
    gaps = ((summary.get("gap_closed") or {}).get("entries")) or {}
    norms = ((summary.get("normalized") or {}).get("entries")) or {}
    pois = summary.get("probability_of_improvement") or {}
    out: dict[str, dict[str, Any]] = {}
    for p, stats in (summary.get("policies") or {}).items():
        if p in grouped:
            continue
        out[p] = {"score": stats.get("headline"), "seeds": "", "budget": "",
                  "env": "privileged" if p == ORACLE else _timing(envs.get(p), spin),
                  "gap": gaps.get(p), "norm": norms.get(p), "poi": pois.get(p)}
    for label, g in groups.items():
        first = g["policies"][0]
        out[label] = {"score": (g.get("metrics") or {}).get("headline"),
                      "seeds": str(len(g.get("training_seeds") or g["policies"])),
                      "budget": f"{int(g['budget_steps']):,}" if g.get("budget_steps") else "",
                      "env": _timing(envs.get(first), spin),
                      "gap": gaps.get(label), "norm": norms.get(label),
                      "poi": pois.get(label)}
    return out


def _gap(entry: Mapping[str, Any] | None) -> str:
    if not isinstance(entry, Mapping) or not isinstance(entry.get("gap_closed"), int | float):
        return ""
    if "n_seeds" in entry:
        return _ci({"mean": entry["gap_closed"], "ci_low": entry.get("ci_low"),
                    "ci_high": entry.get("ci_high")})
    return f"{float(entry['gap_closed']):.2f}"


def _norm(entry: Mapping[str, Any] | None, stat: str = "iqm") -> str:
    """A row's normalised ``stat`` with its stratified bootstrap interval, one decimal:
    the IQM, or the optimality gap (rliable's: the mean shortfall below the oracle's 100;
    the loads an IQM trims, a catastrophe among them, weigh in full)."""
    n = (entry or {}).get("norm")
    if not isinstance(n, Mapping) or not isinstance(n.get(stat), int | float):
        return ""
    lo, hi = n.get(f"{stat}_ci_low"), n.get(f"{stat}_ci_high")
    if not isinstance(lo, int | float) or not isinstance(hi, int | float):
        return f"{n[stat]:.1f}"
    return f"{n[stat]:.1f} [{lo:.1f}, {hi:.1f}]"


def _ood_gap(row: Mapping[str, Any], splits: tuple[str, ...]) -> str:
    """The normalised IQM in distribution minus out of it (a positive gap: the row loses
    that much of the way to the oracle on loads it never trained on); "within noise (d)"
    where the two splits' intervals overlap (a conservative check: the splits' loads are
    not paired), unless both are exact (the oracle's, the reference's)."""
    if len(splits) != 2:
        return ""
    norms = [((row.get(s) or {}).get("norm") or {}) for s in splits]
    if not all(isinstance(n.get("iqm"), int | float) for n in norms):
        return ""
    d = f"{float(norms[0]['iqm']) - float(norms[1]['iqm']):.1f}"
    bounds = [b for n in norms for k in ("iqm_ci_low", "iqm_ci_high")
              if isinstance(b := n.get(k), int | float)]
    if len(bounds) != 4:
        return d
    lo0, hi0, lo1, hi1 = (float(b) for b in bounds)
    exact = lo0 == hi0 and lo1 == hi1
    return d if exact or hi0 < lo1 or hi1 < lo0 else f"within noise ({d})"


def best_baseline(summary: Mapping[str, Any]) -> str | None:
    """The split's best classical baseline (the lowest mean score): gap closed's B."""
    b = (summary.get("gap_closed") or {}).get("baseline")
    return str(b) if b else None


def _poi(entry: Mapping[str, Any] | None, baseline: str | None) -> str:
    """rliable's probability that the row scores better than ``baseline``, P(X < B), with
    its stratified bootstrap interval where it has one (a learned row's, over seeds)."""
    poi = (((entry or {}).get("poi") or {}).get(baseline or "")) or {}
    if not isinstance(poi.get("p"), int | float):
        return ""
    lo, hi = poi.get("ci_low"), poi.get("ci_high")
    if isinstance(lo, int | float) and isinstance(hi, int | float) and lo != hi:
        return f"{poi['p']:.2f} [{lo:.2f}, {hi:.2f}]"
    return f"{poi['p']:.2f}"


def gap_resolved(summary: Mapping[str, Any]) -> bool:
    """Whether a split's gap closed has a resolved denominator (its CI excludes zero)."""
    gap = summary.get("gap_closed")
    return isinstance(gap, Mapping) and bool(gap.get("resolved"))


def within_noise(summary: Mapping[str, Any], split: str) -> str:
    """The line that stands for an unresolved gap-closed column."""
    g = summary.get("gap_closed") or {}
    return (f"Gap closed on `{split}`: within noise (B - oracle = {g['gap']:.3g} "
            f"[{g['gap_ci_low']:.3g}, {g['gap_ci_high']:.3g}], B = {g['baseline']}: "
            f"{gap_unresolved_reason(g)}).")


def gap_line(summary: Mapping[str, Any], split: str) -> str:
    """What a split's gap closed is: within noise, or resolved (each row's in the
    detail)."""
    if not gap_resolved(summary):
        return within_noise(summary, split)
    g = summary["gap_closed"]
    return (f"Gap closed on `{split}`: B - oracle = {g['gap']:.3g} [{g['gap_ci_low']:.3g}, "
            f"{g['gap_ci_high']:.3g}], B = {g['baseline']}: resolved; each row's gap closed "
            "is in the detail.")


def _with_seeds(label: str, seeds: str) -> str:
    """A learned row's name with its number of training seeds."""
    if not seeds:
        return label
    return f"{label} ({seeds} seed{'' if seeds == '1' else 's'})"


def _task_rows(results: Path, task: str) -> tuple[dict[str, Any], dict[str, dict[str, Any]],
                                                 Any] | None:
    """A task's summaries by split, its rows by label and their sort key (the first
    split's normalised IQM, then its mean score), or None without results."""
    splits = TASKS[task][1]
    summaries = {s: json.loads((results / s / "summary.json").read_text())
                 for s in splits if (results / s / "summary.json").is_file()}
    if not summaries:
        return None
    rows: dict[str, dict[str, Any]] = {}
    for split, summary in summaries.items():
        for label, entry in _entries(summary).items():
            row = rows.setdefault(label, {"env": entry["env"], "budget": entry["budget"],
                                          "seeds": entry["seeds"]})
            row[split] = entry
    first = splits[0] if splits[0] in summaries else next(iter(summaries))

    def key(label: str) -> tuple[float, float]:
        entry = rows[label].get(first) or {}
        n = (entry.get("norm") or {}).get("iqm")
        v = (entry.get("score") or {}).get("mean")
        return (-float(n) if isinstance(n, int | float) else math.inf,
                float(v) if isinstance(v, int | float) and math.isfinite(v) else math.inf)

    return summaries, rows, key


def _table(summaries: Mapping[str, Any], rows: Mapping[str, dict[str, Any]], key: Any, *,
           setup: bool) -> list[str]:
    """A task's main table: each policy's normalised score (IQM) on both splits, the
    out-of-distribution gap between them, the optimality gap on each, the probability of
    improvement over the best baseline in distribution, then (``setup``) its env, budget
    and seeds, and its score on each split."""
    splits = tuple(summaries)
    best = best_baseline(summaries[splits[0]])
    head = ["policy", *(f"normalised ({s})" for s in splits),
            *(["OOD gap"] if len(splits) == 2 else []),
            *(f"optimality gap ({s})" for s in splits),
            *([f"P(better than {best}) ({splits[0]})"] if best else []),
            *(["env (timing)", "training steps", "seeds"] if setup else []),
            *(f"score ({s})" for s in splits)]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join([":--"] + ["--:"] * (len(head) - 1))
             + "|"]
    for label in sorted(rows, key=key):
        r = rows[label]
        first = r.get(splits[0])
        cells = [label if setup else _with_seeds(label, r["seeds"]),
                 *(_norm(r.get(s)) for s in splits),
                 *([_ood_gap(r, splits)] if len(splits) == 2 else []),
                 *(_norm(r.get(s), "optimality_gap") for s in splits),
                 *([_poi(first, best) if label != best else "(B)"] if best else []),
                 *([str(r["env"]), r["budget"], r["seeds"]] if setup else []),
                 *(_ci((r.get(s) or {}).get("score")) for s in splits)]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def compact(results: Path, task: str) -> str:
    """The README's table of a task (:func:`_table` without the env, budget and seeds:
    a learned row's name carries its seeds)."""
    table = _task_rows(results, task)
    if table is None:
        raise ValueError(f"leaderboard: no committed results for {task} under {results}")
    summaries, rows, key = table
    return "\n".join(_table(summaries, rows, key, setup=False)) + "\n"


def _worst(summary: Mapping[str, Any], label: str) -> str:
    """The load a row scores worst on (its mean over the load's episodes and, for a learned
    config, its seeds), from the summary's per-load table."""
    per_load = summary.get("per_load") or {}
    scores = {load: float(v[label]) for load, v in per_load.items()
              if isinstance(v, Mapping) and isinstance(v.get(label), int | float)}
    if not scores:
        return ""
    load = max(scores, key=lambda k: scores[k])
    return f"{load}: {scores[load]:.2f}"


def _iqm(summary: Mapping[str, Any], label: str) -> str:
    group = (summary.get("groups") or {}).get(label)
    if isinstance(group, Mapping):
        s = group.get("headline_iqm") or {}
    else:
        s = (((summary.get("policies") or {}).get(label) or {}).get("headline")) or {}
    return _ci({"mean": s.get("iqm"), "ci_low": s.get("iqm_ci_low"),
                "ci_high": s.get("iqm_ci_high")})


def detail(results: Path, task: str) -> str:
    """The README's full table of a task, one per split: each row's normalised score
    (IQM and mean), its mean and IQM score over the split's loads with their 95 %
    intervals, its worst load and, where its denominator is resolved, the gap it closes;
    then each learned config against every baseline: the paired difference (its score
    minus the baseline's on the same episodes; a t-interval over training seeds) and
    rliable's probability of improvement P(config < baseline)."""
    table = _task_rows(results, task)
    if table is None:
        raise ValueError(f"leaderboard: no committed results for {task} under {results}")
    summaries, rows, key = table
    lines: list[str] = []
    for split, summary in summaries.items():
        gap = gap_resolved(summary)
        head = ["policy", "normalised IQM", "normalised mean", "mean", "IQM",
                "worst load"] + (["gap closed"] if gap else [])
        lines += [f"`{split}`:", "", "| " + " | ".join(head) + " |",
                  "|" + "|".join([":--"] + ["--:"] * (len(head) - 1)) + "|"]
        for label in sorted(rows, key=key):
            entry = rows[label].get(split)
            if entry is None:
                continue
            name = _with_seeds(label, rows[label]["seeds"])
            norm_mean = (entry.get("norm") or {}).get("mean")
            cells = [name, _norm(entry),
                     f"{norm_mean:.1f}" if isinstance(norm_mean, int | float) else "",
                     _ci(entry.get("score")), _iqm(summary, label),
                     _worst(summary, label)] + ([_gap(entry.get("gap"))] if gap else [])
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
        if summary.get("gap_closed") and not gap:
            lines += [within_noise(summary, split), ""]
    learned = sorted({g for s in summaries.values() for g in (s.get("groups") or {})})
    for label in learned:
        bases = [b for b in BASELINES if any(
            b in ((s.get("groups") or {}).get(label, {}).get("headline_minus") or {})
            for s in summaries.values())]
        lines += [f"{label} minus each baseline (paired, 95 % CI over training seeds; "
                  "P = probability of improvement):", "",
                  "| split | " + " | ".join(bases) + " |",
                  "|:--|" + "--:|" * len(bases)]
        for split, summary in summaries.items():
            group = (summary.get("groups") or {}).get(label) or {}
            poi = (summary.get("probability_of_improvement") or {}).get(label) or {}
            cells = []
            for b in bases:
                d = (group.get("headline_minus") or {}).get(b)
                p = (poi.get(b) or {}).get("p")
                cells.append(format_ci(d) + (f"; P {float(p):.2f}" if isinstance(p, int | float)
                                       else ""))
            lines.append(f"| {split} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines).rstrip("\n") + "\n"


#: The README's generated blocks: ``<!-- results:TASK -->`` (the compact table of both
#: splits) and ``<!-- results:TASK:detail -->`` (:func:`detail`), each closed by
#: ``<!-- /results -->``.
BLOCK_START, BLOCK_END = "<!-- results:{task} -->", "<!-- /results -->"
BLOCKS = {"": compact, ":detail": detail}


def readme_with_results(text: str, results: Path) -> str:
    """``text`` (a README) with each results block rewritten from the committed results."""
    for task in TASKS:
        for suffix, table in BLOCKS.items():
            start = BLOCK_START.format(task=task + suffix)
            if start not in text:
                continue
            head, _, rest = text.partition(start)
            _, end, tail = rest.partition(BLOCK_END)
            if not end:
                raise ValueError(f"README: {start} has no {BLOCK_END}")
            text = head + start + "\n" + table(results, task) + BLOCK_END + tail
    return text


def render(results: Path) -> str:
    """The page for the results under ``results`` (``docs/results``)."""
    lines = ["# Leaderboard", "",
             "What this page is for: every evaluated policy of each task on its held-out "
             "splits, from the committed results (`docs/results/<split>/summary.json`). "
             "Generated by `washenv leaderboard`; do not edit. Scores are each task's "
             "headline score (lower is better): a baseline's interval is a 95 % bootstrap "
             "over the split's episodes, a learned config's a Student-t 95 % interval over "
             "its training seeds. Normalised: per load 100 (J_ref - J) / (J_ref - J_oracle), "
             "0 the task's no-control reference (SpinCycle: uncontrolled; SpinControl: "
             "holding the 93 rpm plateau), 100 the privileged oracle (an upper reference, "
             "not a competitor); the IQM over runs x loads with a 95 % stratified "
             "bootstrap CI. OOD gap: the normalised IQM in distribution minus out of it, "
             "\"within noise\" where the two intervals overlap. Optimality gap: rliable's, "
             "the mean shortfall below 100 (the loads an IQM trims weigh in full). P: "
             "rliable's probability of improvement over the split's best baseline B, "
             "P(X < B). Gap closed is (B - X) / (B - oracle) on the split, B the best "
             "baseline, printed only where B - oracle is resolved (its paired CI excludes "
             "zero and it is at least 1 % of B); otherwise \"within noise\".", ""]
    for task in TASKS:
        table = _task_rows(results, task)
        if table is None:
            continue
        summaries, rows, key = table
        lines += [f"## {task}", "", *_table(summaries, rows, key, setup=True), ""]
        lines += [line for s in summaries if summaries[s].get("gap_closed")
                  for line in (gap_line(summaries[s], s), "")]
        lines += [f"### {task}: the detail", "", detail(results, task)]
    lines += ["## Adding a row", "",
              "1. Evaluate your policy on both held-out splits of its task, beside the "
              "baselines: add `--policy ppo:models/NAME` (or `ppo:FILE.zip`, which needs its "
              "env: an rl-zoo3 sidecar `FILE/args.yml` and `FILE/vecnormalize.pkl`, or "
              "`--policy-env`) to the policies the split's directory already holds (its "
              "config.json lists them) and pass `--resume`: only the new episodes run.", "",
              "   ```bash",
              "   washenv evaluate --loads test-id --out docs/results/test-id --resume "
              "--policy uncontrolled --policy rule ... --policy ppo:models/NAME",
              "   ```", "",
              "   Then the same with `--loads test` (SpinControl: `--loads spin-test-id`, one "
              "episode per load, and `--loads spin-test` with `--episodes 30`: each load on "
              "two seeds).", "",
              "2. `washenv leaderboard` rewrites this page; commit it with the results "
              "directories (episodes.csv, summary.json, report.md, figures/) and, for a "
              "learned policy, its export in `models/NAME` (policy.pt, model.json).", ""]
    return "\n".join(lines).rstrip("\n") + "\n"


def write(results: Path, out: Path, readme: Path | None = None) -> Path:
    """Rewrite the leaderboard page and, with ``readme``, that file's results blocks."""
    from washenv.io import atomic_write_text

    atomic_write_text(out, render(results))
    if readme is not None:
        atomic_write_text(readme, readme_with_results(readme.read_text(), results))
    return out
