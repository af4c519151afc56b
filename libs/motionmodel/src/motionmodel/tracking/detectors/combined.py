"""Background subtraction first, HOG only where the foreground is ambiguous.

Most blobs of a fixed camera are one person of the expected size, and background subtraction
alone places them well. HOG is run only on the few blobs that are not: several people merged,
a shape of the wrong size, or a weak score. There it runs on the blob's region alone, resized
so a person of the expected height fills HOG's window, which costs a fraction of a whole-frame
pass, and its people replace the blob's cuts when it finds any.
"""

from __future__ import annotations

import numpy as np

from motionmodel.tracking.boxes import Detections
from motionmodel.tracking.detectors.base import check_frame
from motionmodel.tracking.detectors.bgsub import BackgroundSubtractionDetector
from motionmodel.tracking.detectors.hog import _WINDOW_PERSON_HEIGHT, HOGDetector


class CombinedDetector:
    """Foreground blobs, checked and re-cut by HOG where they are ambiguous.

    Parameters
    ----------
    bgsub : the background-subtraction detector (default: MOG2 with a learnt person scale).
    hog : the HOG detector used on regions (its ``upscale`` is replaced per region).
    ambiguous_score : blobs whose best cut scores below this are checked by HOG.
    max_regions : most HOG regions per frame (the largest blobs first), which bounds the cost.
    hog_score_floor : HOG people below this score are not used.

    Attributes
    ----------
    hog_regions_ : total regions HOG was run on.
    """

    name = "combined"

    def __init__(
        self,
        *,
        bgsub: BackgroundSubtractionDetector | None = None,
        hog: HOGDetector | None = None,
        ambiguous_score: float = 0.35,
        max_regions: int = 3,
        hog_score_floor: float = 0.3,
    ) -> None:
        self.bgsub = bgsub or BackgroundSubtractionDetector()
        self.hog = hog or HOGDetector(win_stride=8, pyramid_scale=1.1)
        self.ambiguous_score = ambiguous_score
        self.max_regions = max_regions
        self.hog_score_floor = hog_score_floor
        self.hog_regions_ = 0

    @property
    def scale_(self):
        return self.bgsub.scale_

    def prime(self, frames: list[np.ndarray]) -> None:
        self.bgsub.prime(frames)

    def detect(self, frame: np.ndarray) -> Detections:
        frame = check_frame(frame)
        base = self.bgsub.detect(frame)
        scale = self.bgsub.scale_
        if scale is None or not self.bgsub.blobs_:
            return base
        candidates = []
        for blob, first, count in self.bgsub.blobs_:
            if count == 0:
                continue
            best = float(base.scores[first : first + count].max())
            if count > 1 or best < self.ambiguous_score:
                candidates.append((blob[2] * blob[3], blob, first, count))
        candidates.sort(key=lambda c: -c[0])
        replace: dict[int, tuple[int, Detections]] = {}
        for _, blob, first, count in candidates[: self.max_regions]:
            found = self._hog_in_blob(frame, blob)
            if len(found):
                replace[first] = (count, found)
        if not replace:
            return base
        boxes, scores = [], []
        k = 0
        while k < len(base):
            if k in replace:
                count, found = replace[k]
                boxes.append(found.boxes)
                scores.append(found.scores)
                k += count
            else:
                boxes.append(base.boxes[k : k + 1])
                scores.append(base.scores[k : k + 1])
                k += 1
        return Detections(np.concatenate(boxes), np.concatenate(scores))

    def _hog_in_blob(self, frame: np.ndarray, blob: np.ndarray) -> Detections:
        scale = self.bgsub.scale_
        assert scale is not None
        x, y, w, h = blob
        exp_h = float(scale.height_at(y + h))
        upscale = _WINDOW_PERSON_HEIGHT / max(exp_h, 1.0)
        margin = 0.3 * exp_h
        region = (int(x - margin), int(y - margin), int(w + 2 * margin), int(h + 2 * margin))
        self.hog_regions_ += 1
        found = self.hog.detect_region(frame, region, upscale)
        if not len(found):
            return found
        # Keep people whose feet are inside the blob and whose size fits the scale there.
        feet_y = found.boxes[:, 1] + found.boxes[:, 3]
        cx = found.boxes[:, 0] + found.boxes[:, 2] / 2.0
        ratio = found.boxes[:, 3] / scale.height_at(feet_y)
        ok = (
            (found.scores >= self.hog_score_floor) & (cx >= x) & (cx <= x + w) & (ratio > 0.7) & (ratio < 1.4)
        )
        found = found.select(ok)
        if not len(found):
            return found
        # Use the learnt aspect, as for the blob cuts, so both kinds of box look alike to the tracker.
        b = found.boxes.copy()
        width = scale.aspect * b[:, 3]
        b[:, 0] += b[:, 2] / 2.0 - width / 2.0
        b[:, 2] = width
        return Detections(b, np.clip(found.scores, 0.0, 1.0))
