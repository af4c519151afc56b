"""Image boxes as (left, top, width, height) arrays: overlap, conversions, feet points, suppression."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionmodel.errors import MotionShapeError


@dataclass(frozen=True)
class Detections:
    """The people found in one frame, struct of arrays.

    Attributes
    ----------
    boxes : array, shape (N, 4), float64, (left, top, width, height) pixels.
    scores : array, shape (N,), float64, confidence in [0, 1] (higher is surer).
    """

    boxes: np.ndarray
    scores: np.ndarray

    def __post_init__(self) -> None:
        boxes = np.asarray(self.boxes, dtype=np.float64).reshape(-1, 4)
        scores = np.asarray(self.scores, dtype=np.float64).reshape(-1)
        if scores.shape[0] != boxes.shape[0]:
            raise MotionShapeError(f"{boxes.shape[0]} boxes but {scores.shape[0]} scores")
        object.__setattr__(self, "boxes", boxes)
        object.__setattr__(self, "scores", scores)

    def __len__(self) -> int:
        return int(self.boxes.shape[0])

    @classmethod
    def empty(cls) -> Detections:
        return cls(np.zeros((0, 4)), np.zeros(0))

    def select(self, mask: np.ndarray) -> Detections:
        return Detections(self.boxes[mask], self.scores[mask])


def iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Intersection over union of every box in ``a`` with every box in ``b``.

    Parameters
    ----------
    a : array, shape (N, 4), (left, top, width, height)
    b : array, shape (M, 4), same

    Returns
    -------
    array, shape (N, M), in [0, 1]
    """
    a = np.asarray(a, dtype=np.float64).reshape(-1, 4)
    b = np.asarray(b, dtype=np.float64).reshape(-1, 4)
    ax2 = a[:, 0] + a[:, 2]
    ay2 = a[:, 1] + a[:, 3]
    bx2 = b[:, 0] + b[:, 2]
    by2 = b[:, 1] + b[:, 3]
    iw = np.minimum(ax2[:, None], bx2[None, :]) - np.maximum(a[:, 0][:, None], b[:, 0][None, :])
    ih = np.minimum(ay2[:, None], by2[None, :]) - np.maximum(a[:, 1][:, None], b[:, 1][None, :])
    inter = np.clip(iw, 0, None) * np.clip(ih, 0, None)
    union = (a[:, 2] * a[:, 3])[:, None] + (b[:, 2] * b[:, 3])[None, :] - inter
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(union > 0, inter / union, 0.0)


def feet_points(boxes: np.ndarray) -> np.ndarray:
    """Bottom-centre of each box, where a standing person touches the ground: (N, 4) -> (N, 2) pixels."""
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    return np.stack([boxes[:, 0] + boxes[:, 2] / 2.0, boxes[:, 1] + boxes[:, 3]], axis=1)


def cxcywh_from_boxes(boxes: np.ndarray) -> np.ndarray:
    """(left, top, width, height) -> (centre x, centre y, width, height), shape kept."""
    boxes = np.asarray(boxes, dtype=np.float64)
    out = boxes.copy()
    out[..., 0] = boxes[..., 0] + boxes[..., 2] / 2.0
    out[..., 1] = boxes[..., 1] + boxes[..., 3] / 2.0
    return out


def boxes_from_cxcywh(centres: np.ndarray) -> np.ndarray:
    """Inverse of :func:`cxcywh_from_boxes`."""
    centres = np.asarray(centres, dtype=np.float64)
    out = centres.copy()
    out[..., 0] = centres[..., 0] - centres[..., 2] / 2.0
    out[..., 1] = centres[..., 1] - centres[..., 3] / 2.0
    return out


def non_max_suppression(boxes: np.ndarray, scores: np.ndarray, iou_threshold: float) -> np.ndarray:
    """Indices of the boxes kept by greedy non-maximum suppression, best score first."""
    order = np.argsort(-np.asarray(scores), kind="stable")
    keep: list[int] = []
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    while order.size:
        i = int(order[0])
        keep.append(i)
        if order.size == 1:
            break
        ious = iou_matrix(boxes[i : i + 1], boxes[order[1:]])[0]
        order = order[1:][ious <= iou_threshold]
    return np.asarray(keep, dtype=np.int64)


def clip_boxes(boxes: np.ndarray, width: int, height: int) -> np.ndarray:
    """Boxes cut to the image ``[0, width] x [0, height]`` (a box wholly outside gets zero size)."""
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    x1 = np.clip(boxes[:, 0], 0, width)
    y1 = np.clip(boxes[:, 1], 0, height)
    x2 = np.clip(boxes[:, 0] + boxes[:, 2], 0, width)
    y2 = np.clip(boxes[:, 1] + boxes[:, 3], 0, height)
    return np.stack([x1, y1, x2 - x1, y2 - y1], axis=1)


def scores_as_percentiles(scores: np.ndarray) -> np.ndarray:
    """Detection scores on any scale (a ``det.txt``'s raw detector margins) as (0, 1] confidences.

    Scores already in [0, 1] are returned as they are. Others become their percentile rank within
    the given scores (ties share their mean rank): the file's detections spread evenly over (0, 1],
    the median lands at 0.5, and a tracker's threshold t keeps the top 1 - t of them, whatever the
    detector's scale. No ground truth is used.
    """
    s = np.asarray(scores, dtype=np.float64).reshape(-1)
    if not np.all(np.isfinite(s)):
        raise MotionShapeError(f"detection scores must be finite, got {s[~np.isfinite(s)][:3].tolist()}")
    if s.size == 0 or (s.min() >= 0 and s.max() <= 1):
        return s
    from scipy.stats import rankdata

    return np.asarray(rankdata(s, method="average") / s.size, dtype=np.float64)
