"""A cheap appearance cue against identity switches: hue-saturation histograms of upper and lower body."""

from __future__ import annotations

import cv2
import numpy as np

# 8 hue x 4 saturation bins per half: coarse enough to survive lighting, fine enough to tell
# a red jacket from a blue one.
_H_BINS, _S_BINS = 8, 4
N_FEATURES = 2 * _H_BINS * _S_BINS


def appearance_features(frame: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """Square roots of normalised HS histograms of each box's upper and lower half.

    The box's central 60 % of columns is used, to leave out background at the sides.

    Parameters
    ----------
    frame : array, shape (H, W, 3), uint8 BGR
    boxes : array, shape (N, 4), (left, top, width, height) pixels

    Returns
    -------
    array, shape (N, 64), float32; each half sums (squared) to 1, so the dot product of two rows
    divided by 2 is their mean Bhattacharyya coefficient.
    """
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    out = np.zeros((boxes.shape[0], N_FEATURES), dtype=np.float32)
    if boxes.shape[0] == 0:
        return out
    h_img, w_img = frame.shape[:2]
    # Convert only the union of the boxes: a handful of people cover a small part of the frame.
    x0 = int(max(0, np.floor(boxes[:, 0].min())))
    y0 = int(max(0, np.floor(boxes[:, 1].min())))
    x1 = int(min(w_img, np.ceil((boxes[:, 0] + boxes[:, 2]).max())))
    y1 = int(min(h_img, np.ceil((boxes[:, 1] + boxes[:, 3]).max())))
    if x1 <= x0 or y1 <= y0:
        return out
    hsv = cv2.cvtColor(frame[y0:y1, x0:x1], cv2.COLOR_BGR2HSV)
    for i, (x, y, w, h) in enumerate(boxes):
        cx0 = round(x + 0.2 * w) - x0
        cx1 = round(x + 0.8 * w) - x0
        top = round(y) - y0
        mid = round(y + 0.5 * h) - y0
        bottom = round(y + h) - y0
        for half, (r0, r1) in enumerate(((top, mid), (mid, bottom))):
            a0, a1 = max(0, r0), min(hsv.shape[0], r1)
            b0, b1 = max(0, cx0), min(hsv.shape[1], cx1)
            if a1 <= a0 or b1 <= b0:
                continue
            hist = cv2.calcHist([hsv[a0:a1, b0:b1]], [0, 1], None, [_H_BINS, _S_BINS], [0, 180, 0, 256])
            hist = hist.ravel()
            total = hist.sum()
            if total > 0:
                k = half * _H_BINS * _S_BINS
                out[i, k : k + _H_BINS * _S_BINS] = np.sqrt(hist / total)
    return out


def appearance_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """One minus the mean Bhattacharyya coefficient of the two halves.

    (N, 64) and (M, 64) features -> (N, M) distances in [0, 1].
    """
    a = np.asarray(a, dtype=np.float32).reshape(-1, N_FEATURES)
    b = np.asarray(b, dtype=np.float32).reshape(-1, N_FEATURES)
    return np.clip(1.0 - (a @ b.T) / 2.0, 0.0, 1.0).astype(np.float64)
