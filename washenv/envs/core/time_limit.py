"""The episode length against Gymnasium's TimeLimit: the wrapper that hands the env its
TimeLimit's step limit, and the check the env makes with it at each reset.

The end of the spin profile is the end of the task, so the env itself reports it as
``terminated``. A TimeLimit that cuts an episode short reports ``truncated``, as in
Gymnasium's convention: one asked for explicitly (``gym.make(..., max_episode_steps=N)``)
is honoured. Only the *registered* limit is refused when it is shorter than the episode:
it was sized for the registered defaults, and another control period or profile would
otherwise cut every episode short without a word.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym


class EpisodeLengthAware:
    """Base of an env that refuses, at reset, a registered TimeLimit shorter than its
    episode."""

    #: Set by EpisodeLengthCheck: the step limit of gym.make's TimeLimit, if any.
    time_limit: int | None = None
    #: Set by EpisodeLengthCheck: whether that limit is the registered one (not asked for).
    time_limit_registered: bool = False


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
            spec = base.spec
            registered = (gym.registry[spec.id].max_episode_steps
                          if spec is not None and spec.id in gym.registry else None)
            base.time_limit_registered = limit is not None and limit == registered


def check_time_limit(limit: int | None, episode_steps: int, profile_duration: float,
                     control_period: float, *, registered: bool = True) -> None:
    """ValueError if the registered TimeLimit's ``limit`` (None: none) would cut every
    episode short; an explicit limit (``registered=False``) truncates as asked."""
    n = episode_steps
    if registered and limit is not None and limit < n:
        raise ValueError(
            f"max_episode_steps = {limit} is smaller than this env's episode length, "
            f"{n} control steps (profile {profile_duration:g} s / control_period "
            f"{control_period:g} s): Gymnasium's TimeLimit would cut every "
            f"episode short. Pass max_episode_steps={n} (or more) to gym.make, or "
            "max_episode_steps=-1 for no TimeLimit (the env terminates at the profile's "
            "end itself); with config='rl' use washenv/SpinCycleRL-v0. An explicit "
            "shorter max_episode_steps is honoured (the episode is then truncated)")
