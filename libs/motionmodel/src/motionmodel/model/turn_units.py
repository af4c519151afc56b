"""Turning on the spot: units cut where a take turns from standing to standing without walking.

No Bandai take here is a standing turn on its own: the turning walks turn mid-stride, and the
one standing pivot is in ``misc/guide/dataset-1_guide_active_001`` (one step with the right
foot while the body turns 60 degrees left, then a hold, the right hand pointing the way). A
turn unit is such a span: the pelvis heading changes by at least ``MIN_TURN_DEG`` while the
pelvis stays within ``MAX_DRIFT_M`` and at least one foot lands, opening at the stillest
standing frame in the second before the turn and closing at the stillest frame in the second
after it where the feet stand under the pelvis and the trunk is upright.

The arms are not part of a turn (the guide take points while it turns): a unit's arms keep
their local rotations of its first frame, where the character stands with the hands down, so
they turn with the trunk. A right turn is a left turn's mirror image on the same skeleton
(``mirror_same_skeleton``), and vice versa.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.ndimage import uniform_filter1d

from motionmodel.analysis.contacts import SIDES, contact_intervals, detect_contacts
from motionmodel.analysis.keyframes import Keyframe, foot_plants
from motionmodel.analysis.semantic_keyframes import BodyTracks, body_tracks, find_body, standing_pose
from motionmodel.core import ops
from motionmodel.core.mirror_same_skeleton import mirrored_same_skeleton
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import heading_angles
from motionmodel.core.skeleton import Skeleton
from motionmodel.model.action_units import UNIT_END, UNIT_START
from motionmodel.model.units import MotionUnit

MIN_TURN_DEG = 30.0
MAX_DRIFT_M = 0.4
TURN_RATE_DEG_S = 30.0
"""A take turns where its smoothed pelvis heading changes faster than this."""
SMOOTH_SECONDS = 0.2
"""The heading is smoothed over this before its rate is read (the pelvis sways each step)."""
SEARCH_SECONDS = 1.0
TURN_STRIKE = "turn_step"


def arm_joints(skeleton: Skeleton) -> list[int]:
    """Every joint of both arms: from each hand up to the joint below the chest (the first
    ancestor the head shares), hands included."""
    body = find_body(skeleton)
    head_chain = set()
    j = body.head
    while j >= 0:
        head_chain.add(j)
        j = int(skeleton.parents[j])
    out: list[int] = []
    for hand in body.hands.values():
        j = hand
        while j >= 0 and j not in head_chain:
            out.append(j)
            j = int(skeleton.parents[j])
    below = [c for c in range(skeleton.n_joints) if any(_is_ancestor(skeleton, a, c) for a in out)]
    return sorted(set(out) | set(below))


def _is_ancestor(skeleton: Skeleton, a: int, c: int) -> bool:
    j = int(skeleton.parents[c])
    while j >= 0:
        if j == a:
            return True
        j = int(skeleton.parents[j])
    return False


def pelvis_headings_deg(motion: Motion) -> np.ndarray:
    """(T,) unwrapped pelvis heading, degrees, positive to the left (counter-clockwise seen from above)."""
    _, quat = ops.pelvis_transforms(motion)
    return np.degrees(np.unwrap(heading_angles(quat, ops.pelvis_forward_axis(motion))))


def _feet_stand(tracks: BodyTracks) -> np.ndarray:
    """``standing_pose`` without its hands test (a unit's arms are replaced)."""
    ok = tracks.trunk_degrees < 15.0
    for side in SIDES:
        d = tracks.feet[side] - tracks.pelvis
        ok &= tracks.planted[side] & (np.hypot(d[:, 0], d[:, 2]) < 0.4)
    return ok


def turn_spans(motion: Motion, side: str) -> list[tuple[int, int]]:
    """[start, end] frames of each turn on the spot toward ``side`` ("left" or "right")."""
    fps = motion.fps
    yaw = uniform_filter1d(pelvis_headings_deg(motion), max(1, round(SMOOTH_SECONDS * fps)))
    rate = np.gradient(yaw) * fps
    sign = 1.0 if side == "left" else -1.0
    tracks = body_tracks(motion)
    pose, feet = standing_pose(tracks), _feet_stand(tracks)
    pelvis, _ = ops.pelvis_transforms(motion)
    plants = [f for f, _ in foot_plants(detect_contacts(motion))]
    search = round(SEARCH_SECONDS * fps)
    idx = np.arange(motion.n_frames)
    out = []
    for a, b in contact_intervals(sign * rate > TURN_RATE_DEG_S):
        before = idx[(idx >= a - search) & (idx <= a) & pose]
        after = idx[(idx >= b - 1) & (idx <= b - 1 + search) & feet]
        if len(before) == 0 or len(after) == 0:
            continue
        start = int(before[np.argmin(tracks.max_speed[before])])
        end = int(after[np.argmin(tracks.max_speed[after])])
        turned = sign * (yaw[end] - yaw[start])
        drift = float(np.hypot(*(pelvis[end, [0, 2]] - pelvis[start, [0, 2]])))
        stepped = any(start < f <= end for f in plants)
        if turned >= MIN_TURN_DEG and drift <= MAX_DRIFT_M and stepped:
            out.append((start, end))
    return out


def _arms_held(unit: Motion) -> Motion:
    """The unit with its arms' local rotations held at their first frame's."""
    rotations = unit.rotations.copy()
    arms = arm_joints(unit.skeleton)
    rotations[:, arms] = rotations[:1, arms]
    return unit.with_arrays(rotations=rotations)


def turn_units(clips: Sequence[Motion], side: str) -> list[MotionUnit]:
    """Every turn on the spot toward ``side`` in the takes and in their mirror images, as
    units (keyframes: the opening, each foot landing, the closing)."""
    out = []
    for clip in clips:
        for take in (clip, mirrored_same_skeleton(clip)):
            for start, end in turn_spans(take, side):
                piece = _arms_held(take[start : end + 1])
                inner = [
                    Keyframe(f, TURN_STRIKE)
                    for f, _ in foot_plants(detect_contacts(piece))
                    if 0 < f < end - start
                ]
                keys = (Keyframe(0, UNIT_START), *inner, Keyframe(end - start, UNIT_END))
                out.append(MotionUnit((piece,), keys, "turn", take.name, start))
    return out


def unit_sources(units: Sequence[MotionUnit], clips: Sequence[Motion]) -> list[Motion]:
    """The takes (or their mirror images) the units were cut from, for the quality reference."""
    wanted = {u.source for u in units}
    takes = []
    for clip in clips:
        for take in (clip, mirrored_same_skeleton(clip)) if f"{clip.name}_mirrored" in wanted else (clip,):
            if take.name in wanted:
                takes.append(take)
    return takes
