"""Still previews: a strip of key poses seen from the side and a top view of the root paths."""

from __future__ import annotations

from collections.abc import Mapping
from os import PathLike, fspath

import cv2
import numpy as np

from motionmodel.core.motion import Motion, Scene
from motionmodel.errors import MotionShapeError
from motionmodel.render.figures import (
    GROUND,
    GROUND_MARGIN,
    PALETTE,
    TOP,
    Camera,
    Figure,
    blank,
    draw_figure,
    draw_grid,
    draw_ground,
    figures_of,
    label,
    travel_views,
)

TITLE_HEIGHT = 26  # pixels


def key_frames(n_frames: int, n_poses: int) -> np.ndarray:
    """``n_poses`` frame indices spread evenly from the first frame to the last."""
    if n_frames < 1 or n_poses < 1:
        raise MotionShapeError(f"need at least one frame and one pose, got {n_frames} and {n_poses}")
    return np.unique(np.round(np.linspace(0, n_frames - 1, min(n_poses, n_frames))).astype(int))


def _vertical_range(figures: list[Figure]) -> tuple[float, float]:
    lo = min(0.0, *(float(f.points[..., 1].min()) for f in figures))
    hi = max(float(f.points[..., 1].max()) for f in figures)
    return lo, hi


def render_key_poses(
    source: Motion | Scene, *, n_poses: int = 8, panel_width: int = 150, panel_height: int = 260
) -> np.ndarray:
    """Key poses side by side, each panel centred on the characters at that instant.

    Every panel shares one scale, so poses compare; the side view follows the first
    character's direction of travel (left to right).

    Returns
    -------
    array, shape (panel_height, n * panel_width, 3), uint8 BGR
    """
    figures, _, fps = figures_of(source)
    frames = key_frames(figures[0].points.shape[0], n_poses)
    side, _ = travel_views(figures[0])
    lo_v, hi_v = _vertical_range(figures)
    # The widest spread of any key pose around its panel's centre decides the common scale.
    centres, half = [], 0.2
    for t in frames:
        u = np.concatenate([side.project(f.points[t])[:, 0] for f in figures])
        centres.append(0.5 * (u.min() + u.max()))
        half = max(half, 0.5 * float(u.max() - u.min()))
    strip = blank(panel_width * len(frames), panel_height)
    view_h = panel_height - 18  # below the time labels
    for k, (t, c) in enumerate(zip(frames, centres, strict=True)):
        fitted = Camera.fit(np.array([c - half, lo_v]), np.array([c + half, hi_v]), panel_width, view_h)
        # Stand the figures on the panel's lower margin rather than centring them vertically.
        scale = fitted.pixels_per_metre
        floor_centre = lo_v + (0.5 - GROUND_MARGIN) * view_h / scale
        camera = Camera((fitted.centre[0], floor_centre), scale, panel_width, view_h)
        panel = blank(panel_width, view_h)
        draw_grid(panel, camera)
        draw_ground(panel, camera)
        for i, f in enumerate(figures):
            draw_figure(panel, f, int(t), side, camera, PALETTE[i % len(PALETTE)])
        strip[18:, k * panel_width : (k + 1) * panel_width] = panel
        label(strip, f"{t / fps:.2f} s", (k * panel_width + 6, 14), 0.4)
        if k:
            cv2.line(strip, (k * panel_width, 0), (k * panel_width, panel_height - 1), GROUND, 1)
    return strip


def render_root_paths(
    source: Motion | Scene,
    *,
    width: int = 600,
    height: int = 260,
    n_marks: int = 8,
    points: Mapping[str, tuple[float, float]] | None = None,
) -> np.ndarray:
    """Top view of every character's root path: +X right, +Z down, 0.5 m grid.

    A filled dot marks the start, an open circle the end, ticks the key-pose instants;
    ``points`` (name -> ground (x, z), metres: a command's scene) are grey crosses.

    Returns
    -------
    array, shape (height, width, 3), uint8 BGR
    """
    figures, names, _ = figures_of(source)
    paths = [TOP.project(f.root) for f in figures]
    named = {k: TOP.project(np.array([v[0], 0.0, v[1]])) for k, v in (points or {}).items()}
    allp = np.concatenate([*paths, *(p[None] for p in named.values())])
    camera = Camera.fit(allp.min(axis=0) - 0.3, allp.max(axis=0) + 0.3, width, height)
    image = blank(width, height)
    draw_grid(image, camera)
    marks = key_frames(paths[0].shape[0], n_marks)
    for i, path in enumerate(paths):
        colour = PALETTE[i % len(PALETTE)]
        px = np.round(camera.pixels(path) * 16).astype(np.int32)
        cv2.polylines(image, [px], False, colour, 2, cv2.LINE_AA, shift=4)
        for t in marks:
            cv2.circle(image, (int(px[t, 0]), int(px[t, 1])), 2 * 16, colour, -1, cv2.LINE_AA, shift=4)
        cv2.circle(image, (int(px[0, 0]), int(px[0, 1])), 5 * 16, colour, -1, cv2.LINE_AA, shift=4)
        cv2.circle(image, (int(px[-1, 0]), int(px[-1, 1])), 6 * 16, colour, 2, cv2.LINE_AA, shift=4)
        if len(paths) <= 8:
            label(image, names[i], (int(px[0, 0] / 16) + 8, int(px[0, 1] / 16) - 6), 0.4)
    for name, p in named.items():
        x, y = (int(v) for v in np.round(camera.pixels(p[None])[0]))
        cv2.drawMarker(image, (x, y), (90, 90, 90), cv2.MARKER_TILTED_CROSS, 12, 2, cv2.LINE_AA)
        label(image, name, (x + 8, y + 14), 0.45)
    label(image, "top view: x right, z down, grid 0.5 m", (8, height - 8), 0.4)
    return image


def render_preview(
    source: Motion | Scene, *, n_poses: int = 8, points: Mapping[str, tuple[float, float]] | None = None
) -> np.ndarray:
    """The PNG preview: a title line, the key-pose strip, and the top view of the root paths.

    Returns
    -------
    array, shape (H, W, 3), uint8 BGR
    """
    figures, names, fps = figures_of(source)
    strip = render_key_poses(source, n_poses=n_poses)
    width = strip.shape[1]
    paths = render_root_paths(source, width=width, height=240, n_marks=n_poses, points=points)
    title = blank(width, TITLE_HEIGHT)
    n_frames = figures[0].points.shape[0]
    who = names[0] if len(names) == 1 else f"{len(names)} characters"
    label(title, f"{who}: {n_frames} frames at {fps:g} fps, {(n_frames - 1) / fps:.2f} s", (8, 18), 0.5)
    return np.vstack([title, strip, paths])


def preview_png_bytes(
    source: Motion | Scene, *, n_poses: int = 8, points: Mapping[str, tuple[float, float]] | None = None
) -> bytes:
    """The preview (see :func:`render_preview`) encoded as PNG."""
    ok, buf = cv2.imencode(".png", render_preview(source, n_poses=n_poses, points=points))
    if not ok:
        raise MotionShapeError("OpenCV could not encode the preview as PNG")
    return buf.tobytes()


def write_preview_png(
    source: Motion | Scene,
    path: str | PathLike[str],
    *,
    n_poses: int = 8,
    points: Mapping[str, tuple[float, float]] | None = None,
) -> None:
    """Write the preview (see :func:`render_preview`) as a PNG file."""
    with open(fspath(path), "wb") as f:
        f.write(preview_png_bytes(source, n_poses=n_poses, points=points))
