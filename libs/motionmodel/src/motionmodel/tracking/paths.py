"""Speed, heading and turn rate along a ground path, per frame."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.signal import savgol_filter

from motionmodel.errors import MotionShapeError, TrackingError
from motionmodel.io.trajectories import Trajectory


@dataclass(frozen=True)
class PathKinematics:
    """Per-frame motion along one path.

    Attributes
    ----------
    times : (n,) seconds from the path's first frame.
    positions : (n, 2) smoothed ground positions, metres.
    speed : (n,) metres per second.
    heading : (n,) radians, direction of travel, ``atan2(dy, dx)`` on the ground plane (0 = +x).
    turn_rate : (n,) radians per second, positive counter-clockwise (a left turn when +y is to
        the left of +x, as on a map seen from above).
    """

    times: np.ndarray
    positions: np.ndarray
    speed: np.ndarray
    heading: np.ndarray
    turn_rate: np.ndarray


def path_kinematics(
    frames: np.ndarray, positions: np.ndarray, fps: float, *, smooth_seconds: float = 0.3
) -> PathKinematics:
    """Speed, heading and turn rate of a path sampled at (possibly irregular) frames.

    Parameters
    ----------
    frames : (n,) increasing frame numbers.
    positions : (n, 2) ground positions, metres (NaN rows are filled from their neighbours).
    fps : frames per second of the video (the true rate: PETS09 is 7, not the file's 10).
    smooth_seconds : half-width of the quadratic Savitzky-Golay smoothing of positions before
        differencing, seconds (0 = none). It leaves straight constant-speed paths exactly alone.
    """
    frames = np.asarray(frames, dtype=np.float64).reshape(-1)
    pos = np.asarray(positions, dtype=np.float64)
    if pos.shape != (frames.shape[0], 2):
        raise MotionShapeError(f"positions must be ({frames.shape[0]}, 2), got {pos.shape}")
    if not fps > 0:
        raise TrackingError(f"fps must be positive, got {fps}")
    n = frames.shape[0]
    times = (frames - (frames[0] if n else 0.0)) / fps
    if n < 2:
        zeros = np.zeros(n)
        return PathKinematics(times, pos.copy(), zeros, zeros.copy(), zeros.copy())
    if np.any(np.diff(frames) <= 0):
        raise MotionShapeError("frames must be strictly increasing")
    ok = np.all(np.isfinite(pos), axis=1)
    if not ok.any():
        raise TrackingError("the path has no finite ground position")
    pos = np.stack([np.interp(times, times[ok], pos[ok, k]) for k in range(2)], axis=1)
    half = round(smooth_seconds * fps / max(float(np.median(np.diff(frames))), 1.0))
    window = min(2 * half + 1, n if n % 2 else n - 1)
    if half > 0 and window >= 5:
        pos = savgol_filter(pos, window, 2, axis=0, mode="interp")
    vel = np.gradient(pos, times, axis=0)
    speed = np.linalg.norm(vel, axis=1)
    heading = np.unwrap(np.arctan2(vel[:, 1], vel[:, 0]))
    turn = np.gradient(heading, times)
    # Heading is noise where a person barely moves; a standing person does not turn.
    turn[speed < 0.2] = 0.0
    return PathKinematics(times, pos, speed, np.mod(heading + np.pi, 2 * np.pi) - np.pi, turn)


def per_frame_kinematics(tracks: Sequence[Trajectory], fps: float) -> dict[int, dict[str, list[float]]]:
    """``{track id: {"speed": [...], "heading": [...]}}`` for tracks with ground positions (m/s, rad).

    The JSON-ready per-frame fields that tracks files carry beside each path.
    """
    out: dict[int, dict[str, list[float]]] = {}
    for t in tracks:
        if t.ground is not None and len(t) >= 2:
            kin = path_kinematics(t.frames, t.ground, fps)
            out[t.id] = {"speed": kin.speed.round(3).tolist(), "heading": kin.heading.round(4).tolist()}
    return out
