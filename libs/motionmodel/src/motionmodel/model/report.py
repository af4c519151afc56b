"""The training report of a model: what `motionmodel train --report` writes and the service shows."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from motionmodel.model.deformable import DeformableModel
from motionmodel.model.evaluation import error_report
from motionmodel.model.units import MotionUnit


def variance_of(model: DeformableModel) -> float:
    """The kept-variance fraction the model was trained at."""
    return float(model.info.get("variance", 0.95))


def _summary(model: DeformableModel, units: int, takes: int) -> dict[str, Any]:
    """What every model's report opens with: its action, what it was trained on and its PCA."""
    return {
        "action": model.action,
        "units": units,
        "takes": takes,
        "characters": model.n_characters,
        "m": model.m,
        "n": model.n,
        "variance": variance_of(model),
        "label_sequence": [k.label for k in model.keyframes],
        "geometry_variance_curve": [float(v) for v in model.geometry.variance_ratio.cumsum()],
        "timing_variance_curve": [float(v) for v in model.timing.variance_ratio.cumsum()],
        "knobs": model.knob_set.describe() if model.knobs is not None else [],
        "timings_s": model.info.get("timings_s", {}),
        "reference": model.info.get("reference"),
    }


def training_report(
    model: DeformableModel, units: Sequence[MotionUnit], *, leave_one_take_out: bool = True
) -> dict[str, Any]:
    """Units, m and n, the explained-variance curves, the knobs (R^2, ranges) and the
    reconstruction error (cm; training-set, and leave-one-take-out, which retrains once per
    take, unless ``leave_one_take_out`` is False). JSON-able."""
    report = _summary(model, len(units), len({u.source for u in units}))
    if leave_one_take_out:
        report["reconstruction_error_cm"] = error_report(units, variance=variance_of(model))
    return report


ACTION_FACTS = ("kind", "gesture", "side", "few_takes", "note", "sources", "left_out", "clips")


def action_report(model: DeformableModel) -> dict[str, Any]:
    """The report of a non-cyclic action's model (``model.actions.train_action``): the summary
    every report has, how long one unit plays (s), and what its info says of its takes:
    ``few_takes`` (and a ``note`` on how little it knows) when it has fewer than a PCA needs,
    the takes used (``sources``) and those left out. JSON-able."""
    info = model.info
    report = _summary(model, int(info.get("units", 0)), int(info.get("takes", 0)))
    report.update({key: info[key] for key in ACTION_FACTS if key in info})
    report["few_takes"] = bool(info.get("few_takes", False))
    report["duration_s"] = float(model.duration())
    return report
