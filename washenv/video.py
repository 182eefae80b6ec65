"""Episode videos: the env's rgb_array frames of one episode, written as an animated GIF.

``episode_frames(job)`` runs the episode of an evaluation job (the same
policy, load and seed, through the same
:func:`~washenv.evaluation.run.rollout_loop.run_policy_episode` as
``washenv.evaluation.run.episodes.run_episode``, so the same episode: rendering draws
visual-only shapes and never changes the simulation) and returns one frame at reset and
one after every ``every`` control steps, with a caption each;
``write_episode_gif(frames, path, fps)`` writes them with matplotlib's PillowWriter
(pillow, no other dependency). Imports neither matplotlib nor PyBullet until called.
"""

from __future__ import annotations

import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from washenv.evaluation.run.rollout_loop import run_policy_episode
from washenv.io import atomic_write_bytes

#: Frames per second of a GIF by default: the env's ``metadata["render_fps"]``; with one
#: frame per 0.6 s control step that is 6 times faster than real time.
DEFAULT_FPS = 10


def episode_frames(job: Any, *, trust_model: bool = False, every: int = 1,
                   scale: float = 10.0, exposure_s: float = 0.02
                   ) -> tuple[list[np.ndarray], list[str]]:
    """Frames (H x W x 3 uint8) and captions of the episode of ``job`` (a harness Job:
    its env, env id, load and seed).

    The env is made with ``render_mode="rgb_array"`` and no TimeLimit (it ends at its
    profile's end itself). Frames are drawn by
    :class:`~washenv.envs.core.render.MotionView`: the camera follows the cabinet,
    displacements are drawn ``scale`` times larger (1: true size; the caption says it)
    and the drum is exposed for ``exposure_s`` (0: a single instant, stroboscopic).
    """
    import gymnasium as gym

    from washenv.envs.core.render import MotionView
    from washenv.loads import LoadSpec
    from washenv.policy import make_policy

    if isinstance(every, bool) or not isinstance(every, int) or every < 1:
        raise ValueError(f"every = {every!r}: must be a positive integer (control steps "
                         "per frame)")
    kwargs = {"max_episode_steps": -1, **dict(job.env), "render_mode": "rgb_array"}
    policy = make_policy(job.policy, trust_model=trust_model or job.trust_model)
    env = gym.make(job.env_id, **kwargs)
    frames: list[np.ndarray] = []
    captions: list[str] = []
    views: list[MotionView] = []
    try:
        load = LoadSpec.from_dict(job.load)

        def grab(steps: int, info: Mapping[str, Any], done: bool) -> None:
            if steps == 0:  # the plant of this episode exists from its reset on
                plant: Any = env.unwrapped.plant  # type: ignore[attr-defined]
                views.append(MotionView(plant, scale, exposure_s,
                                        subframes=1 if exposure_s == 0 else 6))
            if steps == 0 or done or steps % every == 0:  # the reset, then every few steps
                frames.append(views[0].frame())
                captions.append(_caption(job.policy, load.name, info, scale))

        run_policy_episode(env, policy, seed=job.seed, load=load, on_step=grab)
    finally:
        for view in views:
            view.close()
        env.close()
    return frames, captions


def _caption(policy: str, load: str, info: Mapping[str, Any], scale: float) -> str:
    motion = f"motion x{scale:g}"
    if info.get("unstable"):
        return (f"{policy}  {load}  {motion}\nt = {info.get('t', float('nan')):5.1f} s  "
                "unstable")
    level = info.get("level", (0, 0))
    lv = str(level[0]) if level[0] == level[1] else f"{level[0]}/{level[1]}"
    return (f"{policy}  {load}  {motion}\nt = {info['t']:5.1f} s  {info['drum_rpm']:4.0f} "
            f"rpm  level {lv}  slip {info['slip_mm']:.1f} mm")


def write_episode_gif(frames: Sequence[np.ndarray], path: str | Path,
                      fps: int = DEFAULT_FPS, *,
                      captions: Sequence[str] | None = None) -> Path:
    """Write ``frames`` (H x W x 3 uint8, all one size) as a looping GIF at ``fps``.

    ``captions`` (optional, one per frame) are printed on the frames' top edge. The file
    is written atomically (a reader never sees a partial GIF); returns its path.
    """
    from matplotlib.animation import PillowWriter
    from matplotlib.figure import Figure

    path = Path(path)
    if path.suffix.lower() != ".gif":
        raise ValueError(f"path = {str(path)!r}: must end in .gif")
    if isinstance(fps, bool) or not isinstance(fps, int | np.integer) or not 1 <= fps <= 100:
        raise ValueError(f"fps = {fps!r}: must be an integer in [1, 100] (frames per second)")
    arrays = [np.asarray(f) for f in frames]
    if not arrays:
        raise ValueError("frames: no frames to write")
    shape = arrays[0].shape
    if len(shape) != 3 or shape[2] != 3 or any(a.shape != shape for a in arrays) or any(
            a.dtype != np.uint8 for a in arrays):
        raise ValueError(f"frames: must all be H x W x 3 uint8 arrays of one size "
                         f"(first: {shape}, {arrays[0].dtype})")
    if captions is not None and len(captions) != len(arrays):
        raise ValueError(f"captions: {len(captions)} for {len(arrays)} frames")

    h, w = shape[:2]
    dpi = 100
    fig = Figure(figsize=(w / dpi, h / dpi), dpi=dpi)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.set_axis_off()
    image = ax.imshow(arrays[0], interpolation="nearest")
    text = fig.text(0.01, 0.985, "", ha="left", va="top", fontsize=7, family="monospace")
    # PillowWriter writes only to a named file: a private one, then the atomic write.
    with tempfile.TemporaryDirectory(prefix="washenv-gif-") as tmp:
        gif = Path(tmp) / "episode.gif"
        writer = PillowWriter(fps=int(fps))
        with writer.saving(fig, gif, dpi):
            for i, frame in enumerate(arrays):
                image.set_data(frame)
                text.set_text(captions[i] if captions is not None else "")
                writer.grab_frame()
        data = gif.read_bytes()
    atomic_write_bytes(path, data)
    return path
