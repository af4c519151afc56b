"""Real clips for the analysis and ops tests, read once per session, and a small synthetic rig."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from motionmodel.core.motion import Motion
from motionmodel.core.skeleton import EndSite, skeleton_from_parents
from motionmodel.io.formats import read_motion
from tests.conftest import data_dir

# One clip per skeleton family of SOURCES.md, with the heel and toe joints a person reads off
# the joint names.
FAMILY_CLIPS = {
    "bandai": ("walk/bandai2/dataset-2_walk_normal_001.bvh", "Foot_L", "Toes_L"),
    "cmu_cgspeed": ("walk/cmu_cgspeed/16_11.bvh", "LeftFoot", "LeftToeBase"),
    "cmu_3dsmax": ("walk/cmu_3dsmax/131_01.bvh", "LeftAnkle", "LeftToe"),
    "xia": ("walk/xia/neutral_01_000.bvh", "LeftFoot", "LeftToeBase"),
    "cmu_asf_amc": ("walk/cmu35/35_01.amc", "lfoot", "ltoes"),
    "iclone": ("walk/cmu07_iclone/007_02.bvh", "CC_Base_L_Foot", "CC_Base_L_ToeBase"),
    "iclone_boneroot": ("walk/cmu07_iclone/007_01.bvh", "CC_Base_L_Foot", "CC_Base_L_ToeBase"),
    "accad": ("walk/other/Swagger_accad.bvh", "lfoot", "ltoes"),
    "pymo": ("walk/other/AV_8Walk_Meredith_HVHA_Rep1.bvh", "LeftFoot", "LeftToeBase"),
    "asf_names_bvh": ("pairs/18_01_subjectA.bvh", "lfoot", "ltoes"),
    "perception_neuron": ("misc/squat/down_1Char00_neuron.bvh", "LeftFoot", None),
    "mixamo": ("misc/parser_tests/test_freebvh.bvh", "mixamorig:LeftFoot", "mixamorig:LeftToeBase"),
    "mocapbank": ("misc/parser_tests/test_mocapbank.bvh", "LeftAnkle", None),
}


@lru_cache(maxsize=64)
def clip(relative: str) -> Motion:
    """A shared mocap clip by its path below ``mocap/`` (read once; treat as read-only)."""
    return read_motion(Path(data_dir()) / "mocap" / relative)


LEG_NAMES = (
    "Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase",
    "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase", "Spine", "LeftArm", "LeftForeArm", "RightArm",
    "RightForeArm",
)  # fmt: skip
LEG_PARENTS = (-1, 0, 1, 2, 3, 0, 5, 6, 7, 0, 9, 10, 9, 12)


def synthetic_rig(rng: np.random.Generator, n_frames: int = 60, fps: float = 30.0) -> Motion:
    """A small, slightly asymmetric biped with random smooth rotations, walking along +Z.

    The left side mirrors the right except for small offset differences, so mirroring has to
    swap offsets too.
    """
    offsets = np.array(
        [
            [0.0, 0.0, 0.0],
            [0.10, -0.05, 0.0],
            [0.0, -0.42, 0.01],
            [0.0, -0.40, 0.0],
            [0.0, -0.08, 0.12],
            [-0.11, -0.05, 0.0],
            [0.0, -0.43, 0.0],
            [0.0, -0.41, 0.01],
            [0.0, -0.08, 0.13],
            [0.0, 0.2, 0.0],
            [0.18, 0.25, 0.0],
            [0.28, 0.0, 0.0],
            [-0.19, 0.25, 0.0],
            [-0.27, 0.0, 0.0],
        ]
    )
    sk = skeleton_from_parents(LEG_NAMES, LEG_PARENTS, offsets).with_changes(
        end_sites=(EndSite(4, np.array([0.0, 0.0, 0.05])), EndSite(8, np.array([0.01, 0.0, 0.05])))
    )
    steps = rng.normal(scale=0.05, size=(n_frames, sk.n_joints, 3))
    rotations = (
        Rotation.from_rotvec(np.cumsum(steps, axis=0).reshape(-1, 3)).as_quat().reshape(n_frames, -1, 4)
    )
    t = np.arange(n_frames) / fps
    root = np.stack([0.05 * np.sin(2 * t), 0.95 + 0.02 * np.sin(8 * t), 1.1 * t], axis=1)
    return Motion(sk, fps, root, rotations, name="rig").made_continuous()
