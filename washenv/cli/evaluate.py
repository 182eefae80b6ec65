"""``washenv evaluate`` and ``washenv report``: run the library's evaluation harness and
print its tables."""

from __future__ import annotations

import argparse
import signal
import sys
import time
from typing import TYPE_CHECKING

from washenv.cli.arguments import env_kwargs, policy_env_bindings
from washenv.cli.policies import default_policies, expand_policies

if TYPE_CHECKING:
    from washenv.evaluation.harness import Outputs


def raise_interrupt(signum: int, _frame: object) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


def evaluate_command(args: argparse.Namespace) -> int:
    from pathlib import Path

    from tqdm import tqdm

    from washenv.evaluation import harness
    from washenv.evaluation.run.jobs import EvalConfig
    from washenv.evaluation.run.oracle import oracle_grid
    from washenv.loads import load_set

    env_id = load_set(args.loads).env_id
    requested = args.policy or default_policies(env_id)
    config = EvalConfig(policies=expand_policies(requested, env_id=env_id), env_id=env_id,
                        oracle_grid=tuple(oracle_grid(env_id)) if "oracle" in requested
                        else (),
                        loads=args.loads, load_names=tuple(args.load or ()),
                        episodes=args.episodes, seed=args.seed, env_kwargs=env_kwargs(args),
                        workers=args.workers, trust_model=args.trust_model,
                        backend=args.backend, ray_address=args.ray_address,
                        max_retries=args.max_retries,
                        policy_env=policy_env_bindings(args))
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
                signal.SIGTERM: signal.signal(signal.SIGTERM, raise_interrupt)}

    def restore_handlers() -> None:
        for sig, handler in previous.items():
            signal.signal(sig, handler)

    evaluated = False  # once the episodes are written: the figures and report follow

    def episodes_written() -> None:
        nonlocal evaluated
        evaluated = True
        restore_handlers()  # the handlers and the message are for the episodes only
        close_bar()

    try:
        harness.evaluate(config, Path(args.out), overwrite=args.overwrite, resume=args.resume,
                         progress=progress, report=True, after_episodes=episodes_written)
    except KeyboardInterrupt:
        if evaluated:
            raise
        close_bar()
        print(f"interrupted: finished episodes are kept in {args.out}/episodes.csv; "
              "rerun with --resume to continue", file=sys.stderr)
        return 130
    except BaseException:
        close_bar(clear=True)
        raise
    finally:
        restore_handlers()
    print_outputs(harness.outputs(Path(args.out)))
    print(f"{time.perf_counter() - t0:.0f} s wall, results in {args.out}/")
    return 0


def print_outputs(outputs: Outputs) -> None:
    """The tables of a finished run on the console, and where its report is."""
    from washenv.evaluation.report.tables import (
        format_headline_table,
        format_probability_table,
        format_results_table,
        format_table,
    )

    summary = outputs.summary
    print(format_table(summary))  # learned policies grouped per config; per seed: per_seed.md
    for table in (format_results_table(summary), format_headline_table(summary),
                  format_probability_table(summary)):
        if table is not None:
            print("\n" + table)
    print(f"report: {outputs.report}")
    if outputs.per_seed is not None:
        print(f"per model seed: {outputs.per_seed}")


def report_command(args: argparse.Namespace) -> int:
    """Rebuild summary.json, figures and report.md from a run's episodes.csv."""
    from pathlib import Path

    from washenv.evaluation.harness import rebuild

    print_outputs(rebuild(Path(args.dir)))
    return 0
