"""What every washenv env does with its plant: draw it, close it, and check the
TimeLimit it was made with (wrappers.EpisodeLengthAware)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym

from washenv.envs.core.render import rgb_frame
from washenv.envs.core.time_limit import EpisodeLengthAware


class PlantEnv(gym.Env, EpisodeLengthAware):
    """A Gymnasium env around one :class:`~washenv.plant.Plant` (``self.plant``, None
    before the first reset and after ``close``) and an episode (``self._episode``)."""

    plant: Any = None
    render_mode: str | None = None
    _episode: Any

    # Any: gymnasium 1.2's Env.render returns a TypeVar, 1.4's a union with ndarray.
    def render(self) -> Any:
        """rgb_array: the machine now, a (300, 400, 3) uint8 frame (None before reset)."""
        if self.render_mode != "rgb_array" or self.plant is None:
            return None
        return rgb_frame(self.plant.client)

    def close(self) -> None:
        if self.plant is not None:
            self.plant.close()
            self.plant = None
        self._episode.running = False
