"""The public entry: a motion from one skeleton onto another."""

from __future__ import annotations

from collections.abc import Mapping
from os import PathLike

from motionmodel.core.motion import Motion
from motionmodel.core.skeleton import Skeleton
from motionmodel.retarget.cleanup import keep_planted, reach_effectors
from motionmodel.retarget.joint_map import correspond
from motionmodel.retarget.rig import Rig, as_rig
from motionmodel.retarget.transfer import transfer


def retarget(
    motion: Motion,
    target_skeleton: Rig | Skeleton | str | PathLike[str],
    *,
    joint_map: Mapping[str, str] | None = None,
) -> Motion:
    """``motion`` performed by another skeleton.

    Joints are matched by their names' family (Bandai, CMU, Mixamo, Perception Neuron,
    iClone CC_Base, ASF, Unreal; `joint_map.FAMILIES`) and the torso's structure, then by
    ``joint_map``. Each matched joint turns in the world as the source's does, re-expressed
    through the two rest poses; the root's height and travel scale by the ratio of leg
    lengths and the heading is kept; hands and feet are solved onto the source's (scaled) and
    every foot the source had planted is held still.

    Parameters
    ----------
    motion : the source motion
    target_skeleton : the rig to move: a `Rig`, a `Skeleton` (its rest pose is its offsets),
        or a ``.bvh`` / ``.glb`` file holding one
    joint_map : optional, source joint name -> target joint name, for joints the names do
        not match (or match wrongly); pairs that play no body part (fingers) are carried too

    Returns
    -------
    Motion on the target's skeleton, at the source's frames and fps, metres

    Raises
    ------
    RetargetError
        naming the required body parts a skeleton lacks, or a joint map's unknown names
    """
    rig = as_rig(target_skeleton)
    match = correspond(motion.skeleton, rig.skeleton, joint_map)
    moved = transfer(motion, rig, match)
    out = reach_effectors(moved, match, motion.skeleton, rig)
    return keep_planted(out, motion, match, moved.source_positions)
