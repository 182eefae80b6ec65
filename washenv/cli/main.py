"""The ``washenv`` command line: a thin dispatcher over the library's modules."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from washenv.cli.arguments import add_env_args
from washenv.cli.evaluate import evaluate_command, report_command
from washenv.cli.rollout import rollout_command
from washenv.cli.tools import bench_command, leaderboard_command, list_command, plant_command

#: Entry-point group of the CLI plugins: ``hook(subparsers)`` adds subcommands, each with
#: ``set_defaults(func=handler)``; ``handler(args)`` returns the exit status.
COMMANDS_ENTRY_POINT_GROUP = "washenv.commands"


def build_parser() -> argparse.ArgumentParser:
    from washenv.listing import LIST_WHAT

    parser = argparse.ArgumentParser(prog="washenv", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    # "spin" was this command's name: kept as an alias for one version ("spin" is the
    # drum's spinning everywhere else: spin profiles, the spin task).
    plant = sub.add_parser("plant", aliases=["spin"],
                           help="run the bare plant through one spin profile at a fixed "
                                "damper level and print its ground truth")
    plant.add_argument("--preset", default="realistic")
    plant.add_argument("--level", type=int, default=0, help="damper level held (0-11)")
    plant.add_argument("--start-rpm", type=float, default=200.0)
    plant.add_argument("--end-rpm", type=float, default=900.0)
    plant.add_argument("--duration", type=float, default=60.0)
    plant.add_argument("--seed", type=int, default=0)
    plant.set_defaults(func=plant_command)

    ev = sub.add_parser("evaluate", help="evaluate policies on a load set (CSV, JSON, report)")
    ev.add_argument("--policy", action="append",
                    help="repeatable. SpinCycle: uncontrolled, rule, rule:bin=W, "
                         "rule:calibrated, resonance, fixed:K, fixed:best, schedule:tuned, "
                         "random; SpinControl (on spin-* loads): full, cap:R, cap:best, "
                         "firmware, firmware:vibration, firmware:manual, plan:K[<U[,C]]@R[|F], "
                         "oracle (privileged: its plans); both: ppo:DIR (an export), "
                         "ppo:FILE.zip (PPO, MaskablePPO or RecurrentPPO, with --trust-model, "
                         "in the env of its rl-zoo3 sidecar FILE/args.yml), rllib:CHECKPOINT "
                         "(washenv train --engine rllib's, with --trust-model), shipped (every "
                         "model in models/); all: washenv list policies (default: the "
                         "baselines, the oracle and the shipped models of the loads' task, as "
                         "the policy plugin names them: washenv list policies)")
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
    add_env_args(ev)
    ev.set_defaults(func=evaluate_command)

    ro = sub.add_parser("rollout", help="run one episode of one policy and show its trace")
    ro.add_argument("--policy", default="rule")
    ro.add_argument("--loads", default=None,
                    help="the load set to find --load in (default: every set; without "
                         "--load, the first load of this set, default test)")
    ro.add_argument("--load", default=None,
                    help="a load name of any set (e.g. test-id-04), a draw <set>-s<seed>-<i>, "
                         "or 'default'; run with the seed evaluate gives it for --seed")
    ro.add_argument("--plot", action="store_true")
    ro.add_argument("--video", action="store_true",
                    help="also write the episode as an animated GIF (one frame per step; "
                         "the camera follows the cabinet)")
    ro.add_argument("--video-scale", type=float, default=10.0, metavar="K",
                    help="draw the bodies' displacements K times larger, so millimetres "
                         "show (1: true size; the caption states K; default 10)")
    ro.add_argument("--video-exposure", type=float, default=0.02, metavar="S",
                    help="each frame is exposed for S seconds of drum rotation, so the drum "
                         "is not stroboscopic (0: one instant; default 0.02)")
    ro.add_argument("--out", default="results/rollout")
    add_env_args(ro)
    ro.set_defaults(func=rollout_command)

    ls = sub.add_parser("list", help="list load sets, policies, configs or shipped models")
    ls.add_argument("what", choices=LIST_WHAT,
                    help="loads: load sets and their loads; policies: the policy spec "
                         "grammar and the tuned aliases; configs: env and PPO configs; "
                         "models: the shipped models")
    ls.set_defaults(func=list_command)

    rp = sub.add_parser("report", help="rebuild summary.json, figures and report.md of a "
                                       "finished evaluation from its episodes.csv")
    rp.add_argument("dir", help="the evaluation's output directory")
    rp.set_defaults(func=report_command)

    lb = sub.add_parser("leaderboard", help="rewrite docs/leaderboard.md from the committed "
                                            "results (docs/results/<split>/summary.json)")
    lb.add_argument("--results", default="docs/results")
    lb.add_argument("--out", default="docs/leaderboard.md")
    lb.add_argument("--readme", default="README.md",
                    help="also rewrite this file's <!-- results:TASK --> blocks ('' : none)")
    lb.set_defaults(func=leaderboard_command)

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
    be.set_defaults(func=bench_command)
    add_plugin_commands(sub)
    return parser


def add_plugin_commands(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Let every installed ``washenv.commands`` hook add its subcommands (the training
    commands come from the agents package this way; washenv never imports it). A hook
    that cannot be imported is skipped with a warning: the other commands still work."""
    import warnings
    from importlib import metadata

    for ep in sorted(metadata.entry_points(group=COMMANDS_ENTRY_POINT_GROUP),
                     key=lambda e: e.name):
        try:
            ep.load()(sub)
        except Exception as exc:  # noqa: BLE001 - a broken plugin must not break --help
            warnings.warn(f"washenv: the commands of plugin {ep.name!r} ({ep.value}) are "
                          f"not available: {exc}", stacklevel=2)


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
        from washenv.evaluation.run.execution import EpisodeLost

        if not isinstance(exc, EpisodeLost):
            raise
        print(f"washenv: error: {exc}", file=sys.stderr)
        return 2
