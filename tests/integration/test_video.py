"""Episode GIFs: frames of a rendered episode, written with matplotlib's PillowWriter."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from washenv.evaluation.run.jobs import Job
from washenv.loads import LoadSpec
from washenv.video import episode_frames, write_episode_gif

SHORT = {"profile": {"ramp": {"duration": 1.8}}}  # 3 control steps at 0.6 s


def _frames(n: int, h: int = 30, w: int = 40) -> list[np.ndarray]:
    out = []
    for i in range(n):
        f = np.zeros((h, w, 3), np.uint8)
        f[:, : (i + 1) * w // n] = (200, 30, 30)
        out.append(f)
    return out


def test_a_gif_holds_every_frame_at_its_size_and_rate(tmp_path: Path):
    path = write_episode_gif(_frames(4), tmp_path / "sub" / "ep.gif", fps=5,
                             captions=[f"frame {i}" for i in range(4)])
    assert path == tmp_path / "sub" / "ep.gif"
    with Image.open(path) as gif:
        assert gif.format == "GIF" and gif.size == (40, 30) and gif.n_frames == 4
        assert gif.info["duration"] == 200  # ms per frame at 5 fps
    assert [p.name for p in path.parent.iterdir()] == ["ep.gif"]  # no temporary left


@pytest.mark.parametrize(("frames", "kw", "match"), [
    ([], {}, "no frames"),
    (_frames(2) + [np.zeros((30, 41, 3), np.uint8)], {}, "one size"),
    ([np.zeros((30, 40, 3))], {}, "uint8"),
    (_frames(2), {"fps": 0}, "fps"),
    (_frames(2), {"captions": ["one"]}, "captions"),
])
def test_bad_input_is_refused(tmp_path: Path, frames, kw, match):
    with pytest.raises(ValueError, match=match):
        write_episode_gif(frames, tmp_path / "x.gif", **kw)
    with pytest.raises(ValueError, match=".gif"):
        write_episode_gif(_frames(2), tmp_path / "x.png")


def test_an_episode_becomes_a_gif(tmp_path: Path):
    job = Job("fixed:3", LoadSpec(name="default").to_dict(), 4, env=SHORT)
    frames, captions = episode_frames(job)
    assert len(frames) == len(captions) == 4  # reset + 3 steps
    assert all(f.shape == (300, 400, 3) and f.dtype == np.uint8 for f in frames)
    assert "fixed:3" in captions[-1] and "t =   1.8 s" in captions[-1]
    assert not np.array_equal(frames[0], frames[-1])
    sparse, _ = episode_frames(job, every=2)
    assert len(sparse) == 3  # reset, step 2, the last step
    np.testing.assert_array_equal(sparse[1], frames[2])  # the same episode
    path = write_episode_gif(frames, tmp_path / "ep.gif", 10, captions=captions)
    with Image.open(path) as gif:
        assert gif.n_frames == 4 and gif.size == (400, 300)
    with pytest.raises(ValueError, match="every"):
        episode_frames(job, every=0)


def test_the_video_view_mirrors_follows_scales_and_exposes(env_factory):
    """MotionView draws the plant's bodies in a second client: at true scale and one
    instant it is the env's own frame; scaled, each body sits at rest + K x its
    displacement; exposed, the drum is drawn over the angles it swept."""
    from washenv.envs.core.render import MotionView, rgb_frame

    env = env_factory(max_episode_steps=-1, **SHORT)
    env.reset(seed=2)
    plant = env.unwrapped.plant
    true_view = MotionView(plant, scale=1.0, exposure_s=0.0, subframes=1, grid=False)
    np.testing.assert_array_equal(true_view.frame(), rgb_frame(plant.client))
    env.step(0)
    import pybullet as pb

    scaled = MotionView(plant, scale=1.0, exposure_s=0.02)  # rest = the pose now
    rest_tub = np.array(pb.getBasePositionAndOrientation(plant.ids.tub,
                                                         physicsClientId=plant.client)[0])
    scaled.scale = 10.0
    env.step(0)
    now = np.array(pb.getBasePositionAndOrientation(plant.ids.tub,
                                                    physicsClientId=plant.client)[0])
    drawn = np.array(scaled.poses()[1][0])
    assert np.linalg.norm(now - rest_tub) > 1e-4  # it moved
    np.testing.assert_allclose(drawn - rest_tub, 10.0 * (now - rest_tub), atol=1e-12)
    angles = scaled.drum_angles()
    omega = pb.getJointState(plant.ids.tub, plant.ids.drum_joint,
                             physicsClientId=plant.client)[1]
    assert len(angles) == 6 and angles[-1] - angles[0] == pytest.approx(omega * 0.02)
    assert scaled.frame().shape == (300, 400, 3)
    for view in (true_view, scaled):
        view.close()
    with pytest.raises(ValueError, match="scale"):
        MotionView(plant, scale=0.5)
