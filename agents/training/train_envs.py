"""The training envs: ``gym.make`` of a config's env id with its arguments, and the
per-rank constructors a vectorised env calls (in a worker process, where Ctrl-C is the
trainer's business, not the worker's)."""

from __future__ import annotations

import signal
from collections.abc import Callable, Mapping
from typing import Any

from washenv_agents.ppo.residual import ResidualSpec, residual_actions


def make_env(env_kwargs: Mapping[str, Any], residual: ResidualSpec | None = None,
             env_id: str = "washenv/SpinCycle-v0") -> Any:
    """The training env: gym.make's kwargs; no TimeLimit unless the config names one (the
    env terminates at its profile's end, whatever its control period). With ``residual``,
    its actions are offsets from the base schedule's level (washenv_agents.ppo.residual)."""
    import gymnasium as gym

    import washenv  # noqa: F401  (registers the ids)

    env = gym.make(env_id, **{"max_episode_steps": -1, **dict(env_kwargs)})
    return env if residual is None else residual_actions(env, residual)


def make_env_fn(env_kwargs: Mapping[str, Any], rank: int, seed: int,
                residual: ResidualSpec | None = None,
                env_id: str = "washenv/SpinCycle-v0") -> Callable[[], Any]:
    def thunk() -> Any:
        import multiprocessing

        if multiprocessing.parent_process() is not None:
            # An env worker: Ctrl-C reaches the whole process group, but only the trainer
            # should react (checkpoint, then close the workers).
            signal.signal(signal.SIGINT, signal.SIG_IGN)

        env = make_env(env_kwargs, residual, env_id)
        env.reset(seed=seed + 1000 * rank)
        env.action_space.seed(seed + 1000 * rank)
        return env

    return thunk
