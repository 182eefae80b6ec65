"""Shared fixtures. Test folders: ``unit/`` (no physics, or a few steps of it),
``physics/`` (the plant, the sensors and the env against physical properties),
``integration/`` (the harness, training, the CLI and fault injection end to end).

pytest puts this folder on sys.path (it holds this conftest.py and no __init__.py), so
every test file imports the shared helpers as ``_support``, ``_faults`` and ``_imu``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import pytest
from _support import make_env


@pytest.fixture
def env_factory() -> Iterator[Callable[..., Any]]:
    """``make_env`` whose envs are all closed when the test ends, passed or not."""
    made: list[Any] = []

    def factory(**kwargs: Any) -> Any:
        env = make_env(**kwargs)
        made.append(env)
        return env

    yield factory
    for env in made:
        env.close()
