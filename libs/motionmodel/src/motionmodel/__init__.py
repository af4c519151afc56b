"""motionmodel: motion data, deformable motion models and crowd tracking, in numpy.

The public names below load on first use, so ``import motionmodel`` stays cheap and a BVH user
never pays for OpenCV.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

_PUBLIC = {
    "Skeleton": "motionmodel.core.skeleton",
    "EndSite": "motionmodel.core.skeleton",
    "Motion": "motionmodel.core.motion",
    "Scene": "motionmodel.core.motion",
    "forward_kinematics": "motionmodel.core.kinematics",
    "forward_kinematics_full": "motionmodel.core.kinematics",
    "read_bvh": "motionmodel.io.bvh",
    "write_bvh": "motionmodel.io.bvh",
    "format_bvh": "motionmodel.io.bvh",
    "read_asf_amc": "motionmodel.io.asfamc",
    "read_motion": "motionmodel.io.formats",
    "MotionModelError": "motionmodel.errors",
    "MotionShapeError": "motionmodel.errors",
    "MotionParseError": "motionmodel.errors",
    "BVHParseError": "motionmodel.errors",
    "ASFAMCParseError": "motionmodel.errors",
    "ModelError": "motionmodel.errors",
}

__all__ = [
    "ASFAMCParseError",
    "BVHParseError",
    "EndSite",
    "ModelError",
    "Motion",
    "MotionModelError",
    "MotionParseError",
    "MotionShapeError",
    "Scene",
    "Skeleton",
    "format_bvh",
    "forward_kinematics",
    "forward_kinematics_full",
    "read_asf_amc",
    "read_bvh",
    "read_motion",
    "write_bvh",
]

if TYPE_CHECKING:
    from motionmodel.core.kinematics import forward_kinematics, forward_kinematics_full
    from motionmodel.core.motion import Motion, Scene
    from motionmodel.core.skeleton import EndSite, Skeleton
    from motionmodel.errors import (
        ASFAMCParseError,
        BVHParseError,
        ModelError,
        MotionModelError,
        MotionParseError,
        MotionShapeError,
    )
    from motionmodel.io.asfamc import read_asf_amc
    from motionmodel.io.bvh import format_bvh, read_bvh, write_bvh
    from motionmodel.io.formats import read_motion


def __getattr__(name: str) -> Any:
    module = _PUBLIC.get(name)
    if module is None:
        raise AttributeError(f"module 'motionmodel' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_PUBLIC])
