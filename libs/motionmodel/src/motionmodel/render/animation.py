"""Animated previews: stick figures from the side and the front, as GIF (or MP4) frames."""

from __future__ import annotations

from os import PathLike, fspath
from pathlib import Path

import cv2
import numpy as np

from motionmodel.core.motion import Motion, Scene
from motionmodel.errors import MotionShapeError
from motionmodel.render.figures import (
    GROUND,
    GROUND_MARGIN,
    PALETTE,
    Camera,
    Figure,
    View,
    blank,
    draw_figure,
    draw_grid,
    draw_ground,
    figures_of,
    label,
    travel_views,
)

MAX_FRAMES = 600  # a GIF longer than this is subsampled further: previews stay small


def _cameras(figures: list[Figure], view: View, size: int, follow: bool) -> list[Camera]:
    """One camera per frame, the floor near the bottom: following the characters' mean root
    position, or fixed on everything the clip covers."""
    uv = [view.project(f.points) for f in figures]  # (T, P, 2) each
    lo_v = min(0.0, *(float(p[..., 1].min()) for p in uv))
    hi_v = max(float(p[..., 1].max()) for p in uv)
    n = figures[0].points.shape[0]
    if follow:
        centre = np.mean([view.project(f.root)[:, 0] for f in figures], axis=0)
    else:
        u = np.concatenate([p[..., 0].ravel() for p in uv])
        centre = np.full(n, 0.5 * (u.min() + u.max()))
    # Wide enough for every character at every frame, and never narrower than the figure is tall.
    half = max(0.5 * (hi_v - lo_v), *(float(np.abs(p[..., 0] - centre[:, None]).max()) for p in uv))
    scale = Camera.fit(np.array([-half, lo_v]), np.array([half, hi_v]), size, size).pixels_per_metre
    floor_centre = lo_v + (0.5 - GROUND_MARGIN) * size / scale
    return [Camera((float(c), floor_centre), scale, size, size) for c in centre]


def render_frames(
    source: Motion | Scene, *, fps: float = 15.0, size: int = 320, follow: bool = True
) -> tuple[list[np.ndarray], float]:
    """Animation frames: a side view and a front view side by side.

    Parameters
    ----------
    fps : frames per second of the preview (frames of the motion are skipped to get there)
    size : pixels, each view is size x size
    follow : move the camera with the characters (their mean root position), the default;
        False shows everything the clip covers from one fixed camera

    Returns
    -------
    frames : list of arrays, shape (size, 2 * size, 3), uint8 BGR
    fps : the preview's actual rate (the motion's rate divided by a whole step)
    """
    if fps <= 0 or size < 32:
        raise MotionShapeError(f"need fps > 0 and size >= 32, got fps={fps} and size={size}")
    figures, _, motion_fps = figures_of(source)
    n = figures[0].points.shape[0]
    step = max(1, round(motion_fps / fps), -(-n // MAX_FRAMES))
    views = travel_views(figures[0])
    cameras = [_cameras(figures, v, size, follow) for v in views]
    frames = []
    for t in range(0, n, step):
        image = np.empty((size, 2 * size, 3), dtype=np.uint8)
        for k, view in enumerate(views):
            panel = blank(size, size)
            camera = cameras[k][t]
            draw_grid(panel, camera)
            draw_ground(panel, camera)
            for i, f in enumerate(figures):
                draw_figure(panel, f, t, view, camera, PALETTE[i % len(PALETTE)])
            label(panel, view.name, (8, 18))
            image[:, k * size : (k + 1) * size] = panel
        cv2.line(image, (size, 0), (size, size - 1), GROUND, 1)
        label(image, f"{t / motion_fps:5.2f} s", (2 * size - 72, 18))
        frames.append(image)
    return frames, motion_fps / step


def _animation(frames: list[np.ndarray], fps: float) -> cv2.Animation:
    anim = cv2.Animation()
    anim.frames = frames
    # GIF delays are in 1/100 s; OpenCV takes milliseconds and rounds down to that grid.
    anim.durations = [max(20, round(100.0 / fps) * 10)] * len(frames)
    anim.loop_count = 0
    return anim


def preview_gif_bytes(source: Motion | Scene, *, fps: float = 15.0, size: int = 320) -> bytes:
    """An animated GIF of ``source`` (see :func:`render_frames`), looping forever."""
    frames, rate = render_frames(source, fps=fps, size=size)
    # Quality 1 is OpenCV's fast path: a fixed 3-3-2 palette, no dithering. Our colours are
    # chosen from that palette, and it is 25 times faster and 6 times smaller than the default.
    ok, buf = cv2.imencodeanimation(".gif", _animation(frames, rate), [cv2.IMWRITE_GIF_QUALITY, 1])
    if not ok:
        raise MotionShapeError("OpenCV could not encode the preview as GIF")
    return np.asarray(buf, dtype=np.uint8).tobytes()


def write_preview_animation(
    source: Motion | Scene, path: str | PathLike[str], *, fps: float = 15.0, size: int = 320
) -> None:
    """Write an animated preview: ``.gif`` (OpenCV's GIF encoder) or ``.mp4`` (VideoWriter, mp4v)."""
    p = Path(fspath(path))
    suffix = p.suffix.lower()
    if suffix == ".gif":
        p.write_bytes(preview_gif_bytes(source, fps=fps, size=size))
        return
    if suffix != ".mp4":
        raise MotionShapeError(f"{p}: animated previews are .gif or .mp4, not {suffix or '(no suffix)'}")
    frames, rate = render_frames(source, fps=fps, size=size)
    h, w = frames[0].shape[:2]
    writer = cv2.VideoWriter(str(p), cv2.VideoWriter.fourcc(*"mp4v"), rate, (w, h))
    if not writer.isOpened():
        raise MotionShapeError(f"{p}: OpenCV cannot write MP4 here (no mp4v encoder)")
    try:
        for frame in frames:
            writer.write(frame)
    finally:
        writer.release()
