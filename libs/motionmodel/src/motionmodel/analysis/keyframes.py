"""Keyframes: the frames where a contact starts or ends, and the apex of each jump.

Labels are ``{side}_{point}_{event}``: ``left_heel_strike`` (the heel lands),
``left_heel_off``, ``left_toe_strike``, ``left_toe_off`` (the toe leaves, the foot is in the
air), and two semantic keyframes (METHOD.md section 3): ``jump_apex`` and ``squat_bottom``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from motionmodel.analysis.contacts import SIDES, FootContact, contact_intervals, detect_contacts
from motionmodel.core.motion import Motion
from motionmodel.core.ops import pelvis_transforms

STRIKE_LABELS = tuple(f"{side}_heel_strike" for side in SIDES)


@dataclass(frozen=True, order=True)
class Keyframe:
    """A labelled frame: ``frame`` (0-based index) and ``label`` (e.g. ``"left_toe_off"``)."""

    frame: int
    label: str


def _changes(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frames where ``mask`` turns True and where it turns False (not counting frame 0)."""
    d = np.diff(mask.astype(np.int8))
    return np.flatnonzero(d == 1) + 1, np.flatnonzero(d == -1) + 1


def contact_keyframes(contacts: Mapping[str, FootContact]) -> list[Keyframe]:
    """A keyframe at every change of every heel and toe contact, sorted by frame.

    A foot without a toe joint (all-False ``toe``) gives heel events only.
    """
    out: list[Keyframe] = []
    for side in SIDES:
        c = contacts[side]
        for point, mask in (("heel", c.heel), ("toe", c.toe)):
            if point == "toe" and not mask.any():
                continue
            on, off = _changes(mask)
            out += [Keyframe(int(f), f"{side}_{point}_strike") for f in on]
            out += [Keyframe(int(f), f"{side}_{point}_off") for f in off]
    return sorted(out)


def jump_apexes(
    motion: Motion,
    contacts: Mapping[str, FootContact],
    *,
    min_flight: float = 0.33,
    min_rise: float = 0.10,
    pelvis_heights: np.ndarray | None = None,
) -> list[int]:
    """Frames of the pelvis's highest point in each flight (no foot planted).

    A flight counts when it lasts at least ``min_flight`` seconds, is bounded by contact on
    both sides (a clip that starts or ends in the air has no take-off or landing to measure
    from), and the pelvis rises at least ``min_rise`` metres above its height at take-off.
    Flight time is what tells a jump from a running stride (a ballistic flight of t seconds
    peaks g t^2 / 8 above take-off): in the shared clips running flights last 0.03-0.30 s,
    the jumps 0.37-0.63 s (rising 13-53 cm); the 3dsMax "hop" (0.31 s) counts as a stride.
    """
    height = pelvis_transforms(motion)[0][:, 1] if pelvis_heights is None else pelvis_heights
    airborne = ~np.logical_or.reduce([contacts[s].planted for s in SIDES])
    apexes = []
    for a, b in contact_intervals(airborne):
        if a == 0 or b == motion.n_frames or (b - a) / motion.fps < min_flight:
            continue
        top = a + int(np.argmax(height[a:b]))
        if height[top] - height[a - 1] >= min_rise:
            apexes.append(top)
    return apexes


def squat_bottoms(
    motion: Motion,
    contacts: Mapping[str, FootContact],
    *,
    min_drop: float = 0.25,
    pelvis_heights: np.ndarray | None = None,
) -> list[int]:
    """Frames of the pelvis's lowest point in each squat or crouch.

    A squat is a stretch in which a foot is down and the pelvis is more than ``min_drop``
    metres below its standing height (the 90th percentile of its height while a foot is
    down), going down and coming back up within the clip. In the shared clips squats and
    pick-ups drop the pelvis 35-50 cm (the mocapbank clip squats on one leg), walking a few
    centimetres and most crouches before a jump about 20 cm; a deep one (iClone 02_04,
    34 cm) counts as a squat.
    """
    height = pelvis_transforms(motion)[0][:, 1] if pelvis_heights is None else pelvis_heights
    down = np.logical_or.reduce([contacts[s].planted for s in SIDES])
    if not down.any():
        return []
    standing = float(np.percentile(height[down], 90.0))
    bottoms = []
    for a, b in contact_intervals(height < standing - min_drop):
        # Only whole squats: a clip that ends (or starts) crouched has not shown its bottom.
        if a > 0 and b < motion.n_frames and down[a:b].any():
            bottoms.append(a + int(np.argmin(height[a:b])))
    return bottoms


def detect_keyframes(motion: Motion, contacts: Mapping[str, FootContact] | None = None) -> list[Keyframe]:
    """Contact keyframes, jump apexes and squat bottoms of a clip, sorted by frame.

    Parameters
    ----------
    motion : the clip
    contacts : from `detect_contacts`; computed if omitted

    Returns
    -------
    list of `Keyframe`, sorted by (frame, label)
    """
    contacts = detect_contacts(motion) if contacts is None else contacts
    keys = contact_keyframes(contacts)
    height = pelvis_transforms(motion)[0][:, 1]
    keys += [Keyframe(f, "jump_apex") for f in jump_apexes(motion, contacts, pelvis_heights=height)]
    keys += [Keyframe(f, "squat_bottom") for f in squat_bottoms(motion, contacts, pelvis_heights=height)]
    return sorted(keys)


def foot_plants(contacts: Mapping[str, FootContact]) -> list[tuple[int, str]]:
    """Every landing of a foot, as (frame, side) sorted by frame: the frames where a foot's
    ``planted`` mask turns on. A foot already down at frame 0 has not stepped."""
    plants = [(int(f), side) for side in SIDES for f in _changes(contacts[side].planted)[0]]
    return sorted(plants)


def step_count(motion: Motion, contacts: Mapping[str, FootContact] | None = None) -> int:
    """Number of steps: landings of either foot (see `foot_plants`)."""
    contacts = detect_contacts(motion) if contacts is None else contacts
    return len(foot_plants(contacts))
