"""Any ONNX object detector the user supplies, run through OpenCV's DNN module (no other runtime).

Three output layouts are understood, which covers the common exported detectors:

* ``(1, N, 5 + C)`` YOLOv5/v7 style: ``cx, cy, w, h, objectness, class scores...`` in input pixels;
* ``(1, 4 + C, N)`` YOLOv8+ style: ``cx, cy, w, h, class scores...`` in input pixels;
* ``(1, 1, N, 7)`` SSD style: ``batch, class, score, x1, y1, x2, y2`` normalised to [0, 1].
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from motionmodel.errors import TrackingError
from motionmodel.tracking.boxes import Detections, non_max_suppression
from motionmodel.tracking.detectors.base import check_frame


def decode_output(
    output: np.ndarray,
    *,
    input_size: tuple[int, int],
    frame_size: tuple[int, int],
    person_class: int,
    score_threshold: float,
) -> Detections:
    """Person boxes in frame pixels from one raw detector output (see the module notes for layouts).

    Parameters
    ----------
    output : the network's output array.
    input_size : (width, height) the frame was resized to for the network.
    frame_size : (width, height) of the frame.
    person_class : index of "person" among the class scores (0 in COCO for YOLO; 1 in SSD's labels).
    score_threshold : boxes scoring below this are dropped.
    """
    out = np.asarray(output, dtype=np.float64)
    sx = frame_size[0] / input_size[0]
    sy = frame_size[1] / input_size[1]
    if out.ndim == 4 and out.shape[-1] == 7:
        rows = out.reshape(-1, 7)
        rows = rows[(rows[:, 1].astype(int) == person_class) & (rows[:, 2] >= score_threshold)]
        x1 = rows[:, 3] * frame_size[0]
        y1 = rows[:, 4] * frame_size[1]
        boxes = np.stack([x1, y1, rows[:, 5] * frame_size[0] - x1, rows[:, 6] * frame_size[1] - y1], axis=1)
        return Detections(boxes, rows[:, 2])
    if out.ndim != 3 or out.shape[0] != 1:
        raise TrackingError(f"unsupported ONNX detector output shape {out.shape}")
    a = out[0]
    # YOLOv8 puts the (4 + C) attributes first and many more candidates after.
    if a.shape[0] < a.shape[1] and a.shape[0] >= 5:
        a = a.T
        n_classes = a.shape[1] - 4
        if person_class >= n_classes:
            raise TrackingError(f"person_class {person_class} but the model has {n_classes} classes")
        scores = a[:, 4 + person_class]
    else:
        n_classes = a.shape[1] - 5
        if n_classes < 0 or person_class >= max(n_classes, 1):
            raise TrackingError(
                f"unsupported ONNX detector output shape {out.shape} for person_class {person_class}"
            )
        scores = a[:, 4] * (a[:, 5 + person_class] if n_classes > 0 else 1.0)
    keep = scores >= score_threshold
    a, scores = a[keep], scores[keep]
    boxes = np.stack(
        [(a[:, 0] - a[:, 2] / 2) * sx, (a[:, 1] - a[:, 3] / 2) * sy, a[:, 2] * sx, a[:, 3] * sy], axis=1
    )
    return Detections(boxes, scores)


class ONNXDetector:
    """People from an ONNX object detector through ``cv2.dnn``.

    Parameters
    ----------
    model_path : the ``.onnx`` file.
    input_size : (width, height) the network expects.
    person_class : class index of people in the model's output.
    score_threshold : least score kept.
    nms_iou : overlap above which the weaker box is dropped.
    swap_rb : feed RGB (most exported detectors) rather than OpenCV's BGR.
    scale : multiplier on pixel values (1/255 for most YOLO exports).
    """

    name = "onnx"

    def __init__(
        self,
        model_path: str | Path,
        *,
        input_size: tuple[int, int] = (640, 640),
        person_class: int = 0,
        score_threshold: float = 0.25,
        nms_iou: float = 0.5,
        swap_rb: bool = True,
        scale: float = 1.0 / 255.0,
    ) -> None:
        path = Path(model_path)
        if not path.is_file():
            raise TrackingError(f"{path}: no such ONNX model file")
        try:
            self._net = cv2.dnn.readNetFromONNX(str(path))
        except cv2.error as exc:
            raise TrackingError(f"{path}: OpenCV cannot load this ONNX model: {exc}") from exc
        if self._net.empty():
            raise TrackingError(f"{path}: OpenCV loaded an empty network from this file")
        self.model_path = str(path)
        self.input_size = input_size
        self.person_class = person_class
        self.score_threshold = score_threshold
        self.nms_iou = nms_iou
        self.swap_rb = swap_rb
        self.scale = scale

    def prime(self, frames: list[np.ndarray]) -> None:
        """A learnt detector needs no sample of the video."""

    def detect(self, frame: np.ndarray) -> Detections:
        frame = check_frame(frame)
        blob = cv2.dnn.blobFromImage(frame, self.scale, self.input_size, swapRB=self.swap_rb, crop=False)
        self._net.setInput(blob)
        try:
            output = self._net.forward()
        except cv2.error as exc:
            raise TrackingError(f"{self.model_path}: inference failed: {exc}") from exc
        dets = decode_output(
            output,
            input_size=self.input_size,
            frame_size=(frame.shape[1], frame.shape[0]),
            person_class=self.person_class,
            score_threshold=self.score_threshold,
        )
        if not len(dets):
            return dets
        return dets.select(non_max_suppression(dets.boxes, dets.scores, self.nms_iou))
