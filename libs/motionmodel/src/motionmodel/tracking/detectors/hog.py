"""OpenCV's built-in HOG + linear SVM people detector (Dalal & Triggs), on whole frames or on regions."""

from __future__ import annotations

import cv2
import numpy as np

from motionmodel.errors import TrackingError
from motionmodel.tracking.boxes import Detections, non_max_suppression
from motionmodel.tracking.detectors.base import check_frame

# The default detector's window is 64x128 with the person about 96 px tall inside it.
_WINDOW_PERSON_HEIGHT = 96.0


class HOGDetector:
    """People from OpenCV's default HOG people detector.

    Parameters
    ----------
    upscale : resize factor applied to the frame first, so that people come out near 96 px tall
        (people smaller than 128 px / upscale cannot be found at all). ``None`` learns it from the
        video: the first frames are searched at ``probe_upscale`` over the whole pyramid, and the
        factor is then set so the smaller people found (20th percentile) are 128 px tall (at the
        bare 96 px minimum, TUD-Campus' people were found less often).
    hit_threshold : SVM margin a window needs (OpenCV's ``hitThreshold``).
    win_stride : window step, pixels at the resized size.
    pyramid_scale : step between pyramid levels.
    nms_iou : overlap above which the weaker of two boxes is dropped.
    box_shrink : (width, height) fraction of the 64x128 window the person occupies; boxes are
        shrunk about their centre to fit the person rather than the window.
    """

    name = "hog"

    def __init__(
        self,
        *,
        upscale: float | None = None,
        probe_upscale: float = 2.0,
        probe_frames: int = 3,
        hit_threshold: float = 0.0,
        win_stride: int = 8,
        pyramid_scale: float = 1.05,
        nms_iou: float = 0.4,
        box_shrink: tuple[float, float] = (0.55, 0.8),
    ) -> None:
        if upscale is not None and not upscale > 0:
            raise TrackingError(f"upscale must be positive, got {upscale}")
        self.upscale = upscale
        self.probe_upscale = probe_upscale
        self.probe_frames = probe_frames
        self._probe_heights: list[np.ndarray] = []
        self._probed = 0
        self.hit_threshold = hit_threshold
        self.win_stride = win_stride
        self.pyramid_scale = pyramid_scale
        self.nms_iou = nms_iou
        self.box_shrink = box_shrink
        self._hog = cv2.HOGDescriptor()
        self._hog.setSVMDetector(np.asarray(cv2.HOGDescriptor.getDefaultPeopleDetector(), dtype=np.float32))
        self.calls_ = 0

    def prime(self, frames: list[np.ndarray]) -> None:
        """HOG keeps no state between frames."""

    def detect(self, frame: np.ndarray) -> Detections:
        frame = check_frame(frame)
        whole = (0, 0, frame.shape[1], frame.shape[0])
        if self.upscale is not None:
            return self.detect_region(frame, whole, self.upscale)
        found = self.detect_region(frame, whole, self.probe_upscale)
        self._probed += 1
        if len(found):
            self._probe_heights.append(found.boxes[:, 3])
        if self._probed >= self.probe_frames:
            heights = np.concatenate(self._probe_heights) if self._probe_heights else np.zeros(0)
            small = float(np.percentile(heights, 20)) if heights.size else 128.0 / self.probe_upscale
            self.upscale = float(np.clip(128.0 / small, 0.3, self.probe_upscale))
        return found

    def detect_region(
        self,
        frame: np.ndarray,
        region: tuple[int, int, int, int],
        upscale: float,
        *,
        max_scale_steps: int = 64,
    ) -> Detections:
        """Detect inside ``region`` = (left, top, width, height) of ``frame`` resized by ``upscale``.

        Boxes come back in frame pixels. ``max_scale_steps`` bounds the pyramid (fewer levels
        when the expected person size is known).
        """
        x, y, w, h = (int(v) for v in region)
        x0, y0 = max(0, x), max(0, y)
        x1, y1 = min(frame.shape[1], x + w), min(frame.shape[0], y + h)
        if x1 - x0 < 4 or y1 - y0 < 4:
            return Detections.empty()
        crop = frame[y0:y1, x0:x1]
        if upscale != 1.0:
            crop = cv2.resize(crop, None, fx=upscale, fy=upscale, interpolation=cv2.INTER_LINEAR)
        # The window must fit: pad small crops with edge pixels rather than skip them.
        pad_y = max(0, 128 - crop.shape[0])
        pad_x = max(0, 64 - crop.shape[1])
        if pad_x or pad_y:
            crop = cv2.copyMakeBorder(
                crop, pad_y // 2, pad_y - pad_y // 2, pad_x // 2, pad_x - pad_x // 2, cv2.BORDER_REPLICATE
            )
        self.calls_ += 1
        found, weights = self._hog.detectMultiScale(
            crop,
            hitThreshold=self.hit_threshold,
            winStride=(self.win_stride, self.win_stride),
            padding=(8, 8),
            scale=self.pyramid_scale,
            groupThreshold=2,
        )
        if len(found) == 0:
            return Detections.empty()
        rects = np.asarray(found, dtype=np.float64).reshape(-1, 4)
        rects[:, 0] -= pad_x // 2
        rects[:, 1] -= pad_y // 2
        rects /= upscale
        rects[:, 0] += x0
        rects[:, 1] += y0
        sw, sh = self.box_shrink
        cx = rects[:, 0] + rects[:, 2] / 2.0
        cy = rects[:, 1] + rects[:, 3] / 2.0
        rects[:, 2] *= sw
        rects[:, 3] *= sh
        rects[:, 0] = cx - rects[:, 2] / 2.0
        rects[:, 1] = cy - rects[:, 3] / 2.0
        margins = np.asarray(weights, dtype=np.float64).reshape(-1)
        # A logistic squash of the SVM margin: 0 at the far side, 0.5 at the threshold's +0.5.
        scores = 1.0 / (1.0 + np.exp(-3.0 * (margins - 0.5)))
        keep = non_max_suppression(rects, scores, self.nms_iou)
        return Detections(rects[keep], scores[keep])
