"""Which files under washenv/ one env step touches: the count issue 32 bounds.

How it counts: build the env, reset it and take one step to warm it (imports, the compiled
loop's first call), then profile the next ``env.step`` with cProfile and list every
function it entered, grouped by file. Only files under the installed ``washenv`` package
count: the engine (PyBullet's C API), numpy and Gymnasium's wrappers are outside it.

    python benchmarks/step_files.py                 # SpinControl-v1
    python benchmarks/step_files.py --env washenv/SpinCycle-v0
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
from collections import defaultdict
from pathlib import Path

import gymnasium as gym
import numpy as np

import washenv


def step_files(env_id: str, seed: int = 0) -> dict[str, list[str]]:
    """The files under washenv/ that one step of ``env_id`` enters, each with the functions
    it entered there (sorted)."""
    root = Path(washenv.__file__).resolve().parent
    env = gym.make(env_id)
    try:
        env.reset(seed=seed)
        # A fixed action (the stiffest level; SpinControl's "hold"), so the count is of one
        # step the same every run, not of whatever a random action's branch enters.
        action = np.zeros(env.action_space.shape, dtype=np.int64)
        env.step(action)
        profiler = cProfile.Profile()
        profiler.enable()
        env.step(action)
        profiler.disable()
    finally:
        env.close()
    touched: dict[str, set[str]] = defaultdict(set)
    for filename, _line, function in pstats.Stats(profiler).stats:  # type: ignore[attr-defined]
        path = Path(filename).resolve()
        if path.is_file() and path.is_relative_to(root):  # not cProfile's "~" or "<string>"
            touched[str(path.relative_to(root))].add(function)
    return {name: sorted(functions) for name, functions in sorted(touched.items())}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--env", default=washenv.SPIN_CONTROL_ID)
    parser.add_argument("--verbose", action="store_true", help="name the functions too")
    args = parser.parse_args()
    files = step_files(args.env)
    for name, functions in files.items():
        print(f"{name}" + (f": {', '.join(functions)}" if args.verbose else ""))
    print(f"{len(files)} files under washenv/ in one {args.env} step")


if __name__ == "__main__":
    main()
