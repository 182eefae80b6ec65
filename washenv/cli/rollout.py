"""``washenv rollout``: one episode of one policy, its numbers, and optionally its plot
and video."""

from __future__ import annotations

import argparse
import difflib
import re
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from washenv.cli.arguments import env_kwargs, policy_env_bindings

if TYPE_CHECKING:
    from washenv.evaluation.run.schema import EpisodeRow

#: What each termination reason of the env means (info["termination"]).
END_REASONS = {
    "walked": "the cabinet walked beyond max_walk",
    "lift_off": "a foot stayed off the floor longer than max_lift_off",
    "tub_strike": "the tub struck the bump stop",
    "tipped": "the cabinet tilted past max_tilt_deg: it tipped over",
}


def episode_end(row: EpisodeRow) -> str:
    """One line on how an episode ended: the whole profile, or early, and why."""
    detail: Mapping[str, Any] = row.detail or {}
    t_end, total = detail.get("t_end_s"), detail.get("profile_s")
    at = (f" at t = {t_end:.2f} s of {total:.2f} s" if isinstance(t_end, float)
          and isinstance(total, float) and t_end == t_end and total == total else "")
    steps = f"{row.steps} step{'' if row.steps == 1 else 's'}"
    if row.unstable:
        why = detail.get("unstable_reason") or "no reason given"
        return (f"ENDED EARLY{at}, after {steps}: the simulation became unstable ({why}); "
                "no metrics")
    reasons = [r for r in row.termination.split(";") if r]
    if reasons:
        why = "; ".join(f"{r} ({END_REASONS.get(r, 'see the env docstring')})"
                        for r in reasons)
        return f"ENDED EARLY{at}, after {steps}: {why}"
    return f"ran the whole profile ({steps}{at.replace(' at', ',')})"


#: A draw from a distribution set is named ``<set>-s<seed>-<index>``.
_DRAW = re.compile(r"^(?P<set>.+)-s(?P<seed>\d+)-(?P<index>\d+)$")


def find_load(name: str | None, loads: str | None) -> tuple[str, str | None, int | None]:
    """(load set, load name, episodes) of ``--load``: looked up in ``--loads`` when
    given, else in every load set (a name in two sets must be given with ``--loads``);
    a draw ``<set>-s<seed>-<index>`` of a distribution set names its own set. None
    names the first load of ``--loads`` (default: test); "default" the default load."""
    from washenv.loads import available_load_sets, load_set

    if name is None:
        return loads or "test", None, None
    if (m := _DRAW.match(name)) is not None and m["set"] in available_load_sets() and \
            (loads is None or loads == m["set"]) and load_set(m["set"]).kind != "fixed":
        return m["set"], name, int(m["index"]) + 1
    sets = [loads] if loads is not None else available_load_sets()
    found, known = [], []
    for set_name in sets:
        ls = load_set(set_name)
        if ls.kind == "fixed":
            names = [spec.name for spec in ls.loads]
            known += names
            if name in names:
                found.append(set_name)
    if len(found) == 1:
        return found[0], name, None
    if len(found) > 1:
        raise ValueError(f"--load {name!r} is in load sets {found}: say which with --loads")
    close = difflib.get_close_matches(name, known + ["default"], n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    where = f"load set {loads!r}" if loads is not None else "any load set"
    raise ValueError(f"--load {name!r}: no such load in {where}{hint} (washenv list loads; "
                     "'default' is the default load)")


def rollout_job(args: argparse.Namespace) -> Any:
    """The job of this rollout: the evaluation's job of the same policy, load and base
    seed (``evaluate --seed S`` gives load i of a set the seed S + i), so the episode is
    the same, bit for bit."""
    from washenv.evaluation.run.jobs import EvalConfig, Job, make_plan, policy_env
    from washenv.loads import LoadSpec
    from washenv.policy import make_policy

    bindings = policy_env_bindings(args)
    if args.load == "default":
        policy = make_policy(args.policy, trust_model=args.trust_model)
        env, _ = policy_env(args.policy, policy, env_kwargs(args), bindings.get(args.policy))
        return Job(args.policy, LoadSpec().to_dict(), args.seed, True, env,
                   trust_model=args.trust_model)
    set_name, name, episodes = find_load(args.load, args.loads)
    config = EvalConfig(policies=(args.policy,), loads=set_name, episodes=episodes,
                        seed=args.seed, load_names=() if name is None else (name,),
                        env_kwargs=env_kwargs(args), trust_model=args.trust_model,
                        policy_env=bindings)
    job = make_plan(config).jobs[0]
    return Job(job.policy, job.load, job.seed, True, job.env, job.env_id, job.trust_model)


def rollout_command(args: argparse.Namespace) -> int:
    from pathlib import Path

    from washenv.evaluation.run.episodes import run_episode
    from washenv.evaluation.run.schema import trace_stem
    from washenv.io import atomic_write_npz

    job = rollout_job(args)
    row, trace = run_episode(job)
    args.seed = job.seed  # the episode's own seed, for the messages and file names
    print(f"{args.policy} on load {row.load}, seed {args.seed}: {episode_end(row)}")
    m = row.metrics
    for k in ("headline", "J_omega_paper_rpm", "J_omega_measured_rpm", "slip_mm",
              "lift_off_s", "max_excursion_mm", "strikes",
              *(c for c in m if c.startswith("J_v_"))):
        if k in m:
            print(f"  {k:22s} {m[k]}")
    if args.plot and trace is not None:
        from washenv.evaluation.report.trace_figures import plot_trace

        out = Path(args.out)
        npz = out / f"{trace_stem(args.policy, row.load, args.seed)}.npz"
        atomic_write_npz(npz, trace)
        png = out / f"{trace_stem(args.policy, row.load, args.seed)}.png"
        plot_trace([npz], png)
        print(f"  plot: {png}")
    if args.video:
        from washenv.video import episode_frames, write_episode_gif

        frames, captions = episode_frames(job, trust_model=args.trust_model,
                                          scale=args.video_scale,
                                          exposure_s=args.video_exposure)
        gif = Path(args.out) / f"{trace_stem(args.policy, row.load, args.seed)}.gif"
        write_episode_gif(frames, gif, 10, captions=captions)
        print(f"  video: {gif} ({len(frames)} frames)")
    return 0
