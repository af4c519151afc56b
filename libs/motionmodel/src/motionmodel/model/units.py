"""Motion units: clips cut at keyframes, grouped by their keyframe-label sequence.

For walks and runs the unit is one gait cycle from a left foot landing to the next (for heel
strikers, left heel strike to left heel strike), with the right foot's landing in between where
it divides into two steps. Foot-level events (``{side}_foot_strike`` / ``{side}_foot_off``: the
foot's planted mask turning on or off, heel or toe) make the unit's label sequence; the finer
heel/toe keyframes of ``analysis.keyframes`` swap order by a frame between cycles of one take
and would split one unit into many.
"""

from __future__ import annotations

import itertools
from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from motionmodel.analysis.contacts import SIDES, FootContact, detect_contacts
from motionmodel.analysis.keyframes import Keyframe
from motionmodel.core.motion import Motion, Scene
from motionmodel.errors import ModelError

GAIT_ACTIONS = ("walk", "run")
CYCLE_START = "left_foot_strike"
STEP_SPLIT = "right_foot_strike"


@dataclass(frozen=True, eq=False)
class MotionUnit:
    """One instance of a unit: K characters' frames between two boundary keyframes.

    Attributes
    ----------
    motions : the K characters' motions over the unit's frames (first and last keyframe
        included), character 1 first
    keyframes : character 1's keyframes, frames relative to the unit's first frame, first and
        last included
    action : the unit's action ("walk", "run", ...)
    source : the take it was cut from (a file stem or clip name)
    start : its first frame in the take
    """

    motions: tuple[Motion, ...]
    keyframes: tuple[Keyframe, ...]
    action: str
    source: str
    start: int

    @property
    def n_frames(self) -> int:
        return self.motions[0].n_frames

    @property
    def labels(self) -> tuple[str, ...]:
        """The keyframe-label sequence that groups units."""
        return tuple(k.label for k in self.keyframes)

    def key_frames(self) -> list[int]:
        """Strictly increasing keyframe frames (keyframes sharing a frame count once)."""
        return sorted({k.frame for k in self.keyframes})


def foot_events(contacts: Mapping[str, FootContact]) -> list[Keyframe]:
    """Landing and lift-off of each foot as keyframes, sorted by frame.

    Labels are ``left_foot_strike``, ``left_foot_off``, ``right_foot_strike``,
    ``right_foot_off``; a foot already down at frame 0 has no strike there.
    """
    out = []
    for side in SIDES:
        d = np.diff(contacts[side].planted.astype(np.int8))
        out += [Keyframe(int(f) + 1, f"{side}_foot_strike") for f in np.flatnonzero(d == 1)]
        out += [Keyframe(int(f) + 1, f"{side}_foot_off") for f in np.flatnonzero(d == -1)]
    return sorted(out)


def _as_characters(clip: Motion | Scene | Sequence[Motion]) -> tuple[Motion, ...]:
    if isinstance(clip, Motion):
        return (clip,)
    if isinstance(clip, Scene):
        return tuple(clip.motions)
    return tuple(clip)


def cut_units(
    clip: Motion | Scene | Sequence[Motion],
    keyframes: Sequence[Keyframe],
    *,
    boundary: str,
    action: str,
    source: str | None = None,
) -> list[MotionUnit]:
    """Cut a clip into units running from each ``boundary`` keyframe to the next.

    Parameters
    ----------
    clip : one character, or K characters on one time axis (a Scene); keyframes are the first
        character's
    keyframes : the clip's keyframes (detected or labelled), any order
    boundary : the label that opens and closes a unit
    action : the units' action name
    source : the take's name (default: the first motion's name)

    Returns
    -------
    list of MotionUnit in time order (empty if ``boundary`` occurs fewer than twice)
    """
    motions = _as_characters(clip)
    if not motions:
        raise ModelError("cut_units needs at least one motion")
    keys = sorted(keyframes)
    bounds = [k.frame for k in keys if k.label == boundary]
    name = source if source is not None else motions[0].name
    units = []
    for a, b in itertools.pairwise(bounds):
        if b <= a:
            continue
        # An event on the opening frame (the other foot lifting as this one lands) belongs to
        # this unit; one on the closing frame belongs to the next.
        inner = [Keyframe(k.frame - a, k.label) for k in keys if a <= k.frame < b and k.label != boundary]
        unit_keys = (Keyframe(0, boundary), *inner, Keyframe(b - a, boundary))
        units.append(MotionUnit(tuple(m[a : b + 1] for m in motions), unit_keys, action, name, int(a)))
    return units


def gait_cycles(
    clip: Motion | Scene | Sequence[Motion], *, action: str = "walk", source: str | None = None
) -> list[MotionUnit]:
    """Walk or run cycles, left foot landing to left foot landing, from detected contacts."""
    motions = _as_characters(clip)
    events = foot_events(detect_contacts(motions[0]))
    return cut_units(motions, events, boundary=CYCLE_START, action=action, source=source)


def group_units(units: Sequence[MotionUnit]) -> dict[tuple[str, ...], list[MotionUnit]]:
    """Units by (action, keyframe-label sequence), the largest group first."""
    groups: dict[tuple[str, ...], list[MotionUnit]] = defaultdict(list)
    for u in units:
        groups[(u.action, *u.labels)].append(u)
    return dict(sorted(groups.items(), key=lambda kv: -len(kv[1])))


def largest_group(units: Sequence[MotionUnit]) -> list[MotionUnit]:
    """The units sharing the commonest (action, label sequence); raises on no units."""
    if not units:
        raise ModelError("no units: no clip had two boundary keyframes (for a walk, two left foot landings)")
    return next(iter(group_units(units).values()))
