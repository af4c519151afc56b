"""Reading frames from a video file with OpenCV, with a frame-rate override and a frame stride."""

from __future__ import annotations

import logging
import math
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from motionmodel.errors import VideoError

log = logging.getLogger(__name__)

# 8K UHD: anything larger is refused before decoding, since one frame alone would need >100 MB.
DEFAULT_MAX_PIXELS = 7680 * 4320


@dataclass(frozen=True)
class VideoInfo:
    """What is known about a video before decoding it.

    Attributes
    ----------
    path : the file.
    width, height : frame size, pixels.
    fps : frames per second used for timing (the override if one was given, else the file's).
    fps_in_file : the rate the container states (0 when it states none).
    n_frames_in_file : the frame count the container states (0 when unknown; may be wrong).
    codec : the FourCC the container names, e.g. ``"avc1"``.
    """

    path: str
    width: int
    height: int
    fps: float
    fps_in_file: float
    n_frames_in_file: int
    codec: str

    @property
    def size(self) -> tuple[int, int]:
        return self.width, self.height


class VideoReader:
    """Decode a video's frames in order, every ``stride``-th one from ``start`` up to ``stop``.

    Parameters
    ----------
    path : a file OpenCV can decode (any container and codec its FFmpeg backend reads).
    fps : frames per second to use instead of the container's (some files state the wrong rate).
    stride : yield every ``stride``-th frame (the others are skipped without being converted).
    start, stop : frame range ``[start, stop)``, 0-based; ``stop=None`` reads to the end.
    max_pixels : refuse videos whose frames have more pixels than this.
    strict : raise :class:`VideoError` when noticeably fewer frames decode than the container states
        (a truncated file); otherwise only log a warning.

    Iterating yields ``(frame_index, frame)`` with ``frame`` a (H, W, 3) uint8 BGR array.
    After iteration, ``frames_decoded`` is the number of frames read from the file.

    Raises
    ------
    VideoError
        If the file is missing, is not a video OpenCV can decode, has no frames, or is too large.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        fps: float | None = None,
        stride: int = 1,
        start: int = 0,
        stop: int | None = None,
        max_pixels: int = DEFAULT_MAX_PIXELS,
        strict: bool = True,
    ) -> None:
        self.path = str(path)
        if stride < 1:
            raise VideoError(f"stride must be at least 1, got {stride}")
        if start < 0 or (stop is not None and stop <= start):
            raise VideoError(f"frame range must satisfy 0 <= start < stop, got start={start}, stop={stop}")
        if fps is not None and not (math.isfinite(fps) and fps > 0):
            raise VideoError(f"fps must be a positive number, got {fps}")
        p = Path(path)
        if not p.is_file():
            raise VideoError(f"{self.path}: no such file")
        if p.stat().st_size == 0:
            raise VideoError(f"{self.path}: the file is empty")
        self.stride = stride
        self.start = start
        self.stop = stop
        self.strict = strict
        self.frames_decoded = 0
        cap = self._open()
        try:
            width = int(cap.get(cv2.CAP_PROP_FRAME_WIDTH))
            height = int(cap.get(cv2.CAP_PROP_FRAME_HEIGHT))
            fps_file = float(cap.get(cv2.CAP_PROP_FPS) or 0.0)
            n_file = int(cap.get(cv2.CAP_PROP_FRAME_COUNT) or 0)
            fourcc = int(cap.get(cv2.CAP_PROP_FOURCC) or 0)
        finally:
            cap.release()
        if width <= 0 or height <= 0:
            raise VideoError(f"{self.path}: not a video OpenCV can decode (no frame size)")
        if width * height > max_pixels:
            raise VideoError(
                f"{self.path}: resolution {width}x{height} is over the limit of {max_pixels} pixels per frame"
            )
        if not math.isfinite(fps_file) or fps_file < 0:
            fps_file = 0.0
        if fps is None and fps_file <= 0:
            raise VideoError(f"{self.path}: the file states no frame rate; pass fps")
        codec = "".join(chr((fourcc >> (8 * k)) & 0xFF) for k in range(4)).strip("\x00 ")
        self.info = VideoInfo(
            path=self.path,
            width=width,
            height=height,
            fps=float(fps) if fps is not None else fps_file,
            fps_in_file=fps_file,
            n_frames_in_file=max(n_file, 0),
            codec=codec,
        )

    def _open(self) -> cv2.VideoCapture:
        # OpenCV logs its own warning for every file it cannot open; the VideoError says it better.
        level = cv2.utils.logging.getLogLevel()
        cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_ERROR)
        try:
            cap = cv2.VideoCapture(self.path, cv2.CAP_FFMPEG)
        finally:
            cv2.utils.logging.setLogLevel(level)
        if not cap.isOpened():
            cap.release()
            raise VideoError(
                f"{self.path}: not a video OpenCV can decode (cannot open it: not a video, "
                "or a damaged or truncated file)"
            )
        return cap

    @property
    def n_frames_expected(self) -> int:
        """Frames this reader will yield if the container's frame count is right (0 when unknown)."""
        total = self.info.n_frames_in_file
        if total <= 0:
            return 0
        stop = total if self.stop is None else min(self.stop, total)
        return max(0, (stop - self.start + self.stride - 1) // self.stride)

    def __iter__(self) -> Iterator[tuple[int, np.ndarray]]:
        cap = self._open()
        try:
            index = 0
            if self.start > 0:
                # Seeking in compressed streams lands on keyframes in some backends, so skip by grabbing.
                while index < self.start and cap.grab():
                    index += 1
                self.frames_decoded = index
                if index < self.start:
                    raise VideoError(f"{self.path}: the video has only {index} frames, start={self.start}")
            while self.stop is None or index < self.stop:
                if (index - self.start) % self.stride == 0:
                    ok, frame = cap.read()
                    if not ok or frame is None:
                        break
                    self.frames_decoded = index + 1
                    yield index, frame
                else:
                    if not cap.grab():
                        break
                    self.frames_decoded = index + 1
                index += 1
        finally:
            cap.release()
        self._check_complete(index)

    def _check_complete(self, index: int) -> None:
        if self.frames_decoded == 0:
            raise VideoError(f"{self.path}: no frame could be decoded")
        total = self.info.n_frames_in_file
        wanted = total if self.stop is None else min(self.stop, total)
        # Containers often overstate the count by a frame or two; more than that means truncation.
        missing = wanted - index
        if total > 0 and missing > max(2, int(0.01 * total)):
            message = (
                f"{self.path}: decoded {index} frames but the file states {total}: "
                "it looks truncated or damaged"
            )
            if self.strict:
                raise VideoError(message)
            log.warning(message)


def read_frame(path: str | Path, index: int = 0) -> np.ndarray:
    """One frame of a video as (H, W, 3) uint8 BGR; raises VideoError if it does not exist."""
    for _, frame in VideoReader(path, start=index, stop=index + 1, strict=False):
        return frame
    raise VideoError(f"{path}: frame {index} could not be decoded")  # pragma: no cover - reader raises first
