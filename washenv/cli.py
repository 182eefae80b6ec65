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


def _yaml_numbers(value: object) -> object:
    """YAML 1.1 reads ``1e7`` as a string; a number is meant."""
    import re

    if isinstance(value, str) and re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+",
                                               value.strip()):
        return float(value)
    if isinstance(value, list):
        return [_yaml_numbers(v) for v in value]
    if isinstance(value, dict):
        return {k: _yaml_numbers(v) for k, v in value.items()}
    return value


def parse_env_pairs(pairs: Sequence[str]) -> dict:
    """``--env KEY=VALUE`` pairs as env kwargs; each VALUE is YAML (``history=3``,
    ``window_rms=true``, ``terminate_on=[walked]``). A dotted key nests
    (``profile.ramp.duration=3``), except below ``overrides``, which takes dotted plant
    parameter names itself (``overrides.cabinet.foot_mu=0.4``)."""
    from washenv.params import load_yaml_text

    out: dict = {}
    for pair in pairs:
        key, sep, text = pair.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ValueError(f"--env {pair!r}: expected KEY=VALUE (e.g. --env history=3)")
        # the project's one YAML parser: a duplicate key in a flow mapping is refused too
        value = _yaml_numbers(load_yaml_text(text, f"--env {pair!r}: VALUE"))
        head, _, rest = key.partition(".")
        parts = [head, rest] if head == "overrides" and rest else key.split(".")
        node = out
        for part in parts[:-1]:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ValueError(f"--env {pair!r}: {part!r} was already given a value")
            node = child
        node[parts[-1]] = value
    return out


def _env_kwargs(args: argparse.Namespace) -> dict:
    """The env arguments of the command line: ``--env-config``'s file, then ``--env``
    pairs, then the explicit flags (each later one wins). Evaluation has one protocol:
    the whole profile (the env's default); walking, lift-off and strikes are measured,
    never ended on."""
    kw: dict = {}
    if getattr(args, "env_config", None):
        from washenv.envs.spin_cycle_v0 import load_env_config

        kw.update(load_env_config(args.env_config))
    kw.update(parse_env_pairs(getattr(args, "env", None) or ()))
    if args.preset is not None:
        kw["preset"] = args.preset
    if args.control_period is not None:
        kw["control_period"] = args.control_period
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
                        loads=args.loads, load_names=tuple(args.load or ()),
                        episodes=args.episodes, seed=args.seed, env_kwargs=_env_kwargs(args),
                        workers=args.workers, trust_model=args.trust_model,
                        backend=args.backend, ray_address=args.ray_address,
                        model_env=args.model_env == "recorded",
                        max_retries=args.max_retries)
    # The bar appears with the first finished episode (planning errors come before any),
    # and is cleared before an error is printed, so the message stands on its own line.
    bars: list = []

    def progress(done: int, total: int) -> None:
        if not bars:
            bars.append(tqdm(total=total, unit="episode", desc="evaluate",
                             disable=args.quiet))
        bar = bars[0]
        bar.total = total
        bar.n = done
        bar.refresh()

    def close_bar(clear: bool = False) -> None:
        for bar in bars:
            if clear:
                bar.leave = False
            bar.close()
        bars.clear()

    t0 = time.perf_counter()
    # Explicit handlers: a process started in the background inherits SIGINT ignored, and
    # SIGTERM would otherwise kill it without the message below.
    previous = {signal.SIGINT: signal.signal(signal.SIGINT, signal.default_int_handler),
                signal.SIGTERM: signal.signal(signal.SIGTERM, _raise_interrupt)}
    try:
        evaluate(config, Path(args.out), overwrite=args.overwrite, resume=args.resume,
                 progress=progress)
    except KeyboardInterrupt:
        close_bar()
        print(f"interrupted: finished episodes are kept in {args.out}/episodes.csv; "
              "rerun with --resume to continue", file=sys.stderr)
        return 130
    except BaseException:
        close_bar(clear=True)
        raise
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    close_bar()
    _write_outputs(Path(args.out))
    print(f"{time.perf_counter() - t0:.0f} s wall, results in {args.out}/")
    return 0


def _write_outputs(out: Path) -> None:
    """Figures and report of a finished run, and the tables on the console."""
    import json

    from washenv.evaluation.figures import write_figures
    from washenv.evaluation.report import (
        format_headline_table,
        format_probability_table,
        format_results_table,
        format_table,
        write_report,
    )

    write_figures(out)
    report = write_report(out)
    summary = json.loads((out / "summary.json").read_text())
    print(format_table(summary))  # learned policies grouped per config; per seed: per_seed.md
    for table in (format_results_table(summary), format_headline_table(summary),
                  format_probability_table(summary)):
        if table is not None:
            print("\n" + table)
    print(f"report: {report}")
    if (out / "per_seed.md").is_file():
        print(f"per model seed: {out / 'per_seed.md'}")


def _report(args: argparse.Namespace) -> int:
    """Rebuild summary.json, figures and report.md from a run's episodes.csv."""
    import json
    from pathlib import Path

    from washenv.evaluation.harness import check_summary_file, read_episodes
    from washenv.evaluation.summary import write_summary

    out = Path(args.dir)
    rows = read_episodes(out / "episodes.csv")
    check_summary_file(out / "summary.json")  # a damaged one is left for inspection
    if not rows:
        raise ValueError(f"{out / 'episodes.csv'}: no such file or no episodes in it")
    config_path = out / "config.json"
    config = json.loads(config_path.read_text()) if config_path.is_file() else {}
    write_summary(out, rows, config)
    _write_outputs(out)
    return 0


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


def _rollout(args: argparse.Namespace) -> int:
    from pathlib import Path

    from washenv.evaluation.harness import Job, policy_env, run_episode, slug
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
    env = policy_env(args.policy, _env_kwargs(args), model_env=args.model_env == "recorded")
    job = Job(args.policy, matches[0].to_dict(), args.seed, record_trace=True, env=env)
    row, trace = run_episode(job, env, args.trust_model)
    print(f"{args.policy} on load {row['load']}, seed {args.seed}: {episode_end(row)}")
    for k in ("headline", "J_omega_paper_rpm", "J_omega_measured_rpm", "slip_mm",
              "lift_off_s", "max_excursion_mm", "strikes",
              *(c for c in row if c.startswith("J_v_"))):
        print(f"  {k:22s} {row[k]}")
    if args.plot and trace is not None:
        from washenv.evaluation.figures import plot_trace

        out = Path(args.out)
        npz = out / f"{slug(args.policy)}__{row['load']}__{args.seed}.npz"
        atomic_write_npz(npz, trace)
        png = out / f"{slug(args.policy)}__{row['load']}__{args.seed}.png"
        plot_trace([npz], png)
        print(f"  plot: {png}")
    if args.video:
        from washenv.video import episode_frames, write_episode_gif

        frames, captions = episode_frames(job, env, trust_model=args.trust_model)
        gif = Path(args.out) / f"{slug(args.policy)}__{row['load']}__{args.seed}.gif"
        write_episode_gif(frames, gif, 10, captions=captions)
        print(f"  video: {gif} ({len(frames)} frames)")
    return 0


DEFAULT_POLICIES = ("uncontrolled", "rule", "rule:calibrated", "fixed:best", "schedule:tuned",
                    "resonance", "shipped")


def _shipped_models_dir() -> Path:
    """The shipped models: package data ``washenv.models`` (the repo's ``models/``)."""
    from washenv.params import package_data_dir

    return package_data_dir("washenv.models", "models")


MODELS_DIR = _shipped_models_dir()


def expand_policies(specs: Sequence[str], models: str | Path = MODELS_DIR) -> tuple[str, ...]:
    """``shipped`` stands for every exported model in ``models`` (default: the shipped
    ones), as ``ppo:DIR``: DIR relative to the working directory when it lies under it
    (``ppo:models/NAME`` run in a checkout), else absolute (an installed wheel's
    site-packages), so the spec resolves from wherever the run started. Warns when
    ``shipped`` finds no model."""
    import warnings

    out: list[str] = []
    for spec in specs:
        if spec == "shipped":
            found = [d for d in sorted(Path(models).glob("*")) if (d / "model.json").is_file()]
            if not found:
                warnings.warn(f"policy 'shipped': no exported model (DIR/model.json) in "
                              f"{models}; it adds no policy", stacklevel=2)
            for d in found:
                try:
                    d = d.relative_to(Path.cwd())
                except ValueError:
                    pass
                out.append(f"ppo:{d.as_posix()}")
        else:
            out.append(spec)
    return tuple(dict.fromkeys(out))


def _list(args: argparse.Namespace) -> int:
    from washenv import listing

    if args.what == "models":
        print(listing.list_models(MODELS_DIR))
    else:
        print(getattr(listing, f"list_{args.what}")())
    return 0


def _train(args: argparse.Namespace) -> int:
    from pathlib import Path

    from agents.train import (
        EXIT_WORKER_DIED,
        EnvWorkerDied,
        StopFlag,
        TrainConfig,
        run_dir,
        train,
        train_sweep_on_ray,
    )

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
            try:
                s = train(config, seed, out, resume=args.resume,
                          total_timesteps=args.timesteps, progress=not args.quiet, stop=stop)
            except EnvWorkerDied as exc:  # the last complete rollout is checkpointed
                print(f"washenv: error: {exc}", file=sys.stderr)
                return EXIT_WORKER_DIED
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

    if args.from_json:
        import json

        figures = json.loads(Path(args.from_json).read_text())
    else:
        config = BenchConfig(sim_seconds=args.seconds, resets=args.resets,
                             workers=args.workers)
        log = (lambda _msg: None) if args.quiet else (lambda msg: print(msg, file=sys.stderr))
        figures = run_benchmark(config, log=log)
    print(format_figures(figures))
    if args.json:
        write_json(figures, Path(args.json))
        print(f"figures written to {args.json}")
    if args.readme:
        from washenv.bench import update_readme

        update_readme(Path(args.readme), figures)
        print(f"performance table of {args.readme} regenerated")
    return 0


def _add_env_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--env-config", default=None, metavar="NAME|PATH",
                   help="a file of env keyword arguments: a name in configs/env/ (paper, "
                        "rl) or a YAML path (default: the env's defaults, the paper's timing)")
    p.add_argument("--env", action="append", default=None, metavar="KEY=VALUE",
                   help="repeatable: one env keyword argument, VALUE parsed as YAML, over "
                        "--env-config (e.g. --env history=3 --env window_rms=true; "
                        "--env overrides.cabinet.foot_mu=0.4)")
    p.add_argument("--model-env", default="recorded", choices=("recorded", "given"),
                   help="recorded (default): a ppo:DIR export observes and acts as its "
                        "model.json records (control_period, imu_period, history, raw_imu, "
                        "window_rms, per_side), the rest of the env as given; given: it "
                        "runs in the env given here like every other policy")
    p.add_argument("--preset", default=None, help="plant preset (default: realistic)")
    p.add_argument("--control-period", type=float, default=None,
                   help="seconds per decision (default: --env-config's, else 0.6)")
    p.add_argument("--profile-duration", type=float, default=None,
                   help="length of the 200 -> 900 rpm ramp (s); default 60")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--trust-model", action="store_true",
                   help="allow loading pickled SB3 model files (ppo:FILE.zip; they can run "
                        "code); give such a model its env with --env-config / --env")


def build_parser() -> argparse.ArgumentParser:
    from washenv.listing import LIST_WHAT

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
    ev.add_argument("--load", action="append", default=None, metavar="NAME",
                    help="repeatable: run only this load of the set, with the seed it has "
                         "in a whole run (see washenv list loads)")
    ev.add_argument("--episodes", type=int, default=None,
                    help="episodes per policy (default: one per load of a fixed set, 10 "
                         "draws of a distribution; a fixed set cycles its loads)")
    ev.add_argument("--workers", type=int, default=2,
                    help="worker processes (with a new local Ray instance: its CPUs)")
    ev.add_argument("--max-retries", type=int, default=2,
                    help="reruns of an episode whose worker process died (default 2); "
                         "summary.json's 'retries' counts them")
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
    ro.add_argument("--video", action="store_true",
                    help="also write the episode as an animated GIF (one frame per step)")
    ro.add_argument("--out", default="results/rollout")
    _add_env_args(ro)
    ro.set_defaults(func=_rollout)

    ls = sub.add_parser("list", help="list load sets, policies, configs or shipped models")
    ls.add_argument("what", choices=LIST_WHAT,
                    help="loads: load sets and their loads; policies: the policy spec "
                         "grammar and the tuned aliases; configs: env and PPO configs; "
                         "models: the shipped models")
    ls.set_defaults(func=_list)

    tr = sub.add_parser("train", help="train PPO agents (stable-baselines3) from configs/ppo/",
                        description="Exit status: 0 finished; 2 bad input (a config, or a "
                                    "truncated/corrupt checkpoint on --resume: nothing is "
                                    "overwritten); 3 an env worker process died (the last "
                                    "complete rollout is checkpointed: --resume); 130 SIGINT "
                                    "or SIGTERM (checkpointed: --resume).")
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
    be.add_argument("--from-json", default=None,
                    help="do not measure: read the figures of an earlier run from this JSON")
    be.add_argument("--readme", default=None,
                    help="regenerate this README's performance table from the figures")
    be.add_argument("--quiet", action="store_true")
    be.set_defaults(func=_bench)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except (ValueError, OSError) as exc:
        # Bad input, a full disk or read-only directory (the message names the file), a
        # busy output directory, an episode lost to worker deaths: a message, no traceback.
        print(f"washenv: error: {exc}", file=sys.stderr)
        return 2
    except RuntimeError as exc:
        from washenv.evaluation.harness import EpisodeLost

        if not isinstance(exc, EpisodeLost):
            raise
        print(f"washenv: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
