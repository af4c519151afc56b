"""Motion units: clips cut at keyframes, grouped by their keyframe-label sequence.

For walks and runs the unit is one gait cycle from a left foot landing to the next (for heel
strikers, left heel strike to left heel strike), with the right foot's landing in between where
it divides into two steps. Foot-level events (``{side}_foot_strike`` / ``{side}_foot_off``: the
foot's planted mask turning on or off, heel or toe) make the unit's label sequence; the finer
heel/toe keyframes of ``analysis.keyframes`` swap order by a frame between cycles of one take
and would split one unit into many.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from motionmodel.analysis.contacts import SIDES, FootContact, detect_contacts
from motionmodel.analysis.keyframes import Keyframe
from motionmodel.core.motion import Motion, Scene
from motionmodel.errors import ModelError

GAIT_ACTIONS = (
    "walk",
    "run",
    "dash",
    "walk_backward",
    "sidestep_left",
    "sidestep_right",
    "walk_turn_left",
    "walk_turn_right",
)
"""Actions cut into cycles at left foot landings: every gait of the vocabulary, and the
turning walks' cycles (walk/bandai2_turns)."""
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
    group : the keyframe-label sequence it was cut with, when ``keyframes`` were reduced to
        those shared with other groups (``merge_gait_groups``); None otherwise
    """

    motions: tuple[Motion, ...]
    keyframes: tuple[Keyframe, ...]
    action: str
    source: str
    start: int
    group: tuple[str, ...] | None = None

    @property
    def n_frames(self) -> int:
        return self.motions[0].n_frames

    @property
    def labels(self) -> tuple[str, ...]:
        """The keyframe-label sequence that groups units."""
        return tuple(k.label for k in self.keyframes)

    @property
    def original_labels(self) -> tuple[str, ...]:
        """The label sequence it was cut with (``group``, else ``labels``)."""
        return self.group if self.group is not None else self.labels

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


GAIT_SKELETON = (CYCLE_START, STEP_SPLIT, CYCLE_START)
"""The keyframes every gait cycle has, whatever its foot-off order: left landing, right
landing, left landing. Walks lift the trailing foot after the other lands, runs before (a
flight), and slow runs or fast walks switch between the two within one take."""


@dataclass(frozen=True, eq=False)
class GaitSelection:
    """The cycles a gait model is trained from, and what was left out.

    Attributes
    ----------
    units : the cycles, keyframes reduced to ``GAIT_SKELETON`` when their groups differ
    groups : per label sequence found, {"labels", "units", "kept"} (JSON-able), largest first
    left_out : per cycle left out, {"source", "start", "labels", "reason"}
    """

    units: list[MotionUnit]
    groups: list[dict[str, object]]
    left_out: list[dict[str, object]]


def merge_gait_groups(units: Sequence[MotionUnit]) -> GaitSelection:
    """All gait cycles of an action in one model, whatever their foot-off order.

    Cycles of one label sequence keep their keyframes. Otherwise every cycle with exactly one
    right landing between its two left landings keeps just those three (``GAIT_SKELETON``,
    what DTW then pins; the foot-offs are aligned by pose), and the others are left out with
    the reason. Training only the largest group dropped a third of the Bandai run cycles, the
    slowest runs (the elderly style lands before it lifts off, as a walk does).
    """
    if not units:
        raise ModelError("no units: no clip had two boundary keyframes (for a walk, two left foot landings)")
    grouped = group_units(units)
    if len(grouped) == 1:
        only = next(iter(grouped.values()))
        labels = list(only[0].labels)
        return GaitSelection(list(only), [{"labels": labels, "units": len(only), "kept": True}], [])
    kept: list[MotionUnit] = []
    left_out: list[dict[str, object]] = []
    groups: list[dict[str, object]] = []
    for key, members in grouped.items():
        labels = list(key[1:])
        usable = labels[0] == CYCLE_START and labels[-1] == CYCLE_START and labels.count(STEP_SPLIT) == 1
        groups.append({"labels": labels, "units": len(members), "kept": usable})
        for u in members:
            if not usable:
                left_out.append(
                    {
                        "source": u.source,
                        "start": u.start,
                        "labels": labels,
                        "reason": f"{labels.count(STEP_SPLIT)} right landings between the left ones, not one",
                    }
                )
                continue
            keys = tuple(k for k in u.keyframes if k.label in GAIT_SKELETON)
            kept.append(dataclasses.replace(u, keyframes=keys, group=tuple(labels)))
    if not kept:
        raise ModelError("no gait cycle has one right landing between two left ones")
    return GaitSelection(kept, groups, left_out)
