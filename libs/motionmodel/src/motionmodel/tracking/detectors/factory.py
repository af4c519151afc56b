"""Detectors by name: ``bgsub``, ``knn``, ``hog``, ``combined``, ``onnx:MODEL.onnx``."""

from __future__ import annotations

from typing import Any

from motionmodel.errors import TrackingError
from motionmodel.tracking.detectors.base import Detector

DETECTOR_NAMES = ("bgsub", "knn", "hog", "combined", "onnx:MODEL")


def make_detector(spec: str, **options: Any) -> Detector:
    """Build a detector from its name; ``options`` go to its constructor.

    ``bgsub`` is MOG2 background subtraction, ``knn`` the KNN subtractor, ``hog`` OpenCV's HOG
    people detector on whole frames, ``combined`` background subtraction with HOG run only on
    foreground regions, ``onnx:PATH`` an ONNX object detector read by OpenCV's DNN module.
    """
    name, _, arg = spec.partition(":")
    name = name.strip().lower()
    if name in ("bgsub", "mog2"):
        from motionmodel.tracking.detectors.bgsub import BackgroundSubtractionDetector

        return BackgroundSubtractionDetector(method="mog2", **options)
    if name == "knn":
        from motionmodel.tracking.detectors.bgsub import BackgroundSubtractionDetector

        return BackgroundSubtractionDetector(method="knn", **options)
    if name == "hog":
        from motionmodel.tracking.detectors.hog import HOGDetector

        return HOGDetector(**options)
    if name == "combined":
        from motionmodel.tracking.detectors.combined import CombinedDetector

        return CombinedDetector(**options)
    if name == "onnx":
        if not arg:
            raise TrackingError("the onnx detector needs a model file: onnx:PATH/TO/MODEL.onnx")
        from motionmodel.tracking.detectors.onnx import ONNXDetector

        return ONNXDetector(arg, **options)
    raise TrackingError(f"unknown detector {spec!r}; expected one of {', '.join(DETECTOR_NAMES)}")
