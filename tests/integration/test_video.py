"""Episode GIFs: frames of a rendered episode, written with matplotlib's PillowWriter."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from washenv.evaluation.jobs import Job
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
    job = Job("fixed:3", LoadSpec(name="default").to_dict(), 4)
    frames, captions = episode_frames(job, SHORT)
    assert len(frames) == len(captions) == 4  # reset + 3 steps
    assert all(f.shape == (300, 400, 3) and f.dtype == np.uint8 for f in frames)
    assert "fixed:3" in captions[-1] and "t =   1.8 s" in captions[-1]
    assert not np.array_equal(frames[0], frames[-1])
    sparse, _ = episode_frames(job, SHORT, every=2)
    assert len(sparse) == 3  # reset, step 2, the last step
    np.testing.assert_array_equal(sparse[1], frames[2])  # the same episode
    path = write_episode_gif(frames, tmp_path / "ep.gif", 10, captions=captions)
    with Image.open(path) as gif:
        assert gif.n_frames == 4 and gif.size == (400, 300)
    with pytest.raises(ValueError, match="every"):
        episode_frames(job, SHORT, every=0)
