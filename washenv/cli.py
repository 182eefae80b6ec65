"""The ``washenv`` command line: a thin dispatcher over the library's modules."""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence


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
