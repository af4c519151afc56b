"""How tall a person looks at each image row: learnt from the video's own blobs, or from a calibration.

With a fixed camera over a flat ground, a standing person's image height is close to linear in
the image row of their feet (``h = slope * y_feet + intercept``); the width is a near-constant
fraction of the height. Detectors use this to split merged blobs, to reject shapes of the
wrong size and to choose HOG's scale; nothing here looks at ground truth.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats

from motionmodel.errors import TrackingError


@dataclass(frozen=True)
class PersonScale:
    """Expected person box size as a function of the feet row.

    Attributes
    ----------
    slope : pixels of height per pixel of feet row.
    intercept : height in pixels at feet row 0.
    aspect : width / height of a person's box.
    min_height : floor on the predicted height, pixels (guards rows near the horizon).
    n_samples : how many boxes the fit used (0 for a calibration-derived model).
    """

    slope: float
    intercept: float
    aspect: float
    min_height: float = 8.0
    n_samples: int = 0

    def height_at(self, feet_y: np.ndarray | float) -> np.ndarray:
        """Expected box height (pixels) for feet at image row(s) ``feet_y``."""
        y = np.asarray(feet_y, dtype=np.float64)
        return np.maximum(self.slope * y + self.intercept, self.min_height)

    def width_at(self, feet_y: np.ndarray | float) -> np.ndarray:
        """Expected box width (pixels) for feet at image row(s) ``feet_y``."""
        return self.aspect * self.height_at(feet_y)

    def size_ratio(self, boxes: np.ndarray) -> np.ndarray:
        """Observed height over expected height for each (left, top, width, height) box."""
        boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
        return boxes[:, 3] / self.height_at(boxes[:, 1] + boxes[:, 3])


def fit_person_scale(boxes: np.ndarray, *, min_samples: int = 20) -> PersonScale:
    """Fit a :class:`PersonScale` to boxes of single people (e.g. clean foreground blobs).

    Uses Theil-Sen on (feet row, height), which shrugs off the merged pairs and fragments that
    slip through, and the median width/height ratio of boxes near the fitted line.

    Parameters
    ----------
    boxes : array, shape (N, 4), (left, top, width, height) pixels.
    min_samples : fewer boxes than this raise TrackingError.
    """
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    if boxes.shape[0] < min_samples:
        raise TrackingError(
            f"need at least {min_samples} person boxes to learn the scale, got {boxes.shape[0]}"
        )
    feet = boxes[:, 1] + boxes[:, 3]
    h = boxes[:, 3]
    # With feet on a narrow band of rows (a side view) the slope is not identifiable and a
    # line through the noise would be wild: use one height for all rows instead.
    spread = float(np.percentile(feet, 90) - np.percentile(feet, 10))
    if spread < 0.5 * float(np.median(h)):
        slope, intercept = 0.0, float(np.median(h))
    else:
        res = stats.theilslopes(h, feet)
        slope, intercept = float(res.slope), float(res.intercept)
    predicted = np.maximum(slope * feet + intercept, 1.0)
    near = np.abs(h / predicted - 1.0) < 0.2
    aspect_src = boxes[near] if near.sum() >= 5 else boxes
    aspect = float(np.median(aspect_src[:, 2] / aspect_src[:, 3]))
    if slope < 0 and intercept + slope * feet.max() < 1:
        raise TrackingError("the fitted person scale shrinks to nothing inside the frame; the boxes disagree")
    return PersonScale(slope=slope, intercept=intercept, aspect=aspect, n_samples=int(boxes.shape[0]))


def person_scale_from_camera(
    camera: object,
    frame_size: tuple[int, int],
    *,
    person_height_m: float = 1.75,
    aspect: float = 0.4,
    n_rows: int = 12,
) -> PersonScale:
    """A :class:`PersonScale` from a calibrated camera: project a person standing at several feet rows.

    Parameters
    ----------
    camera : has ``image_to_ground`` (N, 2) px -> m and ``world_to_image`` (N, 3) m -> px
        (a :class:`~motionmodel.tracking.ground.TsaiCamera`).
    frame_size : (width, height) of the tracked frames, pixels.
    person_height_m : height of the projected person, metres.
    aspect : box width / height to assume.
    """
    to_ground = getattr(camera, "image_to_ground", None)
    to_image = getattr(camera, "world_to_image", None)
    if to_ground is None or to_image is None:
        raise TrackingError("the person scale from a calibration needs a full camera, not only a homography")
    w, h = frame_size
    rows = np.linspace(0.3 * h, 0.98 * h, n_rows)
    feet = np.stack([np.full(n_rows, w / 2.0), rows], axis=1)
    ground = to_ground(feet)
    ok = np.all(np.isfinite(ground), axis=1)
    if ok.sum() < 2:
        raise TrackingError("the calibration puts too little of the frame on the ground to learn a scale")
    heads = to_image(np.concatenate([ground[ok], np.full((int(ok.sum()), 1), person_height_m)], axis=1))
    heights = rows[ok] - heads[:, 1]
    res = stats.linregress(rows[ok], heights)
    return PersonScale(slope=float(res.slope), intercept=float(res.intercept), aspect=aspect)
