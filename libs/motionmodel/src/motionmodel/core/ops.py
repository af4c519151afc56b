"""Operations on whole motions: resample, slice, concatenate, mirror, heading and root path.

Everything measures from the skeleton's pelvis (its moving root), never from the file root: in
the Bandai files the file root stays at the origin and ``Hips`` carries the body.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Literal

import numpy as np

from motionmodel.core.framerate import same_rate
from motionmodel.core.kinematics import forward_kinematics_full
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import (
    heading_angles,
    make_continuous,
    quat_conjugate,
    quat_multiply,
    quat_rotate,
    quat_slerp,
    quats_about_y,
)
from motionmodel.core.skeleton import EndSite, Skeleton
from motionmodel.errors import MotionShapeError

Side = Literal["left", "right"]

# -- joint names: which side a joint is on, and its mirror partner -----------------------------
#
# One rule per naming family, each a (left pattern, right pattern) pair that differ only in
# the side token. A name's partner is the name with the token swapped; a pair only counts when
# the partner exists in the skeleton, which keeps names such as ASF "lowerback" (a leading "l")
# or iClone "RL_BoneRoot" (a leading "R" before a capital) from being taken for sided joints.
_DELIM = r"[_.:\s-]"
_SIDE_RULES: tuple[tuple[str, str, str, str], ...] = (
    # CMU cgspeed "LeftUpLeg", Mixamo "mixamorig:LeftFoot", Neuron "LeftHandIndex1"
    (r"Left", r"Right", "Left", "Right"),
    (r"left", r"right", "left", "right"),
    (r"LEFT", r"RIGHT", "LEFT", "RIGHT"),
    # a delimited token: iClone "CC_Base_L_Thigh", Bandai "UpperLeg_L", Blender "hand.L"
    (rf"(?:(?<={_DELIM})|^)L(?={_DELIM}|$)", rf"(?:(?<={_DELIM})|^)R(?={_DELIM}|$)", "L", "R"),
    (rf"(?:(?<={_DELIM})|^)l(?={_DELIM}|$)", rf"(?:(?<={_DELIM})|^)r(?={_DELIM}|$)", "l", "r"),
    # a capital prefix: CMU "LHipJoint", "LThumb"
    (r"^L(?=[A-Z])", r"^R(?=[A-Z])", "L", "R"),
    # a lower-case prefix: ASF "lfemur", "lhipjoint"
    (r"^l(?=[a-z])", r"^r(?=[a-z])", "l", "r"),
)
_COMPILED = tuple((re.compile(lp), re.compile(rp), lt, rt) for lp, rp, lt, rt in _SIDE_RULES)


def _side_candidates(name: str) -> list[tuple[Side, str]]:
    """Every (side, partner name) a naming rule suggests for ``name``."""
    out: list[tuple[Side, str]] = []
    for left, right, left_token, right_token in _COMPILED:
        if left.search(name):
            out.append(("left", left.sub(right_token, name, count=1)))
        if right.search(name):
            out.append(("right", right.sub(left_token, name, count=1)))
    return out


def joint_side(skeleton: Skeleton, joint: int) -> Side | None:
    """Which side of the body joint ``joint`` is on, judged by its name and its partner's.

    Returns None for joints on the midline (or whose would-be partner is not in the skeleton).
    """
    name = skeleton.names[joint]
    for side, partner in _side_candidates(name):
        if partner != name and skeleton.find(partner) is not None:
            return side
    return None


def mirror_partners(skeleton: Skeleton) -> np.ndarray:
    """Index of each joint's left/right partner (itself for midline joints), shape (J,), int."""
    partners = np.arange(skeleton.n_joints)
    for j, name in enumerate(skeleton.names):
        for _, partner in _side_candidates(name):
            k = skeleton.find(partner)
            if k is not None and k != j:
                partners[j] = k
                break
    # A pairing must be mutual, or swapping data would lose a joint.
    bad = partners[partners] != np.arange(skeleton.n_joints)
    partners[bad] = np.flatnonzero(bad)
    return partners


# -- the pelvis ---------------------------------------------------------------------------------


def _chain_to(skeleton: Skeleton, joint: int) -> list[int]:
    chain = [joint]
    while skeleton.parents[chain[-1]] >= 0:
        chain.append(int(skeleton.parents[chain[-1]]))
    return chain[::-1]


def _parent_chain_transform(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """World position (T, 3) and orientation (T, 4) of the pelvis's parent frame (the world
    frame itself when the pelvis is the file root)."""
    n = motion.n_frames
    pos, quat = np.zeros((n, 3)), np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
    for j in _chain_to(motion.skeleton, motion.skeleton.pelvis)[:-1]:
        local = motion.root_pos if j == 0 else motion.joint_translations.get(j, motion.skeleton.offsets[j])
        pos = pos + quat_rotate(quat, np.broadcast_to(local, (n, 3)))
        quat = quat_multiply(quat, motion.rotations[:, j])
    return pos, quat


def pelvis_transforms(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """World position (T, 3), metres, and orientation (T, 4) of the pelvis.

    Only the chain from the file root to the pelvis is composed, so this is much cheaper
    than full forward kinematics.
    """
    pos, quat = _parent_chain_transform(motion)
    p = motion.skeleton.pelvis
    return pos + quat_rotate(quat, motion.pelvis_local_translation()), quat_multiply(
        quat, motion.rotations[:, p]
    )


def planar_root_path(motion: Motion) -> np.ndarray:
    """The pelvis's ground-plane path: world (x, z) per frame, shape (T, 2), metres."""
    return pelvis_transforms(motion)[0][:, [0, 2]]


def hip_joints(skeleton: Skeleton, positions: np.ndarray | None = None) -> tuple[int, int] | None:
    """The (left, right) hip joints, or None: the shallowest mirrored pair of joints below the
    pelvis that sit apart and not above the pelvis (so the clavicles never qualify).

    Parameters
    ----------
    positions : array, shape (T, J, 3), optional: world positions of a clip; "apart" and
        "lower" are then judged on its frames. Without it, on the rest pose, which is not
        upright in every family (the Bandai bones lie along x at rest).
    """
    partners = mirror_partners(skeleton)
    pos = skeleton.rest_positions()[None] if positions is None else positions
    size = float(np.ptp(pos[0], axis=0).max()) if skeleton.n_joints > 1 else 0.0
    pelvis = skeleton.pelvis
    # Judged frame by frame, then the median: distances and heights do not care where the
    # character walks or faces.
    height = np.median(pos[:, :, 1] - pos[:, pelvis : pelvis + 1, 1], axis=0)
    below_pelvis = np.zeros(skeleton.n_joints, dtype=bool)
    below_pelvis[pelvis] = True
    for j in range(pelvis + 1, skeleton.n_joints):
        below_pelvis[j] = below_pelvis[skeleton.parents[j]]
    for j in np.argsort(skeleton.depths(), kind="stable"):
        k = int(partners[j])
        if k == j or not below_pelvis[j] or joint_side(skeleton, int(j)) != "left":
            continue
        apart = np.median(np.linalg.norm(pos[:, j] - pos[:, k], axis=-1)) > 0.01 * max(size, 1e-9)
        # Some rigs put the thighs level with the pelvis; the clavicles sit far above it.
        if apart and max(height[j], height[k]) < 0.05 * size:
            return int(j), k
    return None


def pelvis_forward_axis(
    motion: Motion, *, positions: np.ndarray | None = None, orientations: np.ndarray | None = None
) -> np.ndarray:
    """The character's forward direction in the pelvis's own frame, shape (3,), unit.

    Skeletons disagree on which local axis faces forward, so it is measured: per frame the
    hip line (left hip minus right hip) crossed with world up points forward (Y up, right
    handed); expressed in the pelvis frame and averaged over the clip it is one fixed axis.
    Without a mirrored hip pair the pelvis's local +Z is used.

    Parameters
    ----------
    positions, orientations : arrays (T, J, 3) and (T, J, 4), optional: the clip's forward
        kinematics (`forward_kinematics_full`), if the caller already has it
    """
    if positions is None or orientations is None:
        positions, orientations = forward_kinematics_full(motion)
    hips = hip_joints(motion.skeleton, positions)
    if hips is None:
        return np.array([0.0, 0.0, 1.0])
    across = positions[:, hips[0]] - positions[:, hips[1]]
    forward = np.cross(across, np.array([0.0, 1.0, 0.0]))
    local = quat_rotate(quat_conjugate(orientations[:, motion.skeleton.pelvis]), forward)
    mean = local.sum(axis=0)
    norm = np.linalg.norm(mean)
    if norm < 1e-12:
        return np.array([0.0, 0.0, 1.0])
    return mean / norm


def headings(motion: Motion, *, forward_axis: np.ndarray | None = None) -> np.ndarray:
    """Yaw of the pelvis per frame, radians in (-pi, pi]; 0 faces +Z, pi/2 faces +X.

    Parameters
    ----------
    forward_axis : array, shape (3,), optional
        The forward direction in the pelvis frame; measured by `pelvis_forward_axis` if omitted.

    Returns
    -------
    array, shape (T,), radians
    """
    axis = pelvis_forward_axis(motion) if forward_axis is None else np.asarray(forward_axis, float)
    return heading_angles(pelvis_transforms(motion)[1], axis)


# -- time -------------------------------------------------------------------------------------


def slice_frames(motion: Motion, start: int, stop: int | None = None) -> Motion:
    """Frames ``start`` to ``stop`` (exclusive, Python slice rules) as a new motion."""
    n = motion.n_frames
    stop = n if stop is None else stop
    lo, hi, _ = slice(start, stop).indices(n)
    if hi <= lo:
        raise MotionShapeError(f"slice [{start}:{stop}] of a {n}-frame motion is empty")
    return motion[lo:hi]


def _interpolate(motion: Motion, u: np.ndarray) -> Motion:
    """The motion sampled at fractional frame positions ``u`` (shape (N,), in [0, T-1])."""
    last = motion.n_frames - 1
    i0 = np.clip(np.floor(u).astype(np.int64), 0, max(last - 1, 0))
    i1 = np.minimum(i0 + 1, last)
    frac = np.clip(u - i0, 0.0, 1.0)

    def lerp(a: np.ndarray) -> np.ndarray:
        w = frac.reshape(-1, *([1] * (a.ndim - 1)))
        return (1.0 - w) * a[i0] + w * a[i1]

    rotations = quat_slerp(motion.rotations[i0], motion.rotations[i1], frac[:, None])
    # Exact source frames stay bit-identical, so resampling to a multiple and back is lossless.
    exact = frac == 0.0
    rotations[exact] = motion.rotations[i0[exact]]
    return Motion(
        motion.skeleton,
        motion.fps,
        lerp(motion.root_pos),
        make_continuous(rotations, axis=0),
        {j: lerp(v) for j, v in motion.joint_translations.items()},
        motion.name,
    )


def sampled_at(motion: Motion, frames: np.ndarray) -> Motion:
    """The motion at fractional source frame positions ``frames`` (N,), each in [0, T-1]
    (rotations slerped, translations linear), at the same frame rate: a time warp."""
    frames = np.asarray(frames, dtype=np.float64)
    if frames.ndim != 1 or not np.all(np.isfinite(frames)) or frames.min(initial=0.0) < 0.0:
        raise MotionShapeError(f"frames must be finite positions >= 0, shape (N,), got shape {frames.shape}")
    if frames.size and frames.max() > motion.n_frames - 1:
        raise MotionShapeError(f"frame {frames.max():g} is past the last ({motion.n_frames - 1})")
    return _interpolate(motion, frames)


def resample(motion: Motion, fps: float) -> Motion:
    """The motion at another frame rate: rotations slerped, translations linear.

    The first frame is kept; the new frames sit at multiples of ``1 / fps`` seconds up to the
    last source frame's time, so the duration can shrink by less than one new frame.

    Parameters
    ----------
    fps : new frames per second, > 0

    Returns
    -------
    Motion with ``floor(duration * fps) + 1`` frames
    """
    if not (np.isfinite(fps) and fps > 0):
        raise MotionShapeError(f"fps must be a positive number, got {fps}")
    n_new = int(np.floor(motion.duration * fps + 1e-9)) + 1
    # Frame positions in source frames; rounding keeps exact multiples exact (30 -> 120 -> 30).
    u = np.arange(n_new) * (motion.fps / fps)
    u = np.where(np.abs(u - np.round(u)) < 1e-9, np.round(u), u)
    return _interpolate(motion, u).with_arrays(fps=float(fps))


# -- placing and joining motions ------------------------------------------------------------------


def transform_motion(
    motion: Motion, yaw: float | np.ndarray, pivot: np.ndarray, target: np.ndarray
) -> Motion:
    """The whole motion turned by ``yaw`` (radians about +Y; one, or one per frame (T,))
    around the world point ``pivot`` (3,), then moved so the pivot lands on ``target`` (3,):
    x -> R (x - pivot) + target.

    The change goes into the pelvis (the moving root), not the file root: a Bandai clip keeps
    its ``joint_Root`` at the origin, so two clips stay blendable joint by joint.
    """
    q = quats_about_y(np.array(yaw))
    pivot, target = np.asarray(pivot, float), np.asarray(target, float)
    rotations = motion.rotations.copy()
    p = motion.skeleton.pelvis
    if p == 0:
        rotations[:, 0] = quat_multiply(q, rotations[:, 0])
        root_pos = quat_rotate(q, motion.root_pos - pivot) + target
        return motion.with_arrays(root_pos=root_pos, rotations=make_continuous(rotations, axis=0))
    # Pelvis world transform W = C L (C: its parent frame); the new local L' = C^-1 G C L.
    c_pos, c_quat = _parent_chain_transform(motion)
    world_pos, world_quat = pelvis_transforms(motion)
    c_inv = quat_conjugate(c_quat)
    new_pos = quat_rotate(q, world_pos - pivot) + target
    translations = dict(motion.joint_translations)
    translations[p] = quat_rotate(c_inv, new_pos - c_pos)
    rotations[:, p] = quat_multiply(c_inv, quat_multiply(np.broadcast_to(q, world_quat.shape), world_quat))
    return motion.with_arrays(joint_translations=translations, rotations=make_continuous(rotations, axis=0))


def _check_joinable(a: Motion, b: Motion) -> None:
    if not a.skeleton.same_topology(b.skeleton):
        raise MotionShapeError(
            f"cannot join {a.name or 'motion a'!r} and {b.name or 'motion b'!r}: different skeletons "
            f"({a.n_joints} and {b.n_joints} joints)"
        )
    if not same_rate(a.fps, b.fps):
        raise MotionShapeError(f"cannot join motions at {a.fps:g} and {b.fps:g} fps; resample first")
    if set(a.joint_translations) != set(b.joint_translations):
        raise MotionShapeError("cannot join motions whose moving joints differ")


def align_to(b: Motion, a: Motion, frame: int) -> Motion:
    """``b`` moved and yaw-rotated so its first frame's pelvis stands on ``a``'s pelvis at
    ``frame`` (ground plane only; heights are kept) facing the same way."""
    pos_a, quat_a = pelvis_transforms(a[frame : frame + 1])
    pos_b, quat_b = pelvis_transforms(b[0:1])
    # One forward axis for both (they share a skeleton; per-clip estimates differ by noise),
    # so two pieces of one clip join without any turn.
    forward = pelvis_forward_axis(a)
    yaw = float(heading_angles(quat_a, forward)[0] - heading_angles(quat_b, forward)[0])
    pivot = pos_b[0] * np.array([1.0, 0.0, 1.0])
    target = pos_a[0] * np.array([1.0, 0.0, 1.0])
    return transform_motion(b, yaw, pivot, target)


def concatenate(a: Motion, b: Motion, *, blend_frames: int = 0, align: bool = True) -> Motion:
    """``a`` followed by ``b``, with ``b`` placed where and facing how ``a`` ends (with
    ``align``; without, ``b`` is taken where it is).

    With ``blend_frames = N > 0`` the last N frames of ``a`` and the first N of ``b`` overlap:
    ``b`` is aligned to ``a``'s frame ``T_a - N`` and the overlap cross-fades (smoothstep
    weights, rotations slerped, translations linear). The result has ``T_a + T_b - N``
    frames. With N = 0, ``b``'s first frame stands on ``a``'s last frame's spot and the result
    has ``T_a + T_b`` frames.

    Both motions need the same skeleton topology and fps.
    """
    _check_joinable(a, b)
    n = int(blend_frames)
    if n < 0 or n > min(a.n_frames, b.n_frames):
        raise MotionShapeError(
            f"blend_frames must be in [0, {min(a.n_frames, b.n_frames)}] for these motions, got {n}"
        )
    if align:
        b = align_to(b, a, a.n_frames - max(n, 1))
    if n == 0:
        return stack_frames([a, b])
    s = (np.arange(1, n + 1) / (n + 1))[:, None]
    w = s * s * (3.0 - 2.0 * s)
    x, y = a[a.n_frames - n :], b[:n]
    overlap = Motion(
        a.skeleton,
        a.fps,
        (1 - w) * x.root_pos + w * y.root_pos,
        quat_slerp(x.rotations, y.rotations, w),
        {j: (1 - w) * x.joint_translations[j] + w * v for j, v in y.joint_translations.items()},
    )
    parts = [a[: a.n_frames - n], overlap, b[n:]]
    return stack_frames([p for p in parts if p.n_frames > 0])


# -- mirror -------------------------------------------------------------------------------------

_REFLECT_X = np.array([-1.0, 1.0, 1.0])


def _mirror_quats(q: np.ndarray) -> np.ndarray:
    """Conjugate rotations by the reflection x -> -x: M R M with M = diag(-1, 1, 1)."""
    return q * np.array([1.0, -1.0, -1.0, 1.0])


def _mirror_end_sites(skeleton: Skeleton, partners: np.ndarray) -> tuple[EndSite, ...]:
    by_parent: dict[int, list[EndSite]] = {}
    for site in skeleton.end_sites:
        by_parent.setdefault(site.parent, []).append(site)
    out = []
    for site in skeleton.end_sites:
        twins = by_parent.get(int(partners[site.parent]), [])
        rank = by_parent[site.parent].index(site)
        source = twins[rank] if rank < len(twins) else site
        out.append(EndSite(site.parent, np.asarray(source.offset) * _REFLECT_X))
    return tuple(out)


def mirror(motion: Motion) -> Motion:
    """The motion reflected in the world plane x = 0, left and right joints swapped by name.

    A left turn becomes a right turn and heading h becomes -h. Joint j of the result carries
    the reflected data of its partner, and the skeleton's offsets are reflected and swapped
    the same way, so forward kinematics of the result is exactly the reflected forward
    kinematics with left and right exchanged, and mirroring twice gives the motion back.
    """
    skeleton = motion.skeleton
    partners = mirror_partners(skeleton)
    parents = skeleton.parents
    # Swapping data between partners needs the partners' parents to be partners too.
    if np.any(parents[partners][1:] != partners[parents[1:]]):
        raise MotionShapeError(
            "cannot mirror: the left and right joints of this skeleton do not form mirrored chains"
        )
    mirrored_skeleton = skeleton.with_changes(
        offsets=skeleton.offsets[partners] * _REFLECT_X,
        end_sites=_mirror_end_sites(skeleton, partners),
    )
    rotations = _mirror_quats(motion.rotations[:, partners])
    inverse = {int(partners[j]): j for j in motion.joint_translations}
    translations = {k: motion.joint_translations[j] * _REFLECT_X for k, j in inverse.items()}
    return Motion(
        mirrored_skeleton,
        motion.fps,
        motion.root_pos * _REFLECT_X,
        rotations,
        translations,
        motion.name,
    )


def stack_frames(motions: Sequence[Motion]) -> Motion:
    """Motions of one skeleton and fps joined end to end as they are (no alignment or blend)."""
    first = motions[0]
    for m in motions[1:]:
        _check_joinable(first, m)
    names = dict.fromkeys(m.name for m in motions if m.name)
    return Motion(
        first.skeleton,
        first.fps,
        np.concatenate([m.root_pos for m in motions]),
        make_continuous(np.concatenate([m.rotations for m in motions]), axis=0),
        {j: np.concatenate([m.joint_translations[j] for m in motions]) for j in first.joint_translations},
        "+".join(names),
    )
