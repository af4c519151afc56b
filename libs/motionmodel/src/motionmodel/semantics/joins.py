"""Joining motions: where one ends, a piece placed there, and the inertialised join between.

``join`` is how every two pieces of a character's motion meet (the planner's segments, a
start and its gait, a gait and the standing idle that closes it): the pose and velocity
difference at the join decays over ``synthesis.BLEND_SECONDS`` (longer where the pelvis
changes speed, ``blend_frames``), then the feet are pinned again where the unblended pieces
have them planted, held on the toe where the body turns over them.
"""

from __future__ import annotations

import math

import numpy as np

from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import heading_angles
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.footplant import pinned_where_planted
from motionmodel.model.generate import generate
from motionmodel.model.synthesis import BLEND_SECONDS, inertialisation, span_range

Point = tuple[float, float]
JOIN_WINDOW_SECONDS = 1.0
"""How much motion either side of a join its own quality report measures."""
JOIN_LOOKBACK_SECONDS = 2.0
"""How much of the previous motion a join looks at for its own largest acceleration."""


def end_state(motion: Motion, model: DeformableModel) -> tuple[Point, float]:
    """Pelvis ground position (x, z) and heading (radians) at the last frame."""
    pos, quat = ops.pelvis_transforms(motion[motion.n_frames - 1 :])
    yaw = heading_angles(quat, model.layout.characters[0].forward_axis)
    return (float(pos[0, 0]), float(pos[0, 2])), float(yaw[0])


def first_frame_sway(model: DeformableModel, lead: str) -> float:
    """The mean shape's heading at the first frame of a chain led by ``lead``, relative to the
    piece's mean heading: ``generate`` takes the mean heading, a join needs the first frame's."""
    lo = 0 if model.split_frame is None else span_range(model, "cycle" if lead == "right" else "second")[0]
    return float(model.shape(np.zeros(model.m))[lo, 3])


def blend_frames(tail: np.ndarray, head: np.ndarray, base: float) -> float:
    """How long a join's blend lasts, in frames: ``BLEND_SECONDS``, or longer when the pelvis
    changes ground speed across it (a walk ending at 1 m/s, a run starting at 2.4).

    The offset's velocity term ``v0 s (1 - s/T)^3`` accelerates the pelvis by ``6 v0 / T`` at the
    join; T is chosen so that stays within the largest ground-plane acceleration of the two
    motions' own frames (``tail``: the end of the previous, ``head``: the following), so the
    join is never where the pelvis jerks most. ``inertialisation`` caps T at half the following.
    """
    dv = float(np.linalg.norm((tail[-1, :2] - tail[-2, :2]) - (head[1, :2] - head[0, :2])))
    own = max(
        float(np.linalg.norm(np.diff(tail[:, :2], 2, axis=0), axis=1).max(initial=0.0)),
        float(np.linalg.norm(np.diff(head[:, :2], 2, axis=0), axis=1).max(initial=0.0)),
    )
    return max(base, 6.0 * dv / own) if own > 0 else base


def join(previous: Motion, following: Motion, model: DeformableModel) -> Motion:
    """``previous`` then ``following`` (which starts where ``previous`` ends), inertialised.

    The following motion's first frame is dropped: after the offset it repeats the previous
    motion's last pose. The offsets are ``synthesis.inertialisation``'s on the world-frame pose
    vectors of ``model`` (the following segment's), so position and velocity continue.
    """
    if previous.n_frames < 2 or following.n_frames < 3:
        raise ModelError("a join needs at least two frames before it and three after")
    layout = model.layout.characters[0]
    window = min(previous.n_frames, round(JOIN_LOOKBACK_SECONDS * model.fps))
    tail = layout.encode(previous[previous.n_frames - window :], np.zeros(2), 0.0)
    head = layout.encode(following, np.zeros(2), 0.0)
    # Headings are unwrapped per motion: bring the following one within half a turn of the tail.
    head[:, 3] += 2.0 * math.pi * round((tail[-1, 3] - head[0, 3]) / (2.0 * math.pi))
    frames = np.arange(len(head), dtype=np.float64)
    offset = inertialisation(
        (tail[-2:], np.array([-1.0, 0.0])),
        (head, frames),
        blend_frames(tail, head, BLEND_SECONDS * model.fps),
    )
    blended = layout.decode((head + offset)[1:], np.zeros(2), 0.0, model.fps)
    joined = concatenated(previous, blended)
    if model.feet is None or model.leg_rigs is None:
        return joined
    # The blend moves the feet the segments had pinned: pin them again where the unblended
    # segments have them planted (the project's contact detector), from a second before the join.
    # The blend turns the body over a planted foot too: held on the toe, the heel swings (held on
    # the heel, a walk closing onto the idle swung its toe 3.3 cm round it; now 0.9, bvhio).
    lo = max(0, previous.n_frames - 1 - round(model.fps))
    unblended = concatenated(previous, following[1:])[lo:]
    repinned = pinned_where_planted(joined[lo:], unblended, model, pivot_on_toe=True)
    return concatenated(joined[:lo], repinned) if lo > 0 else repinned


def standing_after(motion: Motion, closing: DeformableModel) -> Motion:
    """The ``closing`` model (the standing idle) placed where ``motion`` ends, to join on."""
    at, yaw = end_state(motion, closing)
    heading = math.degrees(yaw - first_frame_sway(closing, "right"))
    return generate(closing, start=at, start_heading_deg=heading).motions[0]


def concatenated(first: Motion, second: Motion) -> Motion:
    """``first``'s frames then ``second``'s (same skeleton)."""
    return first.with_arrays(
        root_pos=np.concatenate([first.root_pos, second.root_pos]),
        rotations=np.concatenate([first.rotations, second.rotations]),
        joint_translations={
            j: np.concatenate([v, second.joint_translations[j]]) for j, v in first.joint_translations.items()
        },
    )
