"""Small synthetic characters for export tests: known hierarchies, random but smooth motion."""

from __future__ import annotations

import numpy as np

from motionmodel.core.motion import Motion
from motionmodel.core.rotations import quats_from_euler
from motionmodel.core.skeleton import EndSite, Skeleton, skeleton_from_parents

NAMES = ("Hips", "Spine", "Head", "LeftLeg", "LeftFoot", "RightLeg", "RightFoot", "HeadTop")
PARENTS = (-1, 0, 1, 0, 3, 0, 5, 2)
OFFSETS = np.array(
    [
        [0.0, 0.9, 0.0],
        [0.0, 0.25, 0.0],
        [0.0, 0.3, 0.0],
        [0.1, 0.0, 0.0],
        [0.0, -0.45, 0.0],
        [-0.1, 0.0, 0.0],
        [0.0, -0.45, 0.0],
        [0.0, 0.0, 0.0],  # a zero-length bone, as some real rigs have
    ]
)


def synthetic_skeleton() -> Skeleton:
    sk = skeleton_from_parents(NAMES, PARENTS, OFFSETS)
    sites = (EndSite(4, np.array([0.0, -0.05, 0.12])), EndSite(6, np.array([0.0, -0.05, 0.12])))
    return sk.with_changes(end_sites=sites)


def synthetic_motion(
    rng: np.random.Generator, n_frames: int = 40, *, name: str = "synthetic", start_x: float = 0.0
) -> Motion:
    """A character walking along +Z with random smooth joint rotations, 30 fps."""
    sk = synthetic_skeleton()
    angles = np.cumsum(rng.normal(scale=4.0, size=(n_frames, sk.n_joints, 3)), axis=0)
    rotations = quats_from_euler(angles, "ZXY")
    t = np.arange(n_frames) / 30.0
    root = np.stack([start_x + 0.1 * np.sin(t), 0.9 + 0.02 * np.sin(6 * t), 1.2 * t], axis=1)
    return Motion(sk, 30.0, root, rotations, name=name).made_continuous()


def moving_pelvis_motion(rng: np.random.Generator, n_frames: int = 30) -> Motion:
    """A Bandai-like character: the file root stays at the origin, the pelvis below it moves."""
    base = synthetic_skeleton()
    names = ("Root", *base.names)
    parents = [-1, 0, *(p + 1 for p in PARENTS[1:])]
    offsets = np.vstack([np.zeros(3), OFFSETS])
    sk = skeleton_from_parents(names, parents, offsets, pelvis=1)
    angles = np.cumsum(rng.normal(scale=4.0, size=(n_frames, sk.n_joints, 3)), axis=0)
    angles[:, 0] = 0.0
    hips = np.stack([np.zeros(n_frames), 0.9 + np.zeros(n_frames), np.linspace(0.0, 1.5, n_frames)], axis=1)
    return Motion(
        sk, 30.0, np.zeros((n_frames, 3)), quats_from_euler(angles, "ZXY"), {1: hips}, name="bandai_like"
    ).made_continuous()
