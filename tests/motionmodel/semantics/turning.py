"""How a motion turns, measured in the tests the way a reader would (not the quality report's
measure: that looks at accelerations and sliding feet, not at turning)."""

from __future__ import annotations

import numpy as np

from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import heading_angles
from motionmodel.model.deformable import DeformableModel


def yaw_deg(motion: Motion, model: DeformableModel) -> np.ndarray:
    """The pelvis's heading per frame, degrees, unwrapped."""
    _, quat = ops.pelvis_transforms(motion)
    return np.degrees(np.unwrap(heading_angles(quat, model.layout.characters[0].forward_axis)))


def peak_yaw_rate(motion: Motion, model: DeformableModel) -> float:
    """Degrees per second, the fastest the pelvis turns over a 0.2 s window."""
    yaw = yaw_deg(motion, model)
    w = max(1, round(0.2 * motion.fps))
    return float(np.abs(yaw[w:] - yaw[:-w]).max() / (w / motion.fps))
