"""The training report of a model: what `motionmodel train --report` writes and the service shows."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from motionmodel.model.deformable import DeformableModel
from motionmodel.model.evaluation import error_report
from motionmodel.model.units import MotionUnit


def training_report(
    model: DeformableModel, units: Sequence[MotionUnit], *, leave_one_take_out: bool = True
) -> dict[str, Any]:
    """Units, m and n, the explained-variance curves, the knobs (R^2, ranges) and the
    reconstruction error (cm; training-set, and leave-one-take-out, which retrains once per
    take, unless ``leave_one_take_out`` is False). JSON-able."""
    variance = float(model.info.get("variance", 0.95))
    report: dict[str, Any] = {
        "action": model.action,
        "units": len(units),
        "takes": len({u.source for u in units}),
        "characters": model.n_characters,
        "m": model.m,
        "n": model.n,
        "variance": variance,
        "label_sequence": [k.label for k in model.keyframes],
        "geometry_variance_curve": [float(v) for v in model.geometry.variance_ratio.cumsum()],
        "timing_variance_curve": [float(v) for v in model.timing.variance_ratio.cumsum()],
        "knobs": model.knob_set.describe() if model.knobs is not None else [],
        "timings_s": model.info.get("timings_s", {}),
        "reference": model.info.get("reference"),
    }
    if leave_one_take_out:
        report["reconstruction_error_cm"] = error_report(units, variance=variance)
    return report
