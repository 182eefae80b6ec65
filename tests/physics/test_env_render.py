"""washenv/SpinCycle-v0's render modes: rgb_array frames, rendering that never changes
the simulation, and "human" without a display."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from _support import SHORT_RAMP
from _support import make_short_env as make

from washenv.loads import LoadSpec, UnbalanceLump


def _pixels(frame: np.ndarray, colour: str) -> int:
    """Pixels of a colour, whatever the shading: by which channels dominate."""
    r, g, b = (frame[..., i].astype(int) for i in range(3))
    masks = {"red": (r > 110) & (r > 2 * g) & (r > 2 * b),
             "orange": (r > 150) & (g > 70) & (r > g + 40) & (g > b + 40),
             "blue": (b > 100) & (b > r + 50) & (b > g + 20),
             "green": (g > 80) & (g > r + 40) & (g > b + 40),
             "dark": frame.max(axis=2) < 90}
    return int(masks[colour].sum())


def test_rgb_array_render_draws_the_machine(env_factory):
    from washenv.plant import world

    env = env_factory(profile=SHORT_RAMP, render_mode="rgb_array")
    assert env.unwrapped.render() is None  # before reset: no world yet
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (300, 400, 3) and frame.dtype == np.uint8 and frame.std() > 1.0
    # the drum face, the unbalance lump, the springs, the dampers and the IMU are in view
    # (world.DRUM_RGBA, LUMP_RGBA, SPRING_RGBA, DAMPER_BODY_RGBA, IMU_RGBA)
    for colour, least in (("dark", 5000), ("red", 50), ("orange", 100), ("blue", 100),
                          ("green", 20)):
        assert _pixels(frame, colour) > least, colour
    assert world.LUMP_RGBA[0] > 2 * world.LUMP_RGBA[1]
    env.step(0)
    assert not np.array_equal(env.render(), frame)  # the drum turned


def test_rendering_never_changes_the_simulation():
    """Visual shapes only: the same observations, rewards and infos with and without frames."""
    def run(render_mode):
        env = make(render_mode=render_mode, load=LoadSpec(lumps=(
            UnbalanceLump(mass=0.9), UnbalanceLump(mass=0.3, axial=0.8, angle_deg=120))))
        obs, _ = env.reset(seed=5)
        out = [obs]
        for a in (0, 11, 4, 7, 2):
            obs, r, term, trunc, info = env.step(a)
            if render_mode:
                assert env.render().shape == (300, 400, 3)
            out += [obs, np.array([r, info["slip_mm"], info["excursion_mm"], info["drum_rpm"],
                                   *info["damper_force_n"]])]
        env.close()
        return np.concatenate(out)

    assert np.array_equal(run(None), run("rgb_array"))


def test_human_render_mode_without_a_display_warns_and_runs_headless(monkeypatch, env_factory):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    env = env_factory(profile=SHORT_RAMP, render_mode="human")  # the constructor no longer raises
    with pytest.warns(RuntimeWarning, match="no display"):
        env.reset(seed=0)
    assert env.render() is None and env.unwrapped.plant is not None
    env.step(0)


def test_gymnasium_env_checker_passes_with_its_render_checks_headless(monkeypatch):
    """check_env also makes the env with every declared render mode, resets and renders."""
    from gymnasium.utils.env_checker import check_env

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    env = make(render_mode="rgb_array")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    # the only warning: 'human' falls back to no window
    assert [str(w.message) for w in caught if "no display" not in str(w.message)] == []
    assert any("no display" in str(w.message) for w in caught)
    env.close()
