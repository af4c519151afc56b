"""Pose transfer: world bone rotations re-expressed through the two rest poses, and the root.

Each matched joint gets an anatomical frame in each rest pose: its bone's direction (towards
the next matched joint) and a body axis across it, the body's left for the torso and legs,
its forward for the arms (the one axis that stays across the bone in a T-pose, an A-pose and
the Bandai and iClone rests, whose limbs lie along the spine). Rest poses disagree about
which way a joint's local axes point, but the anatomical frame means the same in both; so a
source joint's world rotation, carried through its own frame and back out of the target's,
poses the target joint the same way: ``G_t = G_s A_s A_t^-1``. A bone whose matched child is
reached through joints the other skeleton does not have (CMU's ``Neck`` under ``Neck1``) is
then swung onto the source's actual direction to that child, so joint positions follow the
source even where the chains differ. Unmatched target joints keep their rest rotation, or
the rig's held one below the matched joints (`Rig.held`: fingers, face).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from motionmodel.core.kinematics import forward_kinematics_full
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import (
    make_continuous,
    matrices_from_quats,
    quat_conjugate,
    quat_multiply,
    quat_normalize,
    quat_rotate,
    quats_from_matrices,
)
from motionmodel.errors import RetargetError
from motionmodel.retarget.joint_map import SIDES, Correspondence
from motionmodel.retarget.rig import Rig

_EPS = 1e-9

# Per role: the role its bone points to (None: it continues its parent role's bone), the body
# axis across it, and whether its direction is re-aimed at the source's matched child.
_BONES: dict[str, tuple[tuple[str, ...], str, bool]] = {
    "hips": (("chest",), "left", False),
    "spine": (("chest",), "left", True),
    "chest": (("neck", "head"), "shoulders", True),
    "neck": (("head",), "shoulders", True),
    "head": ((), "shoulders", False),
}
for _side in SIDES:
    _BONES.update(
        {
            f"{_side}_shoulder": ((f"{_side}_upper_arm",), "forward", True),
            f"{_side}_upper_arm": ((f"{_side}_forearm",), "forward", True),
            f"{_side}_forearm": ((f"{_side}_hand",), "forward", True),
            f"{_side}_hand": ((), "forward", False),
            f"{_side}_thigh": ((f"{_side}_shin",), "left", True),
            f"{_side}_shin": ((f"{_side}_foot",), "left", True),
            f"{_side}_foot": ((f"{_side}_toe",), "left", True),
            f"{_side}_toe": ((), "left", False),
        }
    )
# The role whose bone a childless role continues (the hand goes on along the forearm).
_CONTINUES = {
    "head": ("neck", "chest"),
    **{
        f"{s}_{p}": (f"{s}_{q}",)
        for s in SIDES
        for p, q in (("hand", "forearm"), ("toe", "foot"), ("foot", "shin"))
    },
}


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), _EPS)


def _aim_child(role: str, roles: Mapping[str, object]) -> str | None:
    """The matched role ``role``'s bone points to, or None."""
    for child in _BONES[role][0]:
        if child in roles:
            return child
    return None


@dataclass(frozen=True)
class RestFrames:
    """One skeleton's anatomical frames at rest, for the roles of a correspondence.

    Attributes
    ----------
    roles : role -> joint
    local : role -> array (4,), the anatomical frame in the joint's own axes (a unit quaternion)
    leg_length : metres, mean over both legs of thigh plus shin
    hip_offset : array (3,), metres, the midpoint of the two thighs in the hips joint's axes
    """

    roles: dict[str, int]
    local: dict[str, np.ndarray]
    leg_length: float
    hip_offset: np.ndarray

    @classmethod
    def of(cls, rig: Rig, roles: dict[str, int]) -> RestFrames:
        pos, world = rig.rest_transforms()
        left = _unit(pos[roles["left_thigh"]] - pos[roles["right_thigh"]])
        up = pos[roles["chest"]] - pos[roles["hips"]]
        up = _unit(up - np.dot(up, left) * left)
        axes = {"left": left, "forward": np.cross(left, up)}
        shoulders = pos[roles.get("left_upper_arm", -1)] - pos[roles.get("right_upper_arm", -1)]
        axes["shoulders"] = shoulders if np.linalg.norm(shoulders) > _EPS else left
        names = list(roles)
        joints = np.array([roles[r] for r in names], dtype=np.int64)
        primary = np.stack([_primary(role, roles, pos, up) for role in names])
        across = np.stack([axes[_BONES[role][1]] for role in names])
        # All frames in one conversion: scipy's per-call cost was most of a short clip's time.
        frames = quats_from_matrices(_frames(primary, across, fallback=axes["forward"]))
        quats = quat_multiply(quat_conjugate(world[joints]), frames)
        local = dict(zip(names, quats, strict=True))
        lengths = [
            np.linalg.norm(pos[roles[f"{s}_shin"]] - pos[roles[f"{s}_thigh"]])
            + np.linalg.norm(pos[roles[f"{s}_foot"]] - pos[roles[f"{s}_shin"]])
            for s in SIDES
        ]
        leg = float(np.mean(lengths))
        if not leg > 1e-4:
            raise RetargetError(f"rig {rig.name!r}: its legs have no length, so nothing to scale by")
        mid = 0.5 * (pos[roles["left_thigh"]] + pos[roles["right_thigh"]])
        hip_offset = quat_rotate(quat_conjugate(world[roles["hips"]]), mid - pos[roles["hips"]])
        return cls(roles, local, leg, hip_offset)


def _primary(role: str, roles: dict[str, int], pos: np.ndarray, up: np.ndarray) -> np.ndarray:
    """The rest direction of ``role``'s bone: towards its matched child, else along the bone it
    continues, else up."""
    child = _aim_child(role, roles)
    if child is not None:
        v = pos[roles[child]] - pos[roles[role]]
        if np.linalg.norm(v) > 1e-6:
            return _unit(v)
    for parent in _CONTINUES.get(role, ()):
        if parent in roles:
            v = pos[roles[role]] - pos[roles[parent]]
            if np.linalg.norm(v) > 1e-6:
                return _unit(v)
    return up


def _frames(primary: np.ndarray, across: np.ndarray, *, fallback: np.ndarray) -> np.ndarray:
    """Rotation matrices (K, 3, 3) whose columns are ``primary`` (K, 3), ``across`` (K, 3)
    made orthogonal to it, and their cross product; ``fallback`` (3,) stands in for an
    ``across`` along the bone."""

    def off_bone(v: np.ndarray) -> np.ndarray:
        return v - np.sum(v * primary, axis=-1, keepdims=True) * primary

    side = off_bone(across)
    along = np.linalg.norm(side, axis=-1) < 1e-3 * np.maximum(np.linalg.norm(across, axis=-1), _EPS)
    side[along] = off_bone(np.broadcast_to(fallback, primary.shape))[along]
    side = _unit(side)
    return np.stack([primary, side, np.cross(primary, side)], axis=-1)


def _swing(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Shortest rotations (..., 4) taking unit vectors ``a`` onto ``b`` (..., 3)."""
    w = 1.0 + np.sum(a * b, axis=-1, keepdims=True)
    q = np.concatenate([np.cross(a, b), w], axis=-1)
    # Opposite vectors: any half turn about an axis across them.
    opposite = w[..., 0] < 1e-9
    if np.any(opposite):
        axis = np.cross(a[opposite], [1.0, 0.0, 0.0])
        weak = np.linalg.norm(axis, axis=-1) < 1e-6
        axis[weak] = np.cross(a[opposite][weak], [0.0, 1.0, 0.0])
        q[opposite] = np.concatenate([_unit(axis), np.zeros((len(axis), 1))], axis=-1)
    return quat_normalize(q)


def world_rotations(
    source: Motion,
    kinematics: tuple[np.ndarray, np.ndarray],
    rig: Rig,
    match: Correspondence,
    frames: tuple[RestFrames, RestFrames],
) -> np.ndarray:
    """The target's world joint rotations (T, J, 4) posed like the source.

    Parameters
    ----------
    kinematics : the source's forward kinematics, positions (T, Js, 3) and rotations (T, Js, 4)
    frames : the source's and the target's `RestFrames` for ``match``
    """
    s_pos, s_world = kinematics
    s_frames, t_frames = frames
    n, sk = source.n_frames, rig.skeleton
    rest = _held_rotations(rig, {t for _, t in match.roles.values()})
    driven = {t for _, t in match.extra}
    roles = list(match.roles)
    s_joints = np.array([match.source(r) for r in roles], dtype=np.int64)
    t_joints = np.array([match.target(r) for r in roles], dtype=np.int64)
    s_local = np.stack([s_frames.local[r] for r in roles])
    offsets = quat_multiply(s_local, quat_conjugate(np.stack([t_frames.local[r] for r in roles])))
    q = quat_multiply(s_world[:, s_joints], offsets)
    # The bones re-aimed at the source's matched child, all at once.
    aimed, children = [], []
    for k, role in enumerate(roles):
        child = _aim_child(role, match.roles) if _BONES[role][2] else None
        # A target joint between this one and the child that turns with a source joint of its
        # own (iClone's NeckTwist02 onto iClone) already bends the bone as the source's does.
        if child is None or driven.intersection(_between(sk.parents, int(t_joints[k]), match.target(child))):
            continue
        actual = s_pos[:, match.source(child)] - s_pos[:, s_joints[k]]
        if np.all(np.linalg.norm(actual, axis=-1) > 1e-6):
            aimed.append(k)
            children.append(match.source(child))
    if aimed:
        actual = _unit(s_pos[:, children] - s_pos[:, s_joints[aimed]])
        rest_primary = np.stack([_rest_primary(t_frames, roles[k]) for k in aimed])
        # Where the target bones point now: their rest primaries, carried by q.
        primary = quat_rotate(q[:, aimed], np.broadcast_to(rest_primary, actual.shape))
        q[:, aimed] = quat_multiply(_swing(primary, actual), q[:, aimed])
    mapped: dict[int, np.ndarray] = {int(t): q[:, k] for k, t in enumerate(t_joints)}
    extra_offsets = _extra_offsets(source, rig, match)
    for (s, t), offset in extra_offsets.items():
        mapped.setdefault(t, quat_multiply(s_world[:, s], offset))
    world = np.empty((n, sk.n_joints, 4))
    for j in range(sk.n_joints):
        if j in mapped:
            world[:, j] = mapped[j]
            continue
        parent = int(sk.parents[j])
        world[:, j] = rest[j] if parent < 0 else quat_multiply(world[:, parent], rest[j])
    return world


def _held_rotations(rig: Rig, driven: set[int]) -> np.ndarray:
    """Local rotations (J, 4) of the joints no role drives: the rig's held pose (`Rig.held`)
    for those with no driven joint below them (fingers, face), the rest pose for those
    between driven joints (CMU's LHipJoint), whose rest the rest frames were measured in."""
    parents = rig.skeleton.parents
    above_driven = np.zeros(len(parents), dtype=bool)
    for j in range(len(parents) - 1, 0, -1):
        if above_driven[j] or j in driven:
            above_driven[parents[j]] = True
    return np.where(above_driven[:, None], rig.rest_rotations, rig.held)


def _between(parents: np.ndarray, top: int, bottom: int) -> list[int]:
    """The joints strictly between ``bottom`` and its ancestor ``top``."""
    out, j = [], int(parents[bottom])
    while j >= 0 and j != top:
        out.append(j)
        j = int(parents[j])
    return out


def _rest_primary(frames: RestFrames, role: str) -> np.ndarray:
    """The role's bone direction in its joint's own axes: the anatomical frame's first axis."""
    return matrices_from_quats(frames.local[role])[:, 0]


def _extra_offsets(source: Motion, rig: Rig, match: Correspondence) -> dict[tuple[int, int], np.ndarray]:
    """For the explicit map's extra pairs: the rest-to-rest world offset ``R_s^-1 R_t``, so the
    target joint turns from its rest pose as the source joint turns from its own."""
    if not match.extra:
        return {}
    from motionmodel.retarget.rig import Rig as _Rig

    _, s_world = _Rig.of(source.skeleton).rest_transforms()
    _, t_world = rig.rest_transforms()
    return {(s, t): quat_multiply(quat_conjugate(s_world[s]), t_world[t]) for s, t in match.extra}


def local_rotations(rig: Rig, world: np.ndarray) -> np.ndarray:
    """World rotations (T, J, 4) to rotations local to each parent, continuous in time."""
    parents = rig.skeleton.parents
    local = world.copy()
    has_parent = parents >= 0
    local[:, has_parent] = quat_multiply(quat_conjugate(world[:, parents[has_parent]]), world[:, has_parent])
    return make_continuous(quat_normalize(local), axis=0)


def hip_midpoint(positions: np.ndarray, match: Correspondence, which: int) -> np.ndarray:
    """The midpoint of the two thighs (T, 3), metres, of the source (``which`` 0) or target (1)."""
    left, right = match.roles["left_thigh"][which], match.roles["right_thigh"][which]
    return 0.5 * (positions[:, left] + positions[:, right])


def scale_points(points: np.ndarray, origin: np.ndarray, scale: float) -> np.ndarray:
    """Source points (T, ..., 3) as the target's world sees them: their ground-plane offset
    from ``origin`` (3,) (the source's first hip midpoint, which stays put) and their height
    above the floor (y = 0) times ``scale``, the legs' length ratio, so strides keep the step
    count and the root its height in leg lengths."""
    out = points * scale
    out[..., [0, 2]] += (1.0 - scale) * origin[[0, 2]]
    return out


def place_root(
    rig: Rig, world: np.ndarray, hips: int, hip_offset: np.ndarray, hip_mid: np.ndarray
) -> tuple[np.ndarray, dict[int, np.ndarray]]:
    """The target's root position (T, 3) and moving joint translations that put its thighs'
    midpoint on ``hip_mid`` (T, 3).

    Joints above the hips (Bandai's ``joint_Root``, iClone's ``RL_BoneRoot``) keep their
    rest pose. The translation goes to the hips joint as its local one, seen from that frame,
    unless the hips has no position channels and the file root has (iClone files with an
    ``RL_BoneRoot``): then the root moves, carrying the hips, so a BVH written from the result
    keeps it.
    """
    sk = rig.skeleton
    target = hip_mid - quat_rotate(world[:, hips], np.broadcast_to(hip_offset, hip_mid.shape))
    if hips == 0:
        return target, {}
    n = len(hip_mid)
    rest_pos, rest_world = rig.rest_transforms()
    if sk.has_position_channels(0) and not sk.has_position_channels(hips):
        return target - (rest_pos[hips] - rest_pos[0]), {}
    parent = int(sk.parents[hips])
    local = quat_rotate(quat_conjugate(rest_world[parent]), target - rest_pos[parent])
    return np.broadcast_to(sk.offsets[0], (n, 3)).copy(), {hips: local}


@dataclass(frozen=True, eq=False)
class Transfer:
    """A pose transfer's result and what the clean-up needs of it.

    Attributes
    ----------
    motion : the source's motion on the rig's skeleton, feet not yet cleaned up
    scale : the target's leg length over the source's
    origin : array (3,), metres, the source's first hip midpoint, the fixed point of the scaling
    source_positions : array (T, Js, 3), metres, the source's forward kinematics
    """

    motion: Motion
    scale: float
    origin: np.ndarray
    source_positions: np.ndarray


def transfer(source: Motion, rig: Rig, match: Correspondence) -> Transfer:
    """The source motion on the rig's skeleton, before the clean-up (see `retarget`): world
    rotations through the rest frames, the thighs' midpoint on the source's, scaled."""
    kinematics = forward_kinematics_full(source)
    s_roles = {r: s for r, (s, _) in match.roles.items()}
    t_roles = {r: t for r, (_, t) in match.roles.items()}
    frames = RestFrames.of(Rig.of(source.skeleton), s_roles), RestFrames.of(rig, t_roles)
    world = world_rotations(source, kinematics, rig, match, frames)
    scale = frames[1].leg_length / frames[0].leg_length
    mid = hip_midpoint(kinematics[0], match, 0)
    root_pos, translations = place_root(
        rig, world, t_roles["hips"], frames[1].hip_offset, scale_points(mid, mid[0], scale)
    )
    motion = Motion(
        rig.skeleton, source.fps, root_pos, local_rotations(rig, world), translations, source.name
    )
    return Transfer(motion, scale, mid[0].copy(), kinematics[0])
