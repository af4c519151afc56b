"""A preview image of tracks: every path drawn over one frame of the video, boxes where people are then."""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

from motionmodel.errors import MotionShapeError
from motionmodel.io.trajectories import Trajectory


def track_colour(track_id: int) -> tuple[int, int, int]:
    """A stable, well-separated BGR colour per id (golden-ratio hue steps)."""
    hue = int((track_id * 0.618033988749895 % 1.0) * 179)
    hsv = np.array([[[hue, 220, 255]]], dtype=np.uint8)
    b, g, r = cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)[0, 0]
    return int(b), int(g), int(r)


def draw_tracks(
    frame: np.ndarray, tracks: Sequence[Trajectory], frame_index: int | None = None
) -> np.ndarray:
    """A copy of ``frame`` with each track's feet path as a polyline, and at ``frame_index`` its box and id.

    Parameters
    ----------
    frame : array, shape (H, W, 3), uint8 BGR
    tracks : trajectories with ``image`` points (pixels); ``boxes`` are drawn when present.
    frame_index : the video frame ``frame`` is; boxes of tracks present there are drawn.

    Returns
    -------
    array, shape (H, W, 3), uint8 BGR
    """
    img = np.asarray(frame)
    if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
        raise MotionShapeError(f"frame must be (H, W, 3) uint8, got {img.shape} {img.dtype}")
    out = img.copy()
    thickness = max(1, round(img.shape[0] / 360))
    for t in tracks:
        if t.image is None or len(t) == 0:
            continue
        colour = track_colour(t.id)
        pts = np.round(t.image[np.all(np.isfinite(t.image), axis=1)]).astype(np.int32)
        if len(pts) >= 2:
            cv2.polylines(out, [pts.reshape(-1, 1, 2)], False, colour, thickness, cv2.LINE_AA)
        if frame_index is not None and t.boxes is not None:
            at = np.flatnonzero(t.frames == frame_index)
            if at.size:
                x, y, w, h = (round(v) for v in t.boxes[at[0]])
                cv2.rectangle(out, (x, y), (x + w, y + h), colour, thickness)
                cv2.putText(
                    out,
                    str(t.id),
                    (x, max(10, y - 3)),
                    cv2.FONT_HERSHEY_SIMPLEX,
                    0.4 * thickness,
                    colour,
                    thickness,
                    cv2.LINE_AA,
                )
    return out


def encode_png(image: np.ndarray) -> bytes:
    """PNG bytes of a BGR image."""
    ok, buf = cv2.imencode(".png", image)
    if not ok:
        raise MotionShapeError("OpenCV could not encode the image as PNG")
    return buf.tobytes()
