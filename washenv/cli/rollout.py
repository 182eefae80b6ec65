"""``washenv rollout``: one episode of one policy, its numbers, and optionally its plot
and video."""

from __future__ import annotations

import argparse

from washenv.cli.arguments import env_kwargs

#: What each termination reason of the env means (info["termination"]).
END_REASONS = {
    "walked": "the cabinet walked beyond max_walk",
    "lift_off": "a foot stayed off the floor longer than max_lift_off",
    "tub_strike": "the tub struck the bump stop",
    "tipped": "the cabinet tilted past max_tilt_deg: it tipped over",
}


def episode_end(row: dict) -> str:
    """One line on how an episode ended: the whole profile, or early, and why."""
    detail = row.get("detail") or {}
    t_end, total = detail.get("t_end_s"), detail.get("profile_s")
    at = (f" at t = {t_end:.2f} s of {total:.2f} s" if isinstance(t_end, float)
          and isinstance(total, float) and t_end == t_end and total == total else "")
    steps = f"{row['steps']} step{'' if row['steps'] == 1 else 's'}"
    if row.get("unstable"):
        why = detail.get("unstable_reason") or "no reason given"
        return (f"ENDED EARLY{at}, after {steps}: the simulation became unstable ({why}); "
                "no metrics")
    reasons = [r for r in str(row.get("termination") or "").split(";") if r]
    if reasons:
        why = "; ".join(f"{r} ({END_REASONS.get(r, 'see the env docstring')})"
                        for r in reasons)
        return f"ENDED EARLY{at}, after {steps}: {why}"
    return f"ran the whole profile ({steps}{at.replace(' at', ',')})"


def rollout_command(args: argparse.Namespace) -> int:
    from pathlib import Path

    from washenv.evaluation.episode import run_episode
    from washenv.evaluation.jobs import Job, policy_env
    from washenv.evaluation.schema import trace_stem
    from washenv.io import atomic_write_npz
    from washenv.loads import LoadSpec, load_set

    try:
        loads = load_set(args.loads)
        matches = [spec for spec in loads.loads_for(len(loads) if loads.kind == "fixed" else 1,
                                                    args.seed)
                   if args.load in (None, spec.name)]
    except ValueError:
        matches = []
    if args.load == "default" or (args.load is None and not matches):
        matches = [LoadSpec()]
    if not matches:
        try:
            known = ", ".join(spec.name for spec in load_set(args.loads).loads)
        except ValueError:
            known = ""
        raise ValueError(f"--load {args.load!r}: no such load in load set {args.loads!r}"
                         + (f"; known: {known}, default" if known else ""))
    env = policy_env(args.policy, env_kwargs(args), model_env=args.model_env == "recorded")
    job = Job(args.policy, matches[0].to_dict(), args.seed, record_trace=True, env=env)
    row, trace = run_episode(job, env, args.trust_model)
    print(f"{args.policy} on load {row['load']}, seed {args.seed}: {episode_end(row)}")
    for k in ("headline", "J_omega_paper_rpm", "J_omega_measured_rpm", "slip_mm",
              "lift_off_s", "max_excursion_mm", "strikes",
              *(c for c in row if c.startswith("J_v_"))):
        print(f"  {k:22s} {row[k]}")
    if args.plot and trace is not None:
        from washenv.evaluation.trace_figures import plot_trace

        out = Path(args.out)
        npz = out / f"{trace_stem(args.policy, row['load'], args.seed)}.npz"
        atomic_write_npz(npz, trace)
        png = out / f"{trace_stem(args.policy, row['load'], args.seed)}.png"
        plot_trace([npz], png)
        print(f"  plot: {png}")
    if args.video:
        from washenv.video import episode_frames, write_episode_gif

        frames, captions = episode_frames(job, env, trust_model=args.trust_model)
        gif = Path(args.out) / f"{trace_stem(args.policy, row['load'], args.seed)}.gif"
        write_episode_gif(frames, gif, 10, captions=captions)
        print(f"  video: {gif} ({len(frames)} frames)")
    return 0
