"""The small commands: ``washenv plant`` (the bare plant through one spin profile), ``list`` and
``bench``."""

from __future__ import annotations

import argparse
import sys
import time

from washenv.cli.policies import MODELS_DIR


def plant_command(args: argparse.Namespace) -> int:
    import numpy as np

    from washenv.loads import LoadSpec
    from washenv.params import MachineParams
    from washenv.plant import Plant
    from washenv.spin_profiles import SpinProfile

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


def list_command(args: argparse.Namespace) -> int:
    from washenv import listing

    if args.what == "models":
        print(listing.list_models(MODELS_DIR))
    else:
        print(getattr(listing, f"list_{args.what}")())
    return 0


def bench_command(args: argparse.Namespace) -> int:
    from pathlib import Path

    from washenv.bench import BenchConfig, run_benchmark
    from washenv.bench_report import format_figures, write_json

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
        from washenv.bench_report import update_readme

        update_readme(Path(args.readme), figures)
        print(f"performance table of {args.readme} regenerated")
    return 0


def leaderboard_command(args: argparse.Namespace) -> int:
    from pathlib import Path

    from washenv.evaluation.report.leaderboard import write

    readme = Path(args.readme) if args.readme else None
    print(f"wrote {write(Path(args.results), Path(args.out), readme)}"
          + (f" and the results blocks of {readme}" if readme else ""))
    return 0
