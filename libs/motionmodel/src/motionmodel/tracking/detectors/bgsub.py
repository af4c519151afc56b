"""People as foreground blobs: MOG2/KNN background subtraction, shadows removed, blobs split to size."""

from __future__ import annotations

import itertools
import logging
from collections import deque
from typing import Literal

import cv2
import numpy as np

from motionmodel.errors import TrackingError
from motionmodel.tracking.boxes import Detections
from motionmodel.tracking.detectors.base import check_frame
from motionmodel.tracking.scale import PersonScale, fit_person_scale

log = logging.getLogger(__name__)

# OpenCV's subtractors mark foreground 255 and shadow 127; anything above this is foreground proper.
_FOREGROUND_LEVEL = 200


class BackgroundSubtractionDetector:
    """Detect moving people as connected foreground regions of a fixed camera.

    Parameters
    ----------
    method : ``"mog2"`` or ``"knn"`` (OpenCV's two subtractors).
    history : frames in the background model.
    threshold : MOG2 ``varThreshold`` or KNN ``dist2Threshold``; ``None`` for OpenCV's default.
    min_area : smallest blob kept, pixels (at the detector's working size).
    scale : the person scale to use; ``None`` learns it from clean blobs of this video.
    learn_after : clean blobs needed before a learnt scale is used.
    split : split blobs wider than about 1.5 expected people into side-by-side people.
    work_scale : resize factor for the subtraction itself (0.5 runs about 3x faster on large frames);
        boxes come back in full-frame pixels.
    min_person_height : people expected smaller than this fraction of the frame height are not
        reported (too few pixels to tell a person from a flicker; 1/15 is 24 px at 360 rows).
    regular_width : once the scale is known, give each single-person box the learnt width/height
        ratio around the blob's centre, instead of the blob's own width (which a pole or a
        swinging arm changes from frame to frame).
    max_texture_match : a blob whose pixels correlate with the primed background plate above
        this (normalised cross-correlation of grey levels) is the scene itself under other light
        (a cloud, a camera gain change), not something in front of it: not reported. 0 turns
        the test off; it needs :meth:`prime`.

    Attributes
    ----------
    scale_ : the person scale in use (given or learnt), or None before one is known.
    foreground_ : the last frame's cleaned foreground mask, uint8 0/255 at the working size.
    blobs_ : the last frame's blobs as ``(box, first, count)``: the blob's box in frame pixels and
        which detections (``first`` to ``first + count``) it was cut into.
    """

    name = "bgsub"

    def __init__(
        self,
        *,
        method: Literal["mog2", "knn"] = "mog2",
        history: int = 300,
        threshold: float | None = None,
        min_area: int = 60,
        scale: PersonScale | None = None,
        learn_after: int = 40,
        split: bool = True,
        work_scale: float = 1.0,
        min_person_height: float = 1.0 / 15.0,
        regular_width: bool = True,
        max_texture_match: float = 0.75,
    ) -> None:
        if method not in ("mog2", "knn"):
            raise TrackingError(f"background subtraction method must be 'mog2' or 'knn', got {method!r}")
        if not 0 < work_scale <= 1:
            raise TrackingError(f"work_scale must be in (0, 1], got {work_scale}")
        self.method = method
        self.name = "knn" if method == "knn" else "bgsub"
        self.history = history
        self.threshold = threshold
        self.min_area = min_area
        self.learn_after = learn_after
        self.split = split
        self.work_scale = work_scale
        self.min_person_height = min_person_height
        self.regular_width = regular_width
        self.max_texture_match = max_texture_match
        self._plate_green: np.ndarray | None = None
        self._small = np.zeros((0, 0, 3), np.uint8)  # the last frame at the working size
        self.scale_: PersonScale | None = scale
        self._fixed_scale = scale is not None
        self._samples: deque[np.ndarray] = deque(maxlen=3000)
        self._since_fit = 0
        self.foreground_: np.ndarray | None = None
        self.blobs_: list[tuple[np.ndarray, int, int]] = []
        self._subtractor = self._make_subtractor()
        self._learning_rate = -1.0  # OpenCV's automatic rate until primed

    def _make_subtractor(self) -> cv2.BackgroundSubtractor:
        if self.method == "knn":
            return cv2.createBackgroundSubtractorKNN(
                history=self.history, dist2Threshold=self.threshold or 400.0, detectShadows=True
            )
        return cv2.createBackgroundSubtractorMOG2(
            history=self.history, varThreshold=self.threshold or 16.0, detectShadows=True
        )

    def _resize(self, frame: np.ndarray) -> np.ndarray:
        if self.work_scale == 1.0:
            return frame
        return cv2.resize(frame, None, fx=self.work_scale, fy=self.work_scale, interpolation=cv2.INTER_AREA)

    def prime(self, frames: list[np.ndarray]) -> None:
        """Start the background model from the per-pixel median of sample frames.

        The median of frames spread over the video is the empty scene wherever people keep
        moving, so people in the first frame do not leave "ghost" detections behind. The same
        frames, compared with the plate (without learning), give the first person-size samples,
        so the scale is known from the first frame on.
        """
        if not frames:
            return
        stack = np.stack([self._resize(check_frame(f)) for f in frames])
        plate = np.median(stack, axis=0).astype(np.uint8)
        self._plate_green = plate[:, :, 1].astype(np.float32)
        self._subtractor = self._make_subtractor()
        self._subtractor.apply(plate, learningRate=1.0)
        self._learning_rate = 0.0
        for frame in frames:
            fg = self.foreground(frame)
            _, _, stats, _ = cv2.connectedComponentsWithStats(fg, connectivity=8)
            for x, y, w, h, area in stats[1:]:
                if area >= self.min_area * self.work_scale**2:
                    self._maybe_sample(
                        np.array([x, y, w, h], dtype=np.float64), int(area), fg.shape[1], fg.shape[0]
                    )
        self._maybe_refit(min_samples=min(self.learn_after, 12))
        # A young model learns at 1/frames-seen and would swallow the first people it sees;
        # after the plate it learns at the steady rate from the start.
        self._learning_rate = 1.0 / self.history

    def foreground(self, frame: np.ndarray) -> np.ndarray:
        """Update the model with ``frame`` and return its cleaned foreground mask (uint8 0/255)."""
        small = self._resize(check_frame(frame))
        self._small = small
        raw = self._subtractor.apply(small, learningRate=self._learning_rate)
        fg: np.ndarray = np.where(raw > _FOREGROUND_LEVEL, 255, 0).astype(np.uint8)
        fg = cv2.morphologyEx(fg, cv2.MORPH_OPEN, cv2.getStructuringElement(cv2.MORPH_RECT, (2, 2)))
        # A tall closing joins a person's head, torso and legs, which often come apart, without
        # joining people walking side by side.
        ky = max(3, round(9 * self.work_scale) | 1)
        fg = cv2.morphologyEx(fg, cv2.MORPH_CLOSE, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (3, ky)))
        self.foreground_ = fg
        return fg

    def detect(self, frame: np.ndarray) -> Detections:
        fg = self.foreground(frame)
        n, labels, stats, _ = cv2.connectedComponentsWithStats(fg, connectivity=8)
        min_area = self.min_area * self.work_scale**2
        boxes: list[np.ndarray] = []
        scores: list[float] = []
        h_img, w_img = fg.shape
        self.blobs_ = []
        for k in range(1, n):
            x, y, w, h, area = (int(v) for v in stats[k])
            if area < min_area:
                continue
            box = np.array([x, y, w, h], dtype=np.float64)
            self._maybe_sample(box, area, w_img, h_img)
            if self.scale_ is not None:
                expected = float(self.scale_.height_at((y + h) / self.work_scale)) * self.work_scale
                if expected < self.min_person_height * h_img:
                    continue
            lit = self._plate_green is not None and self.max_texture_match > 0
            if lit and self._texture_match(self._small, labels, k, (x, y, w, h)) > self.max_texture_match:
                continue
            first = len(boxes)
            for part, part_area in self._split(box, labels, k, area):
                scores.append(self._score(part, part_area))
                boxes.append(self._regularise(part))
            self.blobs_.append((box / self.work_scale, first, len(boxes) - first))
        self._maybe_refit()
        if not boxes:
            return Detections.empty()
        out = np.stack(boxes) / self.work_scale
        return Detections(out, np.asarray(scores))

    def _texture_match(
        self, small: np.ndarray, labels: np.ndarray, k: int, box: tuple[int, int, int, int]
    ) -> float:
        """Normalised cross-correlation of the frame and the plate over blob ``k``'s pixels.

        Light changes scale and shift grey levels but keep the scene's texture (on PETS09-S2L1 the
        blobs with no person in them reach 0.94, while those of people stay under 0.72). The green
        channel (most of luminance) and every second row and column are enough for a correlation.
        """
        assert self._plate_green is not None
        x, y, w, h = box
        rows, cols = slice(y, y + h, 2), slice(x, x + w, 2)
        mask = labels[rows, cols] == k
        a = small[rows, cols, 1][mask].astype(np.float32)
        b = self._plate_green[rows, cols][mask]
        a -= a.mean()
        b = b - b.mean()
        denom = float(np.sqrt(float(a @ a) * float(b @ b)))
        return float(a @ b) / denom if denom > 0 else 0.0

    def _maybe_sample(self, box: np.ndarray, area: int, w_img: int, h_img: int) -> None:
        """Keep blobs that look like one whole person (upright, solid, not cut by the frame edge)."""
        if self._fixed_scale:
            return
        x, y, w, h = box
        if x <= 1 or y <= 1 or x + w >= w_img - 1 or y + h >= h_img - 1:
            return
        if not 1.8 <= h / max(w, 1.0) <= 4.5 or area < 0.45 * w * h or h < self.min_person_height * h_img:
            return
        if self.scale_ is not None:
            expected = float(self.scale_.height_at((y + h) / self.work_scale)) * self.work_scale
            if not 0.7 < h / expected < 1.4:
                return
        self._samples.append(box / self.work_scale)
        self._since_fit += 1

    def _maybe_refit(self, min_samples: int | None = None) -> None:
        need = self.learn_after if min_samples is None else min_samples
        if self._fixed_scale or len(self._samples) < need:
            return
        if self.scale_ is not None and self._since_fit < 200:
            return
        try:
            self.scale_ = fit_person_scale(np.stack(list(self._samples)), min_samples=need)
            self._since_fit = 0
            log.debug("person scale learnt from %d blobs: %s", len(self._samples), self.scale_)
        except TrackingError:
            pass

    def _score(self, box: np.ndarray, area: float) -> float:
        """Confidence from how well the box's size and fill match one person at its feet row."""
        _, y, w, h = box
        fill = min(1.0, area / max(w * h, 1.0) / 0.6)
        if self.scale_ is None:
            return 0.5 * fill
        expected = float(self.scale_.height_at((y + h) / self.work_scale)) * self.work_scale
        ratio = h / expected
        # log-normal weight: a box of half or twice the expected height scores about 0.2.
        size = float(np.exp(-0.5 * (np.log(ratio) / 0.4) ** 2))
        return size * fill

    def _expected(self, feet_y: float) -> tuple[float, float]:
        """Expected (width, height) of a person with feet at working-size row ``feet_y``."""
        assert self.scale_ is not None
        h = float(self.scale_.height_at(feet_y / self.work_scale)) * self.work_scale
        return self.scale_.aspect * h, h

    def _regularise(self, box: np.ndarray) -> np.ndarray:
        if not self.regular_width or self.scale_ is None:
            return box
        x, y, w, h = box
        width = self.scale_.aspect * h
        return np.array([x + w / 2.0 - width / 2.0, y, width, h])

    def _split(
        self, box: np.ndarray, labels: np.ndarray, k: int, area: int
    ) -> list[tuple[np.ndarray, float]]:
        """Cut a blob that is several people wide or tall into boxes of one person each, with their areas."""
        if not self.split or self.scale_ is None:
            return [(box, float(area))]
        x, y, w, h = (int(v) for v in box)
        blob = labels[y : y + h, x : x + w] == k
        out = []
        for part in self._split_columns(box, blob):
            px, py, pw, ph = (int(v) for v in part)
            sub = blob[py - y : py - y + ph, px - x : px - x + pw]
            for piece in self._split_rows(part, sub):
                qy = int(piece[1]) - py
                out.append((piece, float(sub[qy : qy + int(piece[3])].sum())))
        return out

    def _split_rows(self, box: np.ndarray, blob: np.ndarray) -> list[np.ndarray]:
        """Cut a blob that is one person standing in front of (below) another, the upper one's feet hidden."""
        x, y, _, h = (int(v) for v in box)
        _, exp_h = self._expected(y + h)
        if h < 1.45 * exp_h:
            return [box]
        lower_top = round(y + h - exp_h)
        # The upper person's head is at the blob's top; solve height(feet) = feet - top for the feet row.
        assert self.scale_ is not None
        a = self.scale_.slope
        b = self.scale_.intercept * self.work_scale
        upper_feet = (y + b) / (1.0 - a) if a < 1 else y + exp_h
        upper_feet = round(min(upper_feet, lower_top + 0.5 * exp_h))
        parts = []
        for top, bottom in ((y, upper_feet), (lower_top, y + h)):
            rows = blob[max(0, top - y) : max(0, bottom - y)]
            cols = np.flatnonzero(rows.any(axis=0))
            if cols.size == 0 or rows.sum() < 0.25 * self.scale_.aspect * exp_h * (bottom - top):
                continue
            parts.append(np.array([x + cols[0], top, cols[-1] - cols[0] + 1, bottom - top], dtype=np.float64))
        return parts or [box]

    def _split_columns(self, box: np.ndarray, blob: np.ndarray) -> list[np.ndarray]:
        """Cut a blob that is several people wide at the low points of its column profile."""
        x, y, w, h = (int(v) for v in box)
        expected_w, _ = self._expected(y + h)
        n_people = round(w / max(expected_w, 1.0))
        if w < 1.6 * expected_w or n_people < 2:
            return [box]
        n_people = min(n_people, 6)
        profile = blob.sum(axis=0).astype(np.float64)
        profile = np.convolve(profile, np.ones(3) / 3.0, mode="same")
        cuts = [0]
        for j in range(1, n_people):
            centre = j * w / n_people
            lo = int(max(cuts[-1] + 2, centre - 0.35 * w / n_people))
            hi = int(min(w - 2, centre + 0.35 * w / n_people))
            cuts.append(lo + int(np.argmin(profile[lo:hi])) if hi > lo else int(centre))
        cuts.append(w)
        parts = []
        for a, b in itertools.pairwise(cuts):
            rows = np.flatnonzero(blob[:, a:b].any(axis=1))
            if b - a < 2 or rows.size == 0:
                continue
            parts.append(np.array([x + a, y + rows[0], b - a, rows[-1] - rows[0] + 1], dtype=np.float64))
        return parts or [box]
