"""Playing a model: ``M(alpha, beta)`` as frames at the model's rate, one piece or a chain.

A piece is one unit instance (its alpha, beta), optionally only one of a cycle's two steps,
optionally bent by an extra heading change spread over it (the trajectory knob of METHOD.md
section 9). Pieces chain end to start: each is placed so its first frame's root position and
heading equal the previous piece's last, and the join is inertialised (Bollo 2016, as game
engines blend animations): the difference in pose and in velocity (per output frame, so the
warps' slopes count) between the previous piece's end and this piece's start decays to zero
over ``BLEND_SECONDS`` along a cubic that leaves the join with the previous piece's position
and velocity. Root, joints and other characters all continue smoothly, and the piece's end is
untouched. The output frame at time tau reads the shape at ``W^-1(tau)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError
from motionmodel.model.alignment import sample_rows
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.footplant import pin_feet
from motionmodel.model.small_arrays import clamp

Span = Literal["cycle", "first", "second", "settle_first", "settle_second"]
SETTLE_SECONDS = 0.2
"""The least stance a chain ends with after its last landing (see ``settle_range``)."""
BLEND_SECONDS = 0.3
"""How long a join's difference in pose and velocity takes to decay (at most half a piece)."""


@dataclass(frozen=True)
class Piece:
    """One unit instance in a chain.

    Attributes
    ----------
    alpha, beta : the instance's parameters
    span : "cycle" (the whole unit), "first" (first keyframe to the split frame: for a walk,
        left landing to right landing, the right step), "second" (split to end, the left step),
        or "settle_first" / "settle_second": the stance that opens "first" / "second", played
        after a chain's last landing so the landed foot is seen planted (``settle_range``)
    turn : extra heading change over the piece, radians (positive turns left, towards +X from +Z)
    """

    alpha: np.ndarray
    beta: np.ndarray
    span: Span = "cycle"
    turn: float = 0.0


@dataclass(frozen=True, eq=False)
class Played:
    """A synthesised chain before it becomes motions.

    Attributes
    ----------
    poses : array (F, width), world-frame pose vectors at the output frames
    ref_frames : array (F,), fractional reference frame of each output frame
    piece_of : array (F,), int, the piece each output frame belongs to
    """

    poses: np.ndarray
    ref_frames: np.ndarray
    piece_of: np.ndarray


def span_range(model: DeformableModel, span: Span) -> tuple[int, int]:
    """The reference frames (first, last) a span plays."""
    if span == "cycle":
        return 0, model.n_ref - 1
    if model.split_frame is None:
        raise ModelError(f"this {model.action} model has no split keyframe, so it cannot play half a unit")
    if span == "first":
        return 0, model.split_frame
    if span == "second":
        return model.split_frame, model.n_ref - 1
    if span in ("settle_first", "settle_second"):
        return settle_range(model, span)
    raise ModelError(
        f"span must be 'cycle', 'first', 'second', 'settle_first' or 'settle_second', got {span!r}"
    )


def settle_range(model: DeformableModel, span: Span) -> tuple[int, int]:
    """The reference frames of the stance after a landing: ``SETTLE_SECONDS`` from the start
    of "first" (a left landing) or "second" (a right one), within that half.

    A chain that ends on the frame its last foot lands ends before any contact detector can
    see that foot down (the project's needs 0.05 s), so "four steps" would count three.
    """
    if span == "settle_first":
        lo, hi = 0, int(model.split_frame or model.n_ref - 1)
    else:
        lo, hi = int(model.split_frame or 0), model.n_ref - 1
    return lo, min(lo + max(2, round(SETTLE_SECONDS * model.fps)), hi)


def cycle_share(model: DeformableModel, span: Span) -> float:
    """The share of a cycle a span plays (a cycle is two steps); 0 for a settle span, which
    only shows the last landing planted and counts as no step."""
    if span.startswith("settle"):
        return 0.0
    lo, hi = span_range(model, span)
    return (hi - lo) / max(model.n_ref - 1, 1)


def settle_after(span: Span) -> Span:
    """The settle span that follows a chain ending with ``span``."""
    return "settle_second" if span == "first" else "settle_first"


def rotate_ground(yaw: float | np.ndarray, x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(x, z) turned by ``yaw`` about +Y (the same sense as ``quats_about_y``)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return c * x + s * z, -s * x + c * z


def bend_path(poses: np.ndarray, offsets: np.ndarray, turn: float) -> np.ndarray:
    """Spread an extra heading change ``turn`` over the frames: the heading gains a ramp and the
    ground-plane path is re-integrated with each step turned by the ramp (every character
    turns about character 1's path)."""
    if turn == 0.0:
        return poses
    out = poses.copy()
    n = len(poses)
    ramp = turn * np.arange(n) / max(n - 1, 1)
    x0, z0 = poses[:, 0], poses[:, 1]
    dx, dz = np.diff(x0), np.diff(z0)
    mid = 0.5 * (ramp[1:] + ramp[:-1])
    bx, bz = rotate_ground(mid, dx, dz)
    new_x = np.concatenate(([x0[0]], x0[0] + np.cumsum(bx)))
    new_z = np.concatenate(([z0[0]], z0[0] + np.cumsum(bz)))
    for start in offsets[:-1]:
        # Others keep their offset from character 1, turned with it.
        rx, rz = poses[:, start] - x0, poses[:, start + 1] - z0
        tx, tz = rotate_ground(ramp, rx, rz)
        out[:, start], out[:, start + 1] = new_x + tx, new_z + tz
        out[:, start + 3] = poses[:, start + 3] + ramp
    return out


def inertialisation(
    previous: tuple[np.ndarray, np.ndarray], following: tuple[np.ndarray, np.ndarray], frames: float
) -> np.ndarray:
    """Offsets (L, D) that carry ``following`` on from the end of ``previous`` smoothly.

    Each is (poses (L, D), times (L,) in output frames). With x0 the difference of the end pose
    and the start pose and v0 that of their velocities (one-sided differences per output
    frame), the offset at time s after the join is ``(x0 + (v0 + 3 x0 / T) s) (1 - s / T)^3``:
    x0 and v0 at the join, zero with zero velocity and acceleration from T on. T is ``frames``,
    at most half the following piece.
    """
    prev_poses, prev_t = previous
    poses, t = following
    x0 = prev_poses[-1] - poses[0]
    v0 = (prev_poses[-1] - prev_poses[-2]) / max(prev_t[-1] - prev_t[-2], 1e-9) - (poses[1] - poses[0]) / max(
        t[1] - t[0], 1e-9
    )
    span = min(float(frames), 0.5 * float(t[-1] - t[0]))
    s = t - t[0]
    fade = clamp(1.0 - s / max(span, 1e-9), 0.0, 1.0) ** 3
    return (x0[None] + (v0 + 3.0 * x0 / max(span, 1e-9))[None] * s[:, None]) * fade[:, None]


def play(
    model: DeformableModel,
    pieces: Sequence[Piece],
    *,
    start: tuple[float, float] = (0.0, 0.0),
    heading: float = 0.0,
    whole_frames: bool = True,
) -> Played:
    """World-frame pose vectors of a chain of pieces at the model's frame rate.

    Parameters
    ----------
    start : (x, z) metres where character 1's root stands at the first frame
    heading : radians, the first piece's mean heading (0 faces +Z)
    whole_frames : stretch time by under half a frame so the last frame is the chain's end
        pose; without, frames stop at the last whole frame time (used for measuring)
    """
    if not pieces:
        raise ModelError("nothing to play: no pieces")
    offsets = model.layout.offsets
    tracks, times, refs, owner = [], [], [], []
    pos = np.asarray(start, dtype=np.float64)
    yaw = float(heading)
    clock = 0.0
    previous: tuple[np.ndarray, np.ndarray] | None = None
    previous_yaw_end = yaw
    for k, piece in enumerate(pieces):
        lo, hi = span_range(model, piece.span)
        poses = model.shape(piece.alpha)[lo : hi + 1]
        warp = model.warp(piece.beta)[lo : hi + 1]
        poses = bend_path(poses, offsets, piece.turn)
        # Re-base so the piece starts at character 1's first-frame ground position.
        base_x, base_z = poses[0, 0].copy(), poses[0, 1].copy()
        if k > 0:
            # Continue the previous piece's heading: its last heading becomes this one's first.
            yaw = previous_yaw_end - poses[0, 3]
        world = poses.copy()
        for s in offsets[:-1]:
            wx, wz = rotate_ground(yaw, poses[:, s] - base_x, poses[:, s + 1] - base_z)
            world[:, s], world[:, s + 1] = wx + pos[0], wz + pos[1]
            world[:, s + 3] = poses[:, s + 3] + yaw
        t = clock + warp - warp[0]
        if previous is not None:
            world = world + inertialisation(previous, (world, t), BLEND_SECONDS * model.fps)
        keep = slice(1, None) if k > 0 else slice(None)
        tracks.append(world[keep])
        times.append(t[keep])
        refs.append(np.arange(lo, hi + 1, dtype=np.float64)[keep])
        owner.append(np.full(len(t[keep]), k))
        clock = float(t[-1])
        pos = world[-1, :2].copy()
        previous_yaw_end = float(world[-1, 3])
        previous = (world, t)
    track, time_axis = np.concatenate(tracks), np.concatenate(times)
    ref_axis, owners = np.concatenate(refs), np.concatenate(owner)
    # Stretch time by under half a frame so the chain lasts a whole number of frames and its
    # last frame is its end pose (where a constraint put the root).
    if whole_frames:
        n_frames = max(round(clock), 1)
        time_axis = time_axis * (n_frames / clock) if clock > 0 else time_axis
    else:
        n_frames = int(np.floor(clock + 1e-9))
    out_t = np.arange(n_frames + 1, dtype=np.float64)
    # Fractional index into the concatenated samples of each output time: the inverse warp.
    u = np.interp(out_t, time_axis, np.arange(len(time_axis), dtype=np.float64))
    nearest = clamp(np.round(u).astype(np.int64), 0, len(owners) - 1)
    return Played(sample_rows(track, u), np.interp(u, np.arange(len(ref_axis)), ref_axis), owners[nearest])


def motions_from_played(model: DeformableModel, played: Played, *, clean_feet: bool = True) -> list[Motion]:
    """The K characters' motions of a played chain, feet pinned where the unit plants them."""
    motions = model.layout.decode(played.poses, np.zeros(2), 0.0, model.fps)
    if not clean_feet or model.feet is None:
        return motions
    plan, rigs = model.feet, model.leg_rigs or ()
    ref = clamp(np.round(played.ref_frames).astype(np.int64), 0, model.n_ref - 1)
    return [
        pin_feet(m, plan.legs, plan.toes, plan.stance_columns(k)[ref], rig=rig)
        for k, (m, rig) in enumerate(zip(motions, rigs, strict=True))
    ]


def synthesize_chain(
    model: DeformableModel,
    pieces: Sequence[Piece],
    *,
    start: tuple[float, float] = (0.0, 0.0),
    heading: float = 0.0,
    clean_feet: bool = True,
    name: str = "",
) -> list[Motion]:
    """The K characters' motions of a chain of pieces (see ``play``)."""
    played = play(model, pieces, start=start, heading=heading)
    motions = motions_from_played(model, played, clean_feet=clean_feet)
    label = name or f"{model.action}_synth"
    return [m.with_arrays(name=label if k == 0 else f"{label}_{k + 1}") for k, m in enumerate(motions)]
