"""What the test files share: the repository's paths, the tiny PPO config, and one env
factory (importable from any test folder: tests/conftest.py puts tests/ on sys.path)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"
TINY_PPO = DATA / "tiny_ppo.yaml"  # a PPO config small enough for a test
ENV_ID = "washenv/SpinCycle-v0"


def make_env(**kwargs: Any) -> Any:
    """``gym.make`` of the default env id with ``kwargs`` (the registered TimeLimit
    unless ``max_episode_steps`` is given)."""
    import gymnasium as gym

    import washenv  # noqa: F401  (registers the ids)

    return gym.make(ENV_ID, **kwargs)


#: A 3 s ramp from 200 to 400 rpm: episodes of 5 control steps for the env's unit tests.
SHORT_RAMP = {"ramp": {"start_rpm": 200, "end_rpm": 400, "duration": 3.0}}


def make_short_env(**kwargs: Any) -> Any:
    """:func:`make_env` on :data:`SHORT_RAMP` unless ``profile`` is given."""
    kwargs.setdefault("profile", SHORT_RAMP)
    return make_env(**kwargs)
