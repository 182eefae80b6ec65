"""The episode length against Gymnasium's TimeLimit: the wrapper that hands the env its
TimeLimit's step limit, and the check the env makes with it at each reset.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym


class EpisodeLengthAware:
    """Base of an env that refuses, at reset, a TimeLimit shorter than its episode."""

    #: Set by EpisodeLengthCheck: the step limit of gym.make's TimeLimit, if any.
    time_limit: int | None = None


class EpisodeLengthCheck(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """Tells the env the step limit of the TimeLimit that ``gym.make`` put inside this
    wrapper (washenv's registration adds it as an additional wrapper), so that ``reset``
    refuses a limit shorter than the episode. Steps pass through untouched."""

    def __init__(self, env: gym.Env) -> None:
        gym.utils.RecordConstructorArgs.__init__(self)
        gym.Wrapper.__init__(self, env)
        limit = None
        inner: Any = env
        while isinstance(inner, gym.Wrapper):
            if isinstance(inner, gym.wrappers.TimeLimit):
                limit = int(inner._max_episode_steps)
                break
            inner = inner.env
        base = env.unwrapped
        if isinstance(base, EpisodeLengthAware):
            base.time_limit = limit


def check_time_limit(limit: int | None, episode_steps: int, profile_duration: float,
                     control_period: float) -> None:
    """ValueError if the TimeLimit's ``limit`` (None: none) would cut every episode short."""
    n = episode_steps
    if limit is not None and limit < n:
        raise ValueError(
            f"max_episode_steps = {limit} is smaller than this env's episode length, "
            f"{n} control steps (profile {profile_duration:g} s / control_period "
            f"{control_period:g} s): Gymnasium's TimeLimit would cut every "
            f"episode short. Pass max_episode_steps={n} (or more) to gym.make, or "
            "max_episode_steps=-1 for no TimeLimit (the env truncates at the profile's "
            "end itself); with config='rl' use washenv/SpinCycleRL-v0")
