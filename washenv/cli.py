"""The ``washenv`` command line: a thin dispatcher over the library's modules."""

from __future__ import annotations

import argparse
import signal
import sys
import time
from collections.abc import Sequence
from pathlib import Path


def _spin(args: argparse.Namespace) -> int:
    import numpy as np

    from washenv.loads import LoadSpec
    from washenv.params import MachineParams
    from washenv.plant import Plant
    from washenv.profiles import SpinProfile

    params = MachineParams.from_preset(args.preset)
    profile = SpinProfile.ramp(args.start_rpm, args.end_rpm, args.duration)
    t0 = time.perf_counter()
    plant = Plant(params, LoadSpec(), profile)
    build = time.perf_counter() - t0
    plant.reset(np.random.default_rng(args.seed))
    plant.command(args.level)
    t1 = time.perf_counter()
    plant.advance(profile.duration)
    wall = time.perf_counter() - t1
    s = plant.truth.summary()
    print(f"spin cycle {profile.name}, preset {params.preset}, level {args.level} held, "
          f"seed {args.seed}")
    print(f"  peak tub excursion  {s['max_excursion_mm']:8.2f} mm "
          f"(clearance {1e3 * params.tub.clearance:.0f} mm)")
    print(f"  foot slip           {s['slip_mm']:8.3f} mm   drift {s['drift_mm']:.3f} mm   "
          f"yaw {s['yaw_deg']:.4f} deg")
    print(f"  lift-off            {s['lift_off_s']:8.3f} s")
    print(f"  final drum speed    {plant.drum_rpm():8.1f} rpm")
    print(f"  wall time           {wall:8.2f} s for {profile.duration:g} s simulated "
          f"({profile.duration / wall:.1f}x real time, {plant.step_count / wall:,.0f} "
          f"physics steps/s; build {1e3 * build:.0f} ms)")
    plant.close()
    return 0


def _env_kwargs(args: argparse.Namespace) -> dict:
    # Evaluation has one protocol: the whole profile (the env's default); walking,
    # lift-off and strikes are measured, never ended on.
    kw: dict = {"preset": args.preset, "control_period": args.control_period}
    if args.profile_duration is not None:
        kw["profile"] = {"ramp": {"duration": args.profile_duration}}
    return kw


def _raise_interrupt(signum: int, _frame: object) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


def _evaluate(args: argparse.Namespace) -> int:
    from pathlib import Path

    from tqdm import tqdm

    from washenv.evaluation.harness import EvalConfig, evaluate

    config = EvalConfig(policies=expand_policies(args.policy or DEFAULT_POLICIES),
                        loads=args.loads,
                        episodes=args.episodes, seed=args.seed, env_kwargs=_env_kwargs(args),
                        workers=args.workers, trust_model=args.trust_model,
                        backend=args.backend, ray_address=args.ray_address)
    bar = tqdm(total=None, unit="episode", desc="evaluate", disable=args.quiet)

    def progress(done: int, total: int) -> None:
        bar.total = total
        bar.n = done
        bar.refresh()

    t0 = time.perf_counter()
    # Explicit handlers: a process started in the background inherits SIGINT ignored, and
    # SIGTERM would otherwise kill it without the message below.
    previous = {signal.SIGINT: signal.signal(signal.SIGINT, signal.default_int_handler),
                signal.SIGTERM: signal.signal(signal.SIGTERM, _raise_interrupt)}
    try:
        evaluate(config, Path(args.out), overwrite=args.overwrite, resume=args.resume,
                 progress=progress)
    except KeyboardInterrupt:
        bar.close()
        print(f"interrupted: finished episodes are kept in {args.out}/episodes.csv; "
              "rerun with --resume to continue", file=sys.stderr)
        return 130
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    bar.close()
    _write_outputs(Path(args.out))
    print(f"{time.perf_counter() - t0:.0f} s wall, results in {args.out}/")
    return 0


def _write_outputs(out: Path) -> None:
    """Figures and report of a finished run, and the tables on the console."""
    import json

    from washenv.evaluation.figures import write_figures
    from washenv.evaluation.report import (
        format_headline_table,
        format_results_table,
        format_table,
        write_report,
    )

    write_figures(out)
    report = write_report(out)
    summary = json.loads((out / "summary.json").read_text())
    print(format_table(summary))
    for table in (format_results_table(summary), format_headline_table(summary)):
        if table is not None:
            print("\n" + table)
    print(f"report: {report}")


def _report(args: argparse.Namespace) -> int:
    """Rebuild summary.json, figures and report.md from a run's episodes.csv."""
    import json
    from pathlib import Path

    from washenv.evaluation.harness import read_episodes
    from washenv.evaluation.summary import write_summary

    out = Path(args.dir)
    rows = read_episodes(out / "episodes.csv")
    if not rows:
        raise ValueError(f"{out / 'episodes.csv'}: no such file or no episodes in it")
    config_path = out / "config.json"
    config = json.loads(config_path.read_text()) if config_path.is_file() else {}
    write_summary(out, rows, config)
    _write_outputs(out)
    return 0


def _rollout(args: argparse.Namespace) -> int:
    from pathlib import Path

    from washenv.evaluation.harness import Job, run_episode, slug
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
        raise ValueError(f"--load {args.load!r}: no such load in load set {args.loads!r}")
    job = Job(args.policy, matches[0].to_dict(), args.seed, record_trace=True)
    row, trace = run_episode(job, _env_kwargs(args), args.trust_model)
    for k in ("J_omega_paper_rpm", "J_omega_measured_rpm", "slip_mm", "lift_off_s",
              "max_excursion_mm", *(c for c in row if c.startswith("J_v_"))):
        print(f"  {k:22s} {row[k]}")
    if args.plot and trace is not None:
        from washenv.evaluation.figures import plot_trace

        out = Path(args.out)
        npz = out / f"{slug(args.policy)}__{row['load']}__{args.seed}.npz"
        atomic_write_npz(npz, trace)
        png = out / f"{slug(args.policy)}__{row['load']}__{args.seed}.png"
        plot_trace([npz], png)
        print(f"  plot: {png}")
    return 0


DEFAULT_POLICIES = ("uncontrolled", "rule", "rule:calibrated", "fixed:best", "schedule:tuned",
                    "resonance", "shipped")
MODELS_DIR = "models"


def expand_policies(specs: Sequence[str], models: str = MODELS_DIR) -> tuple[str, ...]:
    """``shipped`` stands for every exported model under ``models/`` (``ppo:models/NAME``)."""
    from pathlib import Path

    out: list[str] = []
    for spec in specs:
        if spec == "shipped":
            out += [f"ppo:{d.as_posix()}" for d in sorted(Path(models).glob("*"))
                    if (d / "model.json").is_file()]
        else:
            out.append(spec)
    return tuple(dict.fromkeys(out))


def _train(args: argparse.Namespace) -> int:
    from pathlib import Path

    from agents.train import StopFlag, TrainConfig, run_dir, train, train_sweep_on_ray

    config = TrainConfig.from_yaml(args.config)
    seeds = args.seed or [0]
    base = Path(args.out)
    if args.backend == "ray":
        summaries = train_sweep_on_ray(config, seeds, base, ray_address=args.ray_address,
                                       resume=args.resume, total_timesteps=args.timesteps)
        for s in summaries:
            print(f"{config.name} seed {s['seed']}: {s['timesteps']} steps in {s['wall_s']} s")
        return 0
    stop = StopFlag()
    previous = stop.install()
    try:
        for seed in seeds:
            out = run_dir(base, config, seed)
            s = train(config, seed, out, resume=args.resume, total_timesteps=args.timesteps,
                      progress=not args.quiet, stop=stop)
            if s["interrupted"]:
                print(f"interrupted at {s['timesteps']} of {s['total_timesteps']} steps: "
                      f"checkpoint saved in {out}; rerun with --resume to finish",
                      file=sys.stderr)
                return 130
            print(f"{config.name} seed {seed}: {s['timesteps']} steps in {s['wall_s']} s; "
                  f"best model {out / 'best'}")
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return 0


def _ship(args: argparse.Namespace) -> int:
    from pathlib import Path

    from agents.train import ship

    for run in args.run:
        print(f"shipped {run} -> {ship(Path(run), Path(args.models))}")
    return 0


def _tune(args: argparse.Namespace) -> int:
    from agents.tune import calibrate_headline, tune_baselines

    ref = calibrate_headline(args.split, args.seed, args.workers)
    if ref is not None:
        print(f"headline score calibrated on {args.split}: floor_force_ref_n = {ref:.3f} N")
    else:
        print("headline score already calibrated (frozen); not changed")
    choices = tune_baselines(args.split, args.seed, workers=args.workers,
                             results_dir=args.results)
    for alias, value in choices.items():
        print(f"  {alias:16s} {value}")
    return 0


def _bench(args: argparse.Namespace) -> int:
    from pathlib import Path

    from washenv.bench import BenchConfig, format_figures, run_benchmark, write_json

    config = BenchConfig(sim_seconds=args.seconds, resets=args.resets, workers=args.workers)
    log = (lambda _msg: None) if args.quiet else (lambda msg: print(msg, file=sys.stderr))
    figures = run_benchmark(config, log=log)
    print(format_figures(figures))
    if args.json:
        write_json(figures, Path(args.json))
        print(f"figures written to {args.json}")
    return 0


def _add_env_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--preset", default="realistic")
    p.add_argument("--control-period", type=float, default=0.6)
    p.add_argument("--profile-duration", type=float, default=None,
                   help="length of the 200 -> 900 rpm ramp (s); default 60")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--trust-model", action="store_true",
                   help="allow loading pickled SB3 model files (they can run code)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="washenv", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    spin = sub.add_parser("spin", help="run one spin cycle of the plant and print its ground truth")
    spin.add_argument("--preset", default="realistic")
    spin.add_argument("--level", type=int, default=0, help="damper level held (0-11)")
    spin.add_argument("--start-rpm", type=float, default=200.0)
    spin.add_argument("--end-rpm", type=float, default=900.0)
    spin.add_argument("--duration", type=float, default=60.0)
    spin.add_argument("--seed", type=int, default=0)
    spin.set_defaults(func=_spin)

    ev = sub.add_parser("evaluate", help="evaluate policies on a load set (CSV, JSON, report)")
    ev.add_argument("--policy", action="append",
                    help="repeatable: uncontrolled, rule, rule:bin=W, resonance, fixed:K, "
                         "random, ppo:PATH, shipped (every model in models/) "
                         f"(default: {', '.join(DEFAULT_POLICIES)})")
    ev.add_argument("--loads", default="test", help="load set name or YAML path")
    ev.add_argument("--episodes", type=int, default=None,
                    help="episodes per policy (default: one per load of a fixed set)")
    ev.add_argument("--workers", type=int, default=2,
                    help="worker processes (with a new local Ray instance: its CPUs)")
    ev.add_argument("--backend", default="process", choices=("process", "ray"),
                    help="where episodes run: local worker processes, or Ray tasks")
    ev.add_argument("--ray-address", default=None,
                    help="Ray cluster address (default: $RAY_ADDRESS, else a local instance)")
    ev.add_argument("--out", default="results/evaluate")
    ev.add_argument("--overwrite", action="store_true")
    ev.add_argument("--resume", action="store_true")
    ev.add_argument("--quiet", action="store_true")
    _add_env_args(ev)
    ev.set_defaults(func=_evaluate)

    ro = sub.add_parser("rollout", help="run one episode of one policy and show its trace")
    ro.add_argument("--policy", default="rule")
    ro.add_argument("--loads", default="test")
    ro.add_argument("--load", default=None, help="a load name of the set, or 'default'")
    ro.add_argument("--plot", action="store_true")
    ro.add_argument("--out", default="results/rollout")
    _add_env_args(ro)
    ro.set_defaults(func=_rollout)

    tr = sub.add_parser("train", help="train PPO agents (stable-baselines3) from configs/ppo/")
    tr.add_argument("--config", default="j_v", help="a name in configs/ppo/ or a YAML path")
    tr.add_argument("--seed", type=int, action="append",
                    help="repeatable: one run per seed (default 0)")
    tr.add_argument("--out", default="runs", help="runs go to OUT/CONFIG/seedN")
    tr.add_argument("--timesteps", type=int, default=None,
                    help="override the config's total_timesteps")
    tr.add_argument("--resume", action="store_true",
                    help="continue each run from its checkpoint to the same total")
    tr.add_argument("--backend", default="process", choices=("process", "ray"),
                    help="process: seeds one after another here; ray: one Ray task per seed")
    tr.add_argument("--ray-address", default=None)
    tr.add_argument("--quiet", action="store_true")
    tr.set_defaults(func=_train)

    sh = sub.add_parser("ship", help="copy finished runs' best models into models/")
    sh.add_argument("run", nargs="+", help="run directories (runs/CONFIG/seedN)")
    sh.add_argument("--models", default="models")
    sh.set_defaults(func=_ship)

    rp = sub.add_parser("report", help="rebuild summary.json, figures and report.md of a "
                                       "finished evaluation from its episodes.csv")
    rp.add_argument("dir", help="the evaluation's output directory")
    rp.set_defaults(func=_report)

    tu = sub.add_parser("tune", help="calibrate the headline score and select the tuned "
                                     "baselines on the validation split (writes configs/)")
    tu.add_argument("--split", default="validation",
                    help="a fixed load set; never a test split")
    tu.add_argument("--seed", type=int, default=0)
    tu.add_argument("--workers", type=int, default=2)
    tu.add_argument("--results", default=None,
                    help="keep the candidates' episodes here (default: a temporary folder)")
    tu.set_defaults(func=_tune)

    be = sub.add_parser("bench", help="measure env throughput against bare PyBullet stepping")
    be.add_argument("--seconds", type=float, default=20.0,
                    help="simulated seconds per throughput measurement")
    be.add_argument("--resets", type=int, default=1000)
    be.add_argument("--workers", type=int, default=2)
    be.add_argument("--json", default=None, help="also write the figures to this JSON file")
    be.add_argument("--quiet", action="store_true")
    be.set_defaults(func=_bench)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as exc:
        print(f"washenv: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
