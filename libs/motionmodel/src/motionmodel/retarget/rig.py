"""Target rigs: a skeleton and its rest pose, from a Skeleton, a BVH file or a GLB file's skin."""

from __future__ import annotations

import re
from dataclasses import dataclass
from os import PathLike, fspath
from pathlib import Path

import numpy as np

from motionmodel.core.kinematics import chain_transforms
from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import MotionParseError, RetargetError

RIG_SUFFIXES = (".bvh", ".glb")


@dataclass(frozen=True, eq=False)
class Rig:
    """A skeleton to retarget onto, and the pose its joints' frames are defined in.

    Attributes
    ----------
    skeleton : the joint hierarchy (offsets in metres)
    rest_rotations : array, shape (J, 4), unit quaternions (x, y, z, w), each joint's local
        rotation in the rest pose: identity for a BVH skeleton (its rest pose is the offsets
        alone), the bind pose for a glTF skin
    hold_rotations : array, shape (J, 4), or None: the local rotations joints no source joint
        drives are held at (the rest pose's when None). A BVH rig holds them as its file's
        first frame does: a rest pose of bare offsets can be far from any pose the rig is
        animated in (iClone's face turns 90 degrees about the neck through the
        ``CC_Base_FacialBone`` rotation that every frame of its files carries).
    name : where it came from, for messages
    """

    skeleton: Skeleton
    rest_rotations: np.ndarray
    name: str = ""
    hold_rotations: np.ndarray | None = None

    def __post_init__(self) -> None:
        rest = np.asarray(self.rest_rotations, dtype=np.float64)
        if rest.shape != (self.skeleton.n_joints, 4):
            raise RetargetError(
                f"rig {self.name!r}: rest_rotations must be ({self.skeleton.n_joints}, 4), got {rest.shape}"
            )
        norms = np.linalg.norm(rest, axis=1)
        if not np.all(np.isfinite(norms)) or np.any(np.abs(norms - 1.0) > 1e-3):
            raise RetargetError(f"rig {self.name!r}: rest_rotations must be unit quaternions")
        object.__setattr__(self, "rest_rotations", rest / norms[:, None])
        if self.hold_rotations is not None:
            hold = np.asarray(self.hold_rotations, dtype=np.float64)
            if hold.shape != rest.shape:
                raise RetargetError(
                    f"rig {self.name!r}: hold_rotations must be {rest.shape}, got {hold.shape}"
                )
            object.__setattr__(self, "hold_rotations", hold / np.linalg.norm(hold, axis=1, keepdims=True))

    @property
    def held(self) -> np.ndarray:
        """The local rotations (J, 4) of joints no source joint drives."""
        return self.rest_rotations if self.hold_rotations is None else self.hold_rotations

    @classmethod
    def of(cls, skeleton: Skeleton, name: str = "") -> Rig:
        """A skeleton whose rest pose is its offsets with every rotation zero (BVH's)."""
        return cls(skeleton, np.tile([0.0, 0.0, 0.0, 1.0], (skeleton.n_joints, 1)), name)

    def rest_transforms(self) -> tuple[np.ndarray, np.ndarray]:
        """World positions (J, 3), metres, and rotations (J, 4) of the rest pose."""
        sk = self.skeleton
        pos, quats = chain_transforms(sk.parents, sk.offsets, {0: sk.offsets[:1]}, self.rest_rotations[None])
        return pos[0], quats[0]


def rig_from_glb(source: str | PathLike[str] | bytes, skin: int = 0) -> Rig:
    """The skeleton and bind pose of a GLB file's skin (no animation needed).

    The rest pose is the bind pose: the joints' world rotations from the inverse bind
    matrices where the skin has them (a node's own rotation may hold an animation's first
    frame, as ours do), else the nodes' own rotations. Bone offsets are the nodes'
    translations; node scales must be 1 (a scaled bone would change the skeleton's lengths,
    which a Skeleton cannot hold).
    """
    from motionmodel.io.glb_read import _skeleton_from_skin, _skin_topology, read_glb

    asset = read_glb(source)
    where = asset.source or "GLB"
    if not asset.document.get("skins"):
        raise RetargetError(f"{where}: the file has no skin, so no skeleton to retarget onto")
    order, parents = _skin_topology(asset, skin)
    skeleton = _skeleton_from_skin(asset, skin, order, parents, [])
    nodes = asset.nodes
    rotations = np.array([nodes[n].get("rotation", [0.0, 0.0, 0.0, 1.0]) for n in order], dtype=np.float64)
    scales = np.array([nodes[n].get("scale", [1.0, 1.0, 1.0]) for n in order], dtype=np.float64)
    if np.any(np.abs(scales - 1.0) > 1e-4):
        bad = [skeleton.names[k] for k in np.flatnonzero(np.any(np.abs(scales - 1.0) > 1e-4, axis=1))]
        raise RetargetError(
            f"{where}: joints {', '.join(bad[:8])} have a scale other than 1; apply the scale first"
        )
    ibm_index = asset._get("skins", skin).get("inverseBindMatrices")
    if ibm_index is not None:
        rotations = _bind_rotations(
            asset.accessor(int(ibm_index)),
            [int(j) for j in asset._get("skins", skin)["joints"]],
            order,
            parents,
            where,
        )
    return Rig(skeleton, rotations, name=fspath(source) if isinstance(source, str | PathLike) else "GLB")


def _bind_rotations(
    ibm: np.ndarray, joints: list[int], order: list[int], parents: np.ndarray, where: str
) -> np.ndarray:
    """Local rest rotations (J, 4) of the joints in ``order`` from the skin's inverse bind
    matrices (listed in the skin's ``joints`` order)."""
    from motionmodel.core.rotations import quat_conjugate, quat_multiply, quats_from_matrices

    by_node = dict(zip(joints, np.asarray(ibm, dtype=np.float64).reshape(-1, 4, 4), strict=False))
    try:
        world = np.stack([np.linalg.inv(by_node[n])[:3, :3] for n in order])
    except (KeyError, np.linalg.LinAlgError):
        raise RetargetError(f"{where}: the skin's inverse bind matrices are missing or singular") from None
    world /= np.linalg.norm(world, axis=1, keepdims=True)  # a uniform bind scale is not a rotation
    quats = quats_from_matrices(world)
    local = quats.copy()
    has_parent = parents >= 0
    local[has_parent] = quat_multiply(quat_conjugate(quats[parents[has_parent]]), quats[has_parent])
    return local


_MOTION_LINE = re.compile(rb"^[ \t]*MOTION\b", re.MULTILINE)


def rig_from_bvh(
    source: str | PathLike[str] | bytes, *, name: str | None = None, max_joints: int = 10_000
) -> Rig:
    """The skeleton of a BVH file, and its first frame for the joints no source joint drives.

    A rig needs only the hierarchy: the MOTION section may have no frames, or be left out
    (then the rest pose is also the pose undriven joints hold).

    Parameters
    ----------
    source : a path, or the file's bytes
    name : what to call it in messages (the path by default)
    max_joints : the most joints accepted
    """
    from motionmodel.io.bvh import read_bvh

    label = name or (fspath(source) if isinstance(source, str | PathLike) else "BVH")
    data = Path(source).read_bytes() if isinstance(source, str | PathLike) else source
    if not _MOTION_LINE.search(data):
        data = data.rstrip() + b"\nMOTION\nFrames: 0\nFrame Time: 0.0333333\n"
    motion = read_bvh(data, name=label, source_name=label, max_joints=max_joints)
    rig = Rig.of(motion.skeleton, name=label)
    hold = motion.rotations[0] if motion.n_frames else None
    return Rig(rig.skeleton, rig.rest_rotations, rig.name, hold_rotations=hold)


def read_rig(path: str | PathLike[str]) -> Rig:
    """A target rig from a ``.bvh`` file (its skeleton, and its first frame for the joints no
    source joint drives) or a ``.glb`` file (its first skin's skeleton and bind pose)."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix == ".bvh":
        return rig_from_bvh(p, name=str(p))
    if suffix == ".glb":
        return rig_from_glb(p)
    raise MotionParseError(
        f"{p}: a rig must be one of {', '.join(RIG_SUFFIXES)}, not {suffix or '(no suffix)'}", source=str(p)
    )


def as_rig(target: Rig | Skeleton | str | PathLike[str]) -> Rig:
    """``target`` as a Rig: a Rig as it is, a Skeleton with a zero-rotation rest pose, a path read."""
    if isinstance(target, Rig):
        return target
    if isinstance(target, Skeleton):
        return Rig.of(target)
    if isinstance(target, str | PathLike):
        return read_rig(target)
    raise RetargetError(f"target must be a Rig, a Skeleton or a .bvh/.glb path, got {type(target).__name__}")
