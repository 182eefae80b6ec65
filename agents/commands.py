"""The training commands of the ``washenv`` CLI: ``train``, ``search``, ``ship``, ``curves``,
``tune`` and ``probe``.

:func:`register_commands` is this package's ``washenv.commands`` entry point
(pyproject.toml): washenv's CLI calls it with its subparsers and never imports agents
itself. The handlers import what they run only when called, so ``washenv --help`` needs
neither torch nor stable-baselines3.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any


def _train(args: argparse.Namespace) -> int:
    from pathlib import Path

    from washenv_agents.training.interruption import EXIT_WORKER_DIED, EnvWorkerDied, StopFlag
    from washenv_agents.training.run import run_dir, train
    from washenv_agents.training.sweep import train_sweep_on_ray
    from washenv_agents.training.train_config import TrainConfig

    config = TrainConfig.from_yaml(args.config)
    seeds = args.seed or [0]
    base = Path(args.out)
    if args.engine == "rllib":
        return _train_rllib(args, config, seeds, base)
    if args.num_env_runners is not None:
        raise ValueError("--num-env-runners: RLlib's (--engine rllib); SB3's runs take "
                         "n_envs from the config")
    if args.backend == "ray":
        summaries = train_sweep_on_ray(config, seeds, base, ray_address=args.ray_address,
                                       resume=args.resume, total_timesteps=args.timesteps)
        for s in summaries:
            print(f"{config.name} seed {s['seed']}: {s['timesteps']} steps in {s['wall_s']} s")
        return 0
    with StopFlag() as stop:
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
    return 0


def _search(args: argparse.Namespace) -> int:
    from pathlib import Path

    from washenv_agents.training.interruption import StopFlag
    from washenv_agents.training.run import train
    from washenv_agents.training.search import SearchSpec, run_search

    spec = SearchSpec.from_yaml(args.spec)
    try:
        with StopFlag() as stop:
            rows = run_search(spec, Path(args.out), tables=Path(args.results),
                              only=tuple(args.config or ()), train=not args.tables_only,
                              train_fn=lambda *a, **kw: train(*a, stop=stop, **kw),
                              progress=not args.quiet, models=Path(args.models))
    except KeyboardInterrupt as exc:
        print(f"washenv: {exc}", file=sys.stderr)
        return 130
    print((Path(args.results) / spec.name / "search.md").read_text())
    print(f"{len(rows)} trials in {Path(args.out) / spec.name}; tables in "
          f"{Path(args.results) / spec.name}")
    return 0


def _train_rllib(args: argparse.Namespace, config: Any, seeds: list[int], base: Any) -> int:
    from washenv_agents.rllib.train import check_engine_config, check_runners, train_rllib
    from washenv_agents.training.run import run_dir

    check_engine_config(config)
    runners = check_runners(2 if args.num_env_runners is None else args.num_env_runners)
    if args.backend == "ray":
        raise ValueError("--backend ray with --engine rllib: RLlib runs on Ray itself; give "
                         "--ray-address to join a cluster")
    for seed in seeds:
        out = run_dir(base, config, seed)
        s = train_rllib(config, seed, out, num_env_runners=runners,
                        ray_address=args.ray_address, resume=args.resume,
                        total_timesteps=args.timesteps, checkpoint_every=args.checkpoint_every,
                        progress=not args.quiet)
        print(f"{config.name} seed {seed} (RLlib, {runners} env runners): {s['timesteps']} "
              f"steps in {s['wall_s']} s ({s['env_steps_per_s']} steps/s); best checkpoint "
              f"{out / 'best'}")
    return 0


def _ship(args: argparse.Namespace) -> int:
    from pathlib import Path

    from washenv_agents.training.ship import ship

    for run in args.run:
        print(f"shipped {run} -> {ship(Path(run), Path(args.models), force=args.force)}")
    return 0


def _tune(args: argparse.Namespace) -> int:
    if args.task == "spin":
        from washenv_agents.spin_control.control_tune import (
            DEFAULT_RESULTS,
            calibrate_spin,
            tune_spin,
        )

        split = args.split if args.split != "validation" else "spin-validation"
        ref = calibrate_spin(split, args.seed, args.workers)
        print(f"spin-v2 calibrated on {split}: floor_force_ref_n = {ref:.3f} N"
              if ref is not None else "spin-v2 already calibrated (frozen); not changed")
        results = args.results if args.results is not None else DEFAULT_RESULTS
        for alias, value in tune_spin(split, args.seed, args.workers,
                                      results_dir=results).items():
            print(f"  {alias:16s} {value}")
        return 0
    from washenv_agents.spin_cycle.cycle_tune import calibrate_headline, tune_baselines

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


def _probe(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from washenv.io import atomic_write_text
    from washenv.policy import make_policy
    from washenv_agents.ppo.probe import probe, probe_figure

    results = []
    for spec in args.model:
        policy = make_policy(spec if spec.startswith("ppo:") else f"ppo:{spec}")
        r = probe(policy, args.fit, args.test, per_load=args.per_load, seed=args.seed)
        print(f"{r['policy']}: R^2 of the unbalance on {args.test}: hidden layer "
              f"{r['r2_hidden']:.3f}, observation {r['r2_observed']:.3f} "
              f"({r['samples']['test']} steps; fitted on {args.fit}, "
              f"{r['samples']['fit']} steps)")
        results.append(r)
    if args.out:
        print(f"figure: {probe_figure(results, Path(args.out))}")
    if args.json:
        slim = [{k: v for k, v in r.items() if k != "test_points"} for r in results]
        atomic_write_text(Path(args.json), json.dumps(slim, indent=2) + "\n")
    return 0


def _curves(args: argparse.Namespace) -> int:
    from pathlib import Path

    from washenv_agents.training.learning_curves import write_task_curves

    for task in args.task or ("SpinCycle-v0", "SpinControl-v1"):
        csv_path, png = write_task_curves(task, Path(args.models),
                                          [Path(r) for r in args.runs or ()],
                                          Path(args.results), Path(args.out))
        print(f"{task}: {csv_path}, {png}")
    return 0


def register_commands(sub: Any) -> None:
    """Add ``train``, ``ship``, ``curves``, ``tune`` and ``probe`` to the ``washenv``
    subparsers ``sub`` (the object ``ArgumentParser.add_subparsers`` returns); each sets
    ``func``."""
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
    tr.add_argument("--ray-address", default=None,
                    help="a running Ray cluster to join (ray start --head / --address=...)")
    tr.add_argument("--engine", default="sb3", choices=("sb3", "rllib"),
                    help="sb3: stable-baselines3 on this machine; rllib: RLlib's PPO on Ray "
                         "(a local instance, or --ray-address)")
    tr.add_argument("--num-env-runners", type=int, default=None,
                    help="--engine rllib: RLlib env runners sampling in parallel (default 2)")
    tr.add_argument("--checkpoint-every", type=int, default=1,
                    help="--engine rllib: save a checkpoint every K training iterations")
    tr.add_argument("--quiet", action="store_true")
    tr.set_defaults(func=_train)

    se = sub.add_parser("search", help="a small hyperparameter search (configs/search/): "
                        "short runs on training and validation splits, ranked as model "
                        "selection ranks checkpoints; resumable")
    se.add_argument("--spec", default="spin", help="a name in configs/search/ or a YAML path")
    se.add_argument("--out", default="runs/search",
                    help="trials go to OUT/SEARCH/CONFIG/TRIAL/seedN")
    se.add_argument("--models", default="models",
                    help="the shipped exports whose curves give each config's seed spread")
    se.add_argument("--results", default="docs/results/search",
                    help="search.csv and search.md go to RESULTS/SEARCH")
    se.add_argument("--config", action="append",
                    help="train only this config's trials (repeatable); the tables keep "
                    "every finished trial")
    se.add_argument("--tables-only", action="store_true",
                    help="train nothing: write the tables of the trials finished so far")
    se.add_argument("--quiet", action="store_true")
    se.set_defaults(func=_search)

    sh = sub.add_parser("ship", help="copy finished runs' best models into models/")
    sh.add_argument("run", nargs="+", help="run directories (runs/CONFIG/seedN)")
    sh.add_argument("--models", default="models")
    sh.add_argument("--force", action="store_true",
                    help="replace a model already shipped under the same name")
    sh.set_defaults(func=_ship)

    cu = sub.add_parser("curves", help="learning curves on the normalised scale: every "
                                       "learner's validation score against env steps")
    cu.add_argument("--task", action="append", choices=("SpinCycle-v0", "SpinControl-v1"),
                    help="repeatable (default: both)")
    cu.add_argument("--models", default="models",
                    help="the shipped exports (their model.json's validation curves)")
    cu.add_argument("--runs", action="append",
                    help="repeatable: a runs folder (CONFIG/seedN/run.json), e.g. a study "
                         "in progress; a run replaces a shipped export of its config and seed")
    cu.add_argument("--results", default="docs/results",
                    help="where the validation splits' summary.json give the scale")
    cu.add_argument("--out", default="docs/results/learning-curves")
    cu.set_defaults(func=_curves)

    tu = sub.add_parser("tune", help="calibrate the headline score and select the tuned "
                                     "baselines on the validation split (writes configs/)")
    tu.add_argument("--task", default="cycle", choices=("cycle", "spin"),
                    help="cycle: SpinCycle's baselines; spin: SpinControl's (cap:best, "
                         "firmware, firmware:vibration)")
    tu.add_argument("--split", default="validation",
                    help="a fixed load set; never a test split (--task spin: default "
                         "spin-validation)")
    tu.add_argument("--seed", type=int, default=0)
    tu.add_argument("--workers", type=int, default=2)
    tu.add_argument("--results", default=None,
                    help="keep the candidates' episodes here (default: a temporary folder; "
                         "--task spin: its resumable score cache, default runs/spin-tune)")
    tu.set_defaults(func=_tune)

    pr = sub.add_parser("probe", help="SpinControl: a linear read-out of the true unbalance "
                                      "from a PPO model's hidden layer, and its R^2")
    pr.add_argument("--model", action="append", required=True,
                    help="repeatable: an exported model directory (ppo:DIR or DIR)")
    pr.add_argument("--fit", default="spin-validation", help="the load set the read-out is "
                                                             "fitted on")
    pr.add_argument("--test", default="spin-test-id", help="the load set it is scored on")
    pr.add_argument("--per-load", type=int, default=1, help="seeds per load")
    pr.add_argument("--seed", type=int, default=0)
    pr.add_argument("--out", default=None, help="write the read-out figure (PNG) here")
    pr.add_argument("--json", default=None, help="write the R^2 values (JSON) here")
    pr.set_defaults(func=_probe)
