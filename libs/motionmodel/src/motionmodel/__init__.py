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
    "resample": "motionmodel.core.ops",
    "concatenate": "motionmodel.core.ops",
    "mirror": "motionmodel.core.ops",
    "headings": "motionmodel.core.ops",
    "planar_root_path": "motionmodel.core.ops",
    "read_bvh": "motionmodel.io.bvh",
    "write_bvh": "motionmodel.io.bvh",
    "format_bvh": "motionmodel.io.bvh",
    "read_asf_amc": "motionmodel.io.asfamc",
    "read_motion": "motionmodel.io.formats",
    "write_motion": "motionmodel.io.formats",
    "write_glb": "motionmodel.io.gltf",
    "glb_bytes": "motionmodel.io.gltf",
    "read_glb": "motionmodel.io.glb_read",
    "scene_from_glb": "motionmodel.io.glb_read",
    "read_glb_motion": "motionmodel.io.glb_read",
    "write_scene_bvh_zip": "motionmodel.io.bvh_zip",
    "read_bvh_zip": "motionmodel.io.bvh_zip",
    "ClipLimits": "motionmodel.io.checked",
    "read_checked_clip": "motionmodel.io.checked",
    "check_clip": "motionmodel.io.checked",
    "ExportLimits": "motionmodel.io.export",
    "encode_motion": "motionmodel.io.export",
    "Trajectory": "motionmodel.io.trajectories",
    "read_trajectories": "motionmodel.io.trajectories",
    "read_mot": "motionmodel.io.trajectories",
    "write_mot": "motionmodel.io.trajectories",
    "detect_contacts": "motionmodel.analysis.contacts",
    "find_feet": "motionmodel.analysis.contacts",
    "Keyframe": "motionmodel.analysis.keyframes",
    "detect_keyframes": "motionmodel.analysis.keyframes",
    "step_count": "motionmodel.analysis.keyframes",
    "Measurements": "motionmodel.analysis.measurements",
    "measure": "motionmodel.analysis.measurements",
    "skating_ratio": "motionmodel.analysis.measurements",
    "summarize_motion": "motionmodel.analysis.summary",
    "DeformableModel": "motionmodel.model.deformable",
    "train_model": "motionmodel.model.training",
    "train_action": "motionmodel.model.actions",
    "TRAINABLE_ACTIONS": "motionmodel.semantics.trainable",
    "trainable_actions": "motionmodel.semantics.trainable",
    "generate": "motionmodel.model.generate",
    "save_model": "motionmodel.model.storage",
    "load_model": "motionmodel.model.storage",
    "retarget": "motionmodel.retarget.api",
    "write_preview_png": "motionmodel.render.preview",
    "write_preview_animation": "motionmodel.render.animation",
    "track_video": "motionmodel.tracking.pipeline",
    "TrackingResult": "motionmodel.tracking.pipeline",
    "Homography": "motionmodel.tracking.ground",
    "MotionModelError": "motionmodel.errors",
    "MotionShapeError": "motionmodel.errors",
    "MotionParseError": "motionmodel.errors",
    "BVHParseError": "motionmodel.errors",
    "ASFAMCParseError": "motionmodel.errors",
    "GLTFParseError": "motionmodel.errors",
    "TrajectoryParseError": "motionmodel.errors",
    "ModelError": "motionmodel.errors",
    "ContactError": "motionmodel.errors",
    "RetargetError": "motionmodel.errors",
    "ClipLimitError": "motionmodel.errors",
    "ExportLimitError": "motionmodel.errors",
    "ZipArchiveError": "motionmodel.errors",
    "VideoError": "motionmodel.errors",
    "TrackingError": "motionmodel.errors",
    "HomographyError": "motionmodel.errors",
}

__all__ = [
    "TRAINABLE_ACTIONS",
    "ASFAMCParseError",
    "BVHParseError",
    "ClipLimitError",
    "ClipLimits",
    "ContactError",
    "DeformableModel",
    "EndSite",
    "ExportLimitError",
    "ExportLimits",
    "GLTFParseError",
    "Homography",
    "HomographyError",
    "Keyframe",
    "Measurements",
    "ModelError",
    "Motion",
    "MotionModelError",
    "MotionParseError",
    "MotionShapeError",
    "RetargetError",
    "Scene",
    "Skeleton",
    "TrackingError",
    "TrackingResult",
    "Trajectory",
    "TrajectoryParseError",
    "VideoError",
    "ZipArchiveError",
    "check_clip",
    "concatenate",
    "detect_contacts",
    "detect_keyframes",
    "encode_motion",
    "find_feet",
    "format_bvh",
    "forward_kinematics",
    "forward_kinematics_full",
    "generate",
    "glb_bytes",
    "headings",
    "load_model",
    "measure",
    "mirror",
    "planar_root_path",
    "read_asf_amc",
    "read_bvh",
    "read_bvh_zip",
    "read_checked_clip",
    "read_glb",
    "read_glb_motion",
    "read_mot",
    "read_motion",
    "read_trajectories",
    "resample",
    "retarget",
    "save_model",
    "scene_from_glb",
    "skating_ratio",
    "step_count",
    "summarize_motion",
    "track_video",
    "train_action",
    "train_model",
    "trainable_actions",
    "write_bvh",
    "write_glb",
    "write_mot",
    "write_motion",
    "write_preview_animation",
    "write_preview_png",
    "write_scene_bvh_zip",
]

if TYPE_CHECKING:
    from motionmodel.analysis.contacts import detect_contacts, find_feet
    from motionmodel.analysis.keyframes import Keyframe, detect_keyframes, step_count
    from motionmodel.analysis.measurements import Measurements, measure, skating_ratio
    from motionmodel.analysis.summary import summarize_motion
    from motionmodel.core.kinematics import forward_kinematics, forward_kinematics_full
    from motionmodel.core.motion import Motion, Scene
    from motionmodel.core.ops import concatenate, headings, mirror, planar_root_path, resample
    from motionmodel.core.skeleton import EndSite, Skeleton
    from motionmodel.errors import (
        ASFAMCParseError,
        BVHParseError,
        ClipLimitError,
        ContactError,
        ExportLimitError,
        GLTFParseError,
        HomographyError,
        ModelError,
        MotionModelError,
        MotionParseError,
        MotionShapeError,
        RetargetError,
        TrackingError,
        TrajectoryParseError,
        VideoError,
        ZipArchiveError,
    )
    from motionmodel.io.asfamc import read_asf_amc
    from motionmodel.io.bvh import format_bvh, read_bvh, write_bvh
    from motionmodel.io.bvh_zip import read_bvh_zip, write_scene_bvh_zip
    from motionmodel.io.checked import ClipLimits, check_clip, read_checked_clip
    from motionmodel.io.export import ExportLimits, encode_motion
    from motionmodel.io.formats import read_motion, write_motion
    from motionmodel.io.glb_read import read_glb, read_glb_motion, scene_from_glb
    from motionmodel.io.gltf import glb_bytes, write_glb
    from motionmodel.io.trajectories import Trajectory, read_mot, read_trajectories, write_mot
    from motionmodel.model.actions import train_action
    from motionmodel.model.deformable import DeformableModel
    from motionmodel.model.generate import generate
    from motionmodel.model.storage import load_model, save_model
    from motionmodel.model.training import train_model
    from motionmodel.render.animation import write_preview_animation
    from motionmodel.render.preview import write_preview_png
    from motionmodel.retarget.api import retarget
    from motionmodel.semantics.trainable import TRAINABLE_ACTIONS, trainable_actions
    from motionmodel.tracking.ground import Homography
    from motionmodel.tracking.pipeline import TrackingResult, track_video


def __getattr__(name: str) -> Any:
    module = _PUBLIC.get(name)
    if module is None:
        raise AttributeError(f"module 'motionmodel' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_PUBLIC])
