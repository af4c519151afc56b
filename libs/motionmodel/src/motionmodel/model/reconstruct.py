"""Rebuilding a clip through a model: every unit projected and re-synthesised in place."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.evaluation import plausibility, project, reconstruction_errors
from motionmodel.model.synthesis import Piece, synthesize_chain
from motionmodel.model.units import GAIT_ACTIONS, gait_cycles


@dataclass(frozen=True, eq=False)
class Reconstruction:
    """The rebuilt units end to end (character 1) and one row of facts per unit."""

    motion: Motion
    units: list[dict[str, Any]]


def reconstruct_clip(model: DeformableModel, clip: Motion) -> Reconstruction:
    """Cut ``clip`` into the model's units, project each and re-synthesise it where it was.

    Units whose keyframe sequence differs from the model's are skipped (and so leave a jump).

    Raises
    ------
    ModelError
        the model's action has no automatic units, or the clip has none of the model's units
    """
    if model.action not in GAIT_ACTIONS:
        raise ModelError(
            f"reconstruct cuts units automatically for {', '.join(GAIT_ACTIONS)}, not {model.action!r}"
        )
    labels = tuple(k.label for k in model.keyframes)
    units = [u for u in gait_cycles(clip, action=model.action) if u.labels == labels]
    if not units:
        raise ModelError(
            f"{clip.name or 'the clip'} has no complete {model.action} cycle with the model's keyframes "
            f"({', '.join(labels)})"
        )
    parts: list[Motion] = []
    rows: list[dict[str, Any]] = []
    for u in units:
        proj = project(model, u)
        rebuilt = synthesize_chain(
            model,
            [Piece(proj.alpha, proj.beta)],
            start=(float(proj.frame_pos[0]), float(proj.frame_pos[1])),
            heading=proj.frame_yaw,
        )[0]
        parts.append(rebuilt if not parts else rebuilt[1:])
        distance, p_value = plausibility(model, proj.alpha, proj.beta)
        rows.append(
            {
                "start": u.start,
                "frames": u.n_frames,
                "error_cm": reconstruction_errors(model, [u])["clip_cm"],
                "mahalanobis": distance,
                "p_value": p_value,
            }
        )
    motion = ops.stack_frames(parts).with_arrays(name=f"{clip.name}_reconstructed")
    return Reconstruction(motion, rows)
