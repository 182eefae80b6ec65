"""One whole episode per env, hashed: a refactor that keeps behaviour keeps every hash.

For each registered env, ``reset(seed=0)`` on its default load set, then actions drawn
from its action space seeded 0 until the episode ends; the SHA-256 covers every
observation's bytes, every reward, the termination flags and the final info's numbers
(their repr: a float that changes in its last bit changes the hash).

    python benchmarks/trajectory_hashes.py            # print the hashes
    python benchmarks/trajectory_hashes.py --write    # commit them: trajectory-hashes.json
    python benchmarks/trajectory_hashes.py --check    # exit 1 if any differs from it

The hashes hold for one machine's floating point (the same wheels, the same CPU family):
compare a change against its parent on the same machine, as CI's fresh clone does not.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import sys
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import washenv

ENVS = (washenv.ENV_ID, washenv.RL_ENV_ID, washenv.SPIN_CONTROL_ID)
HASHES = Path(__file__).with_name("trajectory-hashes.json")


def _numbers(info: dict[str, Any]) -> list[str]:
    out = []
    for key in sorted(info):
        value = info[key]
        if isinstance(value, bool | int | float | np.floating | np.integer):
            out.append(f"{key}={float(value)!r}" if not isinstance(value, bool)
                       else f"{key}={value}")
    return out


def trajectory_hash(env_id: str) -> tuple[str, int]:
    """The episode's hash and its length in steps."""
    env = gym.make(env_id)
    try:
        digest = hashlib.sha256()
        obs, info = env.reset(seed=0)
        env.action_space.seed(0)
        digest.update(np.ascontiguousarray(obs).tobytes())
        steps = 0
        while True:
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            steps += 1
            if not math.isfinite(float(reward)):
                raise RuntimeError(f"{env_id}: reward {reward!r} at step {steps}")
            digest.update(np.ascontiguousarray(obs).tobytes())
            digest.update(repr((float(reward), bool(terminated), bool(truncated))).encode())
            if terminated or truncated:
                break
        digest.update("\n".join(_numbers(info)).encode())
        return digest.hexdigest(), steps
    finally:
        env.close()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--write", action="store_true", help=f"write {HASHES.name}")
    mode.add_argument("--check", action="store_true", help=f"compare with {HASHES.name}")
    args = parser.parse_args()
    found = {}
    for env_id in ENVS:
        digest, steps = trajectory_hash(env_id)
        found[env_id] = {"sha256": digest, "steps": steps}
        print(f"{env_id}: {steps} steps, sha256 {digest}")
    if args.write:
        HASHES.write_text(json.dumps(found, indent=2) + "\n")
        print(f"wrote {HASHES}")
    if args.check:
        committed = json.loads(HASHES.read_text())
        differ = [e for e in ENVS if committed.get(e) != found[e]]
        for e in differ:
            print(f"{e}: differs from {HASHES.name} ({committed.get(e)})")
        print("all identical" if not differ else f"{len(differ)} of {len(ENVS)} differ")
        return 1 if differ else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
