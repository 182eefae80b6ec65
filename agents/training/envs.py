"""The training envs: ``gym.make`` of SpinCycle-v0 with a config's arguments, and the
per-rank constructors a vectorised env calls (in a worker process, where Ctrl-C is the
trainer's business, not the worker's)."""

from __future__ import annotations

import signal
from collections.abc import Callable, Mapping
from typing import Any


def make_env(env_kwargs: Mapping[str, Any]) -> Any:
    """The training env: gym.make's kwargs; no TimeLimit unless the config names one (the
    env truncates at its profile's end, whatever its control period)."""
    import gymnasium as gym

    return gym.make("washenv:washenv/SpinCycle-v0", **{"max_episode_steps": -1,
                                                        **dict(env_kwargs)})


def make_env_fn(env_kwargs: Mapping[str, Any], rank: int, seed: int) -> Callable[[], Any]:
    def thunk() -> Any:
        import multiprocessing

        if multiprocessing.parent_process() is not None:
            # An env worker: Ctrl-C reaches the whole process group, but only the trainer
            # should react (checkpoint, then close the workers).
            signal.signal(signal.SIGINT, signal.SIG_IGN)

        env = make_env(env_kwargs)
        env.reset(seed=seed + 1000 * rank)
        env.action_space.seed(seed + 1000 * rank)
        return env

    return thunk
