"""The detector interface: one frame in, the people in it out."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from motionmodel.errors import TrackingError
from motionmodel.tracking.boxes import Detections


@runtime_checkable
class Detector(Protocol):
    """Finds people in frames of one video, in order (detectors may keep state, like a background model).

    ``detect(frame)`` takes a (H, W, 3) uint8 BGR frame and returns :class:`Detections`.
    ``prime(frames)`` optionally gives the detector a sample of the video's frames before the
    first ``detect`` (a background plate for background subtraction); detectors that need none
    ignore it.
    """

    name: str

    def detect(self, frame: np.ndarray) -> Detections: ...

    def prime(self, frames: list[np.ndarray]) -> None: ...


def check_frame(frame: np.ndarray) -> np.ndarray:
    """Validate a BGR frame at a detector's boundary."""
    arr = np.asarray(frame)
    if arr.ndim != 3 or arr.shape[2] != 3 or arr.dtype != np.uint8:
        raise TrackingError(f"a frame must be an (H, W, 3) uint8 BGR array, got {arr.shape} {arr.dtype}")
    return arr
