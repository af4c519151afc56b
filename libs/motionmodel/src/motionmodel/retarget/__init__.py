"""Retargeting: motion from one skeleton onto another (joint matching, pose transfer, feet)."""

from motionmodel.retarget.api import retarget
from motionmodel.retarget.chain import chain_after
from motionmodel.retarget.joint_map import Correspondence, correspond, find_roles
from motionmodel.retarget.rig import Rig, read_rig

__all__ = ["Correspondence", "Rig", "chain_after", "correspond", "find_roles", "read_rig", "retarget"]
