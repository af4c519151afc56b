"""Picking up the object at B: where to stand for it, and the reaching hand put on it.

"pick up the object at B" walks to a stance near B and plays the pick-up model there. The
stance comes from the take: at its grasp (the hand lowest) the hand is ``Grasp.reach`` from
where the pelvis stood when the unit began, seen in that heading, so standing at
``B - R(heading) reach`` facing ``heading`` (the way the character walks up to B) brings the
hand over B. What the walk's end and the join leave (a few centimetres, a few degrees) is made
up by inverse kinematics on the arm (``reach_object``), and on the spine when the arm alone is
too short, blended in and out around the grasp so the hand meets B exactly at its keyframe. A
ground point B is grasped at the take's grasp height.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from motionmodel.analysis.semantic_keyframes import body_tracks, find_body, grasps
from motionmodel.core.kinematics import forward_kinematics_full
from motionmodel.core.motion import Motion
from motionmodel.core.ops import pelvis_transforms
from motionmodel.core.rotations import (
    heading_angles,
    quat_conjugate,
    quat_multiply,
    quat_normalize,
    quat_rotate,
    quat_slerp,
    quats_about_y,
)
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.footplant import two_bone_ik
from motionmodel.model.generate import generate

Point = tuple[float, float]
BLEND_SECONDS = 0.8
"""How long the reach is blended in before the grasp and out after it. The take's hand goes
from standing to the grasp in 1.1 s; a correction of 10 cm along a quintic over 0.8 s
accelerates the hand by at most 0.9 m/s2 (the take's joints: p99 9.6 m/s2)."""
ARM_SLACK = 0.95
"""Share of the arm's length the elbow may open to; beyond it the spine bends toward B."""
NEAR_M = 0.15
"""Where the hand would already land this close to B, the character picks up from where it
stands (the reach absorbs it) instead of walking a step or two."""


@dataclass(frozen=True)
class Grasp:
    """The grasp of a pick-up model, measured on its mean motion.

    Attributes
    ----------
    side : the reaching hand, "left" or "right"
    hand, shoulder : the hand joint and the first joint of its arm chain (upper arm)
    frame : the grasp keyframe, frames from the unit's start
    reach : array (3,), metres: the hand at the grasp relative to the pelvis's ground point
        at the unit's first frame, in that frame's heading (x: the character's left, y: height
        above the ground, z: forward)
    """

    side: str
    hand: int
    shoulder: int
    frame: int
    reach: np.ndarray


def grasp_of(model: DeformableModel, side: str | None = None) -> Grasp:
    """The grasp of ``model`` (a pick-up): its mean played at the origin facing +Z.

    Raises
    ------
    ModelError
        when its motion shows no grasp (no hand reaches down)
    """
    motion = generate(model, allow_unnatural=True).motions[0]
    found = grasps(body_tracks(motion))
    wanted = side or model.info.get("side")
    chosen = [g for g in found if wanted in (None, g.side) or g.side == "both"]
    if not chosen:
        raise ModelError(f"the {model.action!r} model shows no {wanted or ''} grasp: no hand reaches down")
    g = min(chosen, key=lambda e: e.value)
    hand_side = g.side if g.side in ("left", "right") else (wanted or "right")
    body = find_body(motion.skeleton)
    hand = body.hands[hand_side]
    shoulder = int(motion.skeleton.parents[motion.skeleton.parents[hand]])
    positions, _ = forward_kinematics_full(motion[: g.frame + 1])
    pelvis, quat = pelvis_transforms(motion[:1])
    yaw = float(heading_angles(quat, model.layout.characters[0].forward_axis)[0])
    offset = positions[g.frame, hand] - pelvis[0] * np.array([1.0, 0.0, 1.0])
    reach = quat_rotate(quats_about_y(np.array(-yaw)), offset)
    return Grasp(hand_side, int(hand), shoulder, int(g.frame), np.asarray(reach, dtype=np.float64))


def object_point(grasp: Grasp, place: Point, height: float | None = None) -> np.ndarray:
    """The world point (3,) the hand goes to for an object at ``place`` (x, z) ``height``
    metres above the ground (None: on it): as high above the object as the take's hand is
    above the floor at its grasp."""
    y = float(grasp.reach[1]) + (0.0 if height is None else float(height))
    return np.array([place[0], y, place[1]])


def stance(grasp: Grasp, place: Point, heading: float) -> Point:
    """Where the pelvis stands (x, z) when a unit facing ``heading`` (radians, 0 faces +Z)
    brings the hand over ``place``."""
    s, c = math.sin(heading), math.cos(heading)
    x, z = float(grasp.reach[0]), float(grasp.reach[2])
    return (place[0] - (c * x + s * z), place[1] - (-s * x + c * z))


def hand_miss(grasp: Grasp, at: Point, heading: float, place: Point) -> float:
    """How far (m, on the ground) the hand would land from ``place`` with the unit played at
    ``at`` facing ``heading``."""
    here = stance(grasp, place, heading)
    return math.hypot(here[0] - at[0], here[1] - at[1])


def reach_angle(grasp: Grasp) -> float:
    """The hand's direction at the grasp from the unit's start, radians from its heading
    (positive to the left): facing B from the stance is facing ``heading + reach_angle``."""
    return math.atan2(float(grasp.reach[0]), float(grasp.reach[2]))


def _quintic(u: np.ndarray) -> np.ndarray:
    """0 -> 1 with zero velocity and acceleration at both ends (no jerk at the blend's edges)."""
    u = np.clip(u, 0.0, 1.0)
    return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)


def reach_weights(n_frames: int, frame: int, fps: float, lo: int, hi: int) -> np.ndarray:
    """Weights (T,) of the reach: 1 at ``frame``, 0 before ``lo`` and after ``hi`` (frames of
    the pick-up), rising and falling over ``BLEND_SECONDS`` along a quintic."""
    t = np.arange(n_frames, dtype=np.float64)
    span = BLEND_SECONDS * fps
    rise = _quintic((t - max(lo, frame - span)) / max(frame - max(lo, frame - span), 1.0))
    fall = _quintic((min(hi, frame + span) - t) / max(min(hi, frame + span) - frame, 1.0))
    w = np.where(t <= frame, rise, fall)
    w[(t < lo) | (t > hi)] = 0.0
    return w


def _world_to_local(parent_world: np.ndarray, turn: np.ndarray, local: np.ndarray) -> np.ndarray:
    """A joint's local rotation after its world orientation is turned by ``turn``: P^-1 r P L."""
    return quat_normalize(
        quat_multiply(quat_conjugate(parent_world), quat_multiply(turn, quat_multiply(parent_world, local)))
    )


def _swing(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The shortest rotation (4,) taking direction ``u`` to ``v``."""
    a, b = u / np.linalg.norm(u), v / np.linalg.norm(v)
    q = np.array([*np.cross(a, b), 1.0 + float(a @ b)])
    return q / np.linalg.norm(q)


def reach_object(motion: Motion, grasp: Grasp, frame: int, lo: int, hi: int, target: np.ndarray) -> Motion:
    """``motion`` with the grasping hand on ``target`` (3,) at ``frame``, blended in and out.

    The hand's path between ``lo`` and ``hi`` (the pick-up's frames) is displaced by the
    weight (``reach_weights``) times its miss at ``frame``, and the arm solved onto it by
    two-bone IK (the hand keeps its world orientation). When the shoulder is farther from
    ``target`` than ``ARM_SLACK`` of the arm, the spine and chest first bend toward it, half
    each, by the same weights.

    Returns
    -------
    Motion, the same frames, arm (and spine) rotations changed
    """
    sk = motion.skeleton
    upper, lower = grasp.shoulder, int(sk.parents[grasp.hand])
    weights = reach_weights(motion.n_frames, frame, motion.fps, lo, hi)
    active = np.nonzero(weights > 0.0)[0]
    positions, orientations = forward_kinematics_full(motion)
    arm = float(np.linalg.norm(sk.offsets[lower]) + np.linalg.norm(sk.offsets[grasp.hand]))
    rotations = motion.rotations.copy()
    shoulder_at = positions[frame, upper]
    short = float(np.linalg.norm(target - shoulder_at)) - ARM_SLACK * arm
    if short > 0.0:
        # Bend from the lowest spine joint above the hips: aim its line to the hand at B.
        chain = []
        j = int(sk.parents[upper])
        while j >= 0 and j != sk.pelvis:
            chain.append(j)
            j = int(sk.parents[j])
        spine = list(reversed(chain))[:2]
        base = positions[frame, spine[0]]
        full = _swing(positions[frame, grasp.hand] - base, target - base)
        half = quat_slerp(np.array([0.0, 0.0, 0.0, 1.0]), full, 1.0 / len(spine))
        for k, j in enumerate(spine):
            if k > 0:
                positions, orientations = forward_kinematics_full(motion.with_arrays(rotations=rotations))
            turn = quat_slerp(np.broadcast_to([0.0, 0.0, 0.0, 1.0], (len(active), 4)), half, weights[active])
            parent = orientations[active, int(sk.parents[j])]
            rotations[active, j] = _world_to_local(parent, turn, rotations[active, j])
        positions, orientations = forward_kinematics_full(motion.with_arrays(rotations=rotations))
    miss = target - positions[frame, grasp.hand]
    targets = positions[active, grasp.hand] + weights[active, None] * miss
    solved = two_bone_ik(
        motion.with_arrays(rotations=rotations),
        np.array([upper, lower, grasp.hand]),
        targets,
        active,
        positions,
        orientations,
    )
    return motion.with_arrays(rotations=solved)


HEIGHT_STEP_M = 0.05
"""Heights are probed this far apart (``reachable_heights``)."""


def reachable_heights(
    motion: Motion, grasp: Grasp, frame: int, begin: int, place: Point, tolerance: float
) -> tuple[float, float]:
    """(lowest, highest) metres above the ground at which an object at ``place`` (x, z) is
    reached within ``tolerance`` by ``reach_object`` on ``motion`` (its pick-up from frame
    ``begin``, grasp at ``frame``; ``object_point``), probed every ``HEIGHT_STEP_M`` from the
    ground up to where the hand would be above the reaching shoulder at the grasp: the take
    crouches to the floor, and a hand put above its crouching shoulder reaches up out of a
    squat (seen in the preview of an object at 1.0 m), as no one picking a thing off a table
    does. The first run of reachable heights from the ground; (1, 0) when none is."""
    positions, _ = forward_kinematics_full(motion[frame : frame + 1])
    top = float(positions[0, grasp.shoulder, 1]) - float(grasp.reach[1])
    heights = np.arange(0.0, top + 1e-9, HEIGHT_STEP_M)
    ok = []
    for y in heights:
        target = object_point(grasp, place, float(y))
        out = reach_object(motion, grasp, frame, begin, motion.n_frames - 1, target)
        ok.append(float(np.linalg.norm(hand_at(out, grasp, frame) - target)) <= tolerance)
    reached = np.flatnonzero(ok)
    if not reached.size:
        return 1.0, 0.0
    # The run of reachable heights from the lowest (the ground, where the take grasps).
    runs = np.split(reached, np.flatnonzero(np.diff(reached) > 1) + 1)
    return float(heights[runs[0][0]]), float(heights[runs[0][-1]])


def hand_at(motion: Motion, grasp: Grasp, frame: int) -> np.ndarray:
    """The grasping hand's world position (3,) at ``frame``, metres."""
    positions, _ = forward_kinematics_full(motion[frame : frame + 1])
    return positions[0, grasp.hand]
