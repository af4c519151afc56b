"""Semantic keyframes of non-cyclic actions: a hand's top, wave strokes, a bow's depth, strikes, grasps.

Also standing (the pose every command starts and ends in) and where an action begins and ends
inside a take. Everything is measured relative to the body (heights against the pelvis, head
and elbow, distances from the pelvis, sideways along the hips), so a take facing north reads
like one facing east; distances are metres, for adult actors. The thresholds were set on the
Bandai Namco takes in ``mocap/misc`` (their values are in `SemanticThresholds`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy.signal import find_peaks

from motionmodel.analysis.contacts import (
    SIDES,
    FootJoints,
    clean_mask,
    contact_intervals,
    detect_contacts,
    find_feet,
    name_stem,
    point_speeds,
)
from motionmodel.analysis.keyframes import Keyframe
from motionmodel.core.kinematics import forward_kinematics_full
from motionmodel.core.motion import Motion
from motionmodel.core.ops import hip_joints, joint_side
from motionmodel.core.rotations import quat_rotate
from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import ContactError

HAND_STEMS = ("hand", "wrist")
HEAD_STEMS = ("head",)


@dataclass(frozen=True)
class SemanticThresholds:
    """What counts as raised, bowed, struck and standing (Bandai Namco takes, 30 fps).

    Attributes
    ----------
    raise_share : a raised hand is above pelvis + raise_share * (head - pelvis) heights ...
    forearm_rise : ... and above its elbow by this share of the forearm's length. Waves and
        raises lift the hand 0.73-1.9 of the way to the head and 0.9-1.0 forearms above the
        elbow; the bye 0.58 and 0.68; hands clasped before a bow 0.58 but only 0.27 forearms
    plateau : m; a wave's strokes are counted while the hand is within this of its highest
    stroke_prominence : m; a stroke is a sideways swing of the fingertip at least this big
        (the bye's and the feminine wave's are 4-14 cm, the other waves' 36-78 cm) ...
    stroke_share : ... and at least this share of the take's median swing (not the hand's
        last wobble on the way down)
    bow_degrees : a bow leans the trunk (pelvis to head) this many degrees more than the
        take's upright baseline: the proud and sad bows 23 and 28, the others 40-64
    hand_reach : m; a punch moves the hand this much farther from the pelvis (horizontally)
        than the take's median: the punches 0.28 and 0.42, the other gestures' hands up to 0.31
        (a waving arm sweeping out; strikes are looked for in punch takes only)
    foot_reach : m; the same for a kick's foot: the kick 0.71, the steps of walks, turns and
        slashes 0.18-0.31 ...
    kick_lift : m; ... and the foot this far above its lowest height (the kick 1.05, a walking
        toe 0.10-0.12), with the other foot planted (running feet lift 0.6 m, never with the
        other foot planted in the runs here)
    still_speed : m/s; standing still means every joint slower than this
    min_duration : s; the shortest raise, bow or standing span
    grasp_share : a hand reaching down to grasp is below this share of the take's standing
        pelvis height: the iClone pick-up's scooping hand goes to 0.24-0.31 of it, its other
        hand to 0.46-0.52 (retargeted onto the Bandai skeleton); hands hang at 0.92-0.93 in
        standing, and no hand of the Bandai gestures here goes below 0.76 (a guide)
    """

    raise_share: float = 0.4
    forearm_rise: float = 0.5
    plateau: float = 0.15
    stroke_prominence: float = 0.03
    stroke_share: float = 0.4
    bow_degrees: float = 12.0
    hand_reach: float = 0.2
    foot_reach: float = 0.4
    kick_lift: float = 0.25
    still_speed: float = 0.25
    min_duration: float = 0.2
    grasp_share: float = 0.4


@dataclass(frozen=True)
class SemanticKeyframe:
    """One semantic event: its ``frame``, ``label``, ``side`` ("left", "right", "both" or None),
    the episode [``start``, ``end``) it belongs to, and the ``value`` measured at the frame
    (metres for a height or a reach, degrees for a bow)."""

    frame: int
    label: str
    side: str | None
    start: int
    end: int
    value: float


@dataclass(frozen=True)
class BodyJoints:
    """The joints the detectors read: pelvis, head, each hand, each foot."""

    pelvis: int
    head: int
    hands: Mapping[str, int]
    feet: Mapping[str, FootJoints]


def _find(skeleton: Skeleton, stems: tuple[str, ...], side: str | None) -> int | None:
    ranked = []
    for j, name in enumerate(skeleton.names):
        stem = name_stem(name, stems)
        if stem in stems and joint_side(skeleton, j) == side:
            ranked.append((stems.index(stem), skeleton.depths()[j], j))
    return min(ranked)[2] if ranked else None


def find_body(skeleton: Skeleton) -> BodyJoints:
    """The head, hands and feet of a skeleton, found by name (`find_feet` for the feet).

    Raises
    ------
    ContactError
        when a hand or the head has no joint named like one
    """
    head = _find(skeleton, HEAD_STEMS, None)
    hands = {side: _find(skeleton, HAND_STEMS, side) for side in SIDES}
    missing = [n for n, j in (("head", head), *((f"{s} hand", hands[s]) for s in SIDES)) if j is None]
    if missing or head is None:
        raise ContactError(f"no {', '.join(missing)} joint found by name among {', '.join(skeleton.names)}")
    return BodyJoints(
        skeleton.pelvis,
        head,
        {s: int(j) for s, j in hands.items() if j is not None},
        find_feet(skeleton),
    )


@dataclass(frozen=True, eq=False)
class BodyTracks:
    """Per-frame signals of one take, computed once and shared by the detectors.

    Attributes
    ----------
    positions : (T, J, 3), metres, world
    pelvis, head : (T, 3), metres
    hands, fingertips : side -> (T, 3), metres; a fingertip is a point 15 cm beyond the hand
        joint along the forearm's line in the hand's frame, so a wave made at the wrist moves it
    feet : side -> (T, 3), metres: the toe (or the ankle without one)
    lateral : (T, 3), unit, horizontal: the body's left direction (right hip to left hip)
    trunk_degrees : (T,), the lean of the pelvis-to-head line from vertical
    max_speed : (T,), m/s, the fastest joint
    planted : side -> (T,) bool, the foot's contact
    """

    positions: np.ndarray
    pelvis: np.ndarray
    head: np.ndarray
    hands: Mapping[str, np.ndarray]
    forearm_rise: Mapping[str, np.ndarray]
    fingertips: Mapping[str, np.ndarray]
    feet: Mapping[str, np.ndarray]
    lateral: np.ndarray
    trunk_degrees: np.ndarray
    max_speed: np.ndarray
    planted: Mapping[str, np.ndarray]
    fps: float
    thresholds: SemanticThresholds = field(default_factory=SemanticThresholds)


def body_tracks(
    motion: Motion, *, body: BodyJoints | None = None, thresholds: SemanticThresholds | None = None
) -> BodyTracks:
    """The signals the semantic detectors share (one forward kinematics per take)."""
    body = find_body(motion.skeleton) if body is None else body
    positions, orientations = forward_kinematics_full(motion)
    sk = motion.skeleton
    fingertips, forearm_rise = {}, {}
    for side, h in body.hands.items():
        bone = sk.offsets[h]
        length = float(np.linalg.norm(bone))
        axis = bone / length if length > 1e-9 else np.array([0.0, -1.0, 0.0])
        elbow = positions[:, sk.parents[h]]
        forearm_rise[side] = (positions[:, h, 1] - elbow[:, 1]) / max(length, 1e-9)
        fingertips[side] = positions[:, h] + quat_rotate(
            orientations[:, h], np.broadcast_to(0.15 * axis, (motion.n_frames, 3))
        )
    hips = hip_joints(sk, positions)
    if hips is None:
        raise ContactError("no hip joints found: the body's sideways direction is unknown")
    lateral = positions[:, hips[0]] - positions[:, hips[1]]
    lateral[:, 1] = 0.0
    lateral /= np.maximum(np.linalg.norm(lateral, axis=1, keepdims=True), 1e-9)
    pelvis = positions[:, body.pelvis]
    trunk = positions[:, body.head] - pelvis
    cos = trunk[:, 1] / np.maximum(np.linalg.norm(trunk, axis=1), 1e-9)
    contacts = detect_contacts(motion, feet=body.feet, positions=positions)
    return BodyTracks(
        positions=positions,
        pelvis=pelvis,
        head=positions[:, body.head],
        hands={s: positions[:, h] for s, h in body.hands.items()},
        forearm_rise=forearm_rise,
        fingertips=fingertips,
        feet={s: positions[:, f.toe if f.toe is not None else f.heel] for s, f in body.feet.items()},
        lateral=lateral,
        trunk_degrees=np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))),
        max_speed=point_speeds(positions, motion.fps).max(axis=1),
        planted={s: c.planted for s, c in contacts.items()},
        fps=motion.fps,
        thresholds=thresholds or SemanticThresholds(),
    )


def _episodes(mask: np.ndarray, min_frames: int) -> list[tuple[int, int]]:
    return [(a, b) for a, b in contact_intervals(mask) if b - a >= min_frames]


def _min_frames(tracks: BodyTracks) -> int:
    return max(1, round(tracks.thresholds.min_duration * tracks.fps))


# ---------------------------------------------------------------- standing


def standing_pose(tracks: BodyTracks) -> np.ndarray:
    """Frames (T,) bool in which the character stands: both feet planted under the pelvis
    (within 0.4 m), trunk within 15 degrees of upright, both hands below the pelvis + 15 cm."""
    ok = tracks.trunk_degrees < 15.0
    for side in SIDES:
        ok &= tracks.planted[side]
        d = tracks.feet[side] - tracks.pelvis
        ok &= np.hypot(d[:, 0], d[:, 2]) < 0.4
        ok &= tracks.hands[side][:, 1] < tracks.pelvis[:, 1] + 0.15
    return ok


def standing_spans(tracks: BodyTracks) -> list[tuple[int, int]]:
    """Spans [start, end) of standing still: the standing pose with every joint slow, for at
    least ``min_duration`` seconds."""
    still = standing_pose(tracks) & (tracks.max_speed < tracks.thresholds.still_speed)
    return _episodes(still, _min_frames(tracks))


def action_span(tracks: BodyTracks) -> tuple[int, int]:
    """Where the action happens, [start, end): after the take's opening standing-still span
    and before its closing one (the whole take where it has neither)."""
    n = len(tracks.max_speed)
    spans = standing_spans(tracks)
    start = spans[0][1] if spans and spans[0][0] == 0 else 0
    end = spans[-1][0] if spans and spans[-1][1] == n else n
    return (start, end) if start < end else (0, n)


# ---------------------------------------------------------------- hands


def _raised(tracks: BodyTracks, side: str) -> np.ndarray:
    th = tracks.thresholds
    line = tracks.pelvis[:, 1] + th.raise_share * (tracks.head[:, 1] - tracks.pelvis[:, 1])
    return (tracks.hands[side][:, 1] > line) & (tracks.forearm_rise[side] > th.forearm_rise)


def hand_raises(tracks: BodyTracks) -> list[SemanticKeyframe]:
    """Each raise of a hand above the raise line, labelled ``hand_highest`` at its highest frame.

    Both hands up at once is one raise with side "both", at the frame where the lower of the
    two is highest; a hand raised alone is its own side.
    """
    n = _min_frames(tracks)
    # A big wave lowers the forearm at the outer end of each swing: gaps under half a second
    # do not end a raise.
    gap = round(0.5 * tracks.fps)
    up = {side: clean_mask(_raised(tracks, side), n, gap) for side in SIDES}
    return _hand_episodes(tracks, up, clean_mask(up["left"] & up["right"], n, gap), "hand_highest", n)


def _hand_episodes(
    tracks: BodyTracks, mask: dict[str, np.ndarray], both: np.ndarray, label: str, n: int
) -> list[SemanticKeyframe]:
    """One keyframe per episode of ``mask``: at the hand's highest frame (``hand_highest``) or
    lowest (``grasp``). Frames in ``both`` are one episode of side "both", at the extreme of
    the hand nearer the middle (the lower one for a raise, the higher for a grasp); a hand in
    its mask alone, or still after the other left ("bye-bye": both, then one), is its own side."""
    highest = label == "hand_highest"
    pick, pair = (np.argmax, np.minimum) if highest else (np.argmin, np.maximum)
    height = {side: tracks.hands[side][:, 1] for side in SIDES}
    out = []
    for a, b in _episodes(both, n):
        inner = pair(height["left"][a:b], height["right"][a:b])
        f = a + int(pick(inner))
        out.append(SemanticKeyframe(f, label, "both", a, b, float(inner[f - a])))
    for side in SIDES:
        for a, b in _episodes(mask[side] & ~both, n):
            f = a + int(pick(height[side][a:b]))
            out.append(SemanticKeyframe(f, label, side, a, b, float(height[side][f])))
    return sorted(out, key=lambda k: k.frame)


def wave_strokes(tracks: BodyTracks, raised: SemanticKeyframe) -> list[SemanticKeyframe]:
    """The strokes of a wave during one raise, labelled ``wave_stroke`` at the fingertip's
    farthest point of each swing (value: its sideways distance from the pelvis, m; positive
    to the body's left).

    A swing counts while the hand is near its highest (``plateau``), so the arm's sweep on
    the way up or down is not a stroke. Waves differ in which end of the swing the hand is
    highest at (an energetic wave dips at the outer end), so both ends are tried and the one
    with more strokes is kept. For "both" hands the right hand's strokes are counted.
    """
    th = tracks.thresholds
    side = "right" if raised.side == "both" else str(raised.side)
    # Swings are found on the raise and a little either side of it, so that one ending as
    # the raise ends still has its far side to measure its size against.
    pad = round(0.3 * tracks.fps)
    a, b = max(raised.start - pad, 0), min(raised.end + pad, len(tracks.max_speed))
    rel = tracks.fingertips[side][a:b] - tracks.pelvis[a:b]
    sideways = np.einsum("ij,ij->i", rel, tracks.lateral[a:b])
    height = tracks.hands[side][a:b, 1]
    top = height[raised.start - a : raised.end - a].max()
    best: list[int] = []
    for sign in (1.0, -1.0):
        peaks, props = find_peaks(sign * sideways, prominence=th.stroke_prominence)
        inside = (peaks >= raised.start - a) & (peaks < raised.end - a)
        peaks, prominence = peaks[inside], props["prominences"][inside]
        if len(peaks) == 0:
            continue
        keep = (prominence >= th.stroke_share * np.median(prominence)) & (height[peaks] >= top - th.plateau)
        if keep.sum() > len(best):
            best = [int(p) for p in peaks[keep]]
    return [
        SemanticKeyframe(a + p, "wave_stroke", side, raised.start, raised.end, float(sideways[p]))
        for p in best
    ]


# ---------------------------------------------------------------- bows and strikes


def bows(tracks: BodyTracks) -> list[SemanticKeyframe]:
    """Each bow, labelled ``bow_deepest`` at the frame of the trunk's greatest lean (value:
    degrees from vertical). A bow leans ``bow_degrees`` beyond the take's upright baseline
    (its 10th percentile of lean)."""
    lean = tracks.trunk_degrees
    baseline = float(np.percentile(lean, 10.0))
    out = []
    for a, b in _episodes(lean > baseline + tracks.thresholds.bow_degrees, _min_frames(tracks)):
        f = a + int(np.argmax(lean[a:b]))
        out.append(SemanticKeyframe(f, "bow_deepest", None, a, b, float(lean[f])))
    return out


def strikes(tracks: BodyTracks, limb: str = "hand") -> list[SemanticKeyframe]:
    """Each punch (``limb="hand"``) or kick (``"foot"``), labelled ``{punch,kick}_strike`` at the
    frame the hand or foot is farthest from the pelvis horizontally (value: that distance, m).

    A strike reaches ``hand_reach`` (``foot_reach``) beyond the take's median distance for
    that hand or foot; a kick's foot is also ``kick_lift`` above its lowest height while the
    other foot is planted (a long step or a running stride is not a kick).
    """
    if limb not in ("hand", "foot"):
        raise ValueError(f"limb must be 'hand' or 'foot', got {limb!r}")
    th = tracks.thresholds
    points = tracks.hands if limb == "hand" else tracks.feet
    label = "punch_strike" if limb == "hand" else "kick_strike"
    excess = th.hand_reach if limb == "hand" else th.foot_reach
    out = []
    for side in SIDES:
        d = points[side] - tracks.pelvis
        reach = np.hypot(d[:, 0], d[:, 2])
        for a, b in _episodes(reach > np.median(reach) + excess, 2):
            f = a + int(np.argmax(reach[a:b]))
            if limb == "foot":
                other = "left" if side == "right" else "right"
                lift = points[side][f, 1] - points[side][:, 1].min()
                if lift < th.kick_lift or not tracks.planted[other][f]:
                    continue
            out.append(SemanticKeyframe(f, label, side, a, b, float(reach[f])))
    return sorted(out, key=lambda k: k.frame)


# ---------------------------------------------------------------- grasps


def grasps(tracks: BodyTracks) -> list[SemanticKeyframe]:
    """Each reach down to pick something up, labelled ``grasp`` at the frame the hand is
    lowest (value: its height, m).

    A hand reaches down while it is below ``grasp_share`` of the take's standing pelvis height
    (the 90th percentile of the pelvis's height). Both hands down at once is one grasp with
    side "both", at the frame where the higher of the two is lowest.
    """
    th = tracks.thresholds
    n = _min_frames(tracks)
    standing = float(np.percentile(tracks.pelvis[:, 1], 90.0))
    low = {side: tracks.hands[side][:, 1] < th.grasp_share * standing for side in SIDES}
    down = {side: clean_mask(low[side], n, n) for side in SIDES}
    return _hand_episodes(tracks, down, down["left"] & down["right"], "grasp", n)


# ---------------------------------------------------------------- by action

DETECTORS = {
    "wave": ("raise", "strokes"),
    "bye": ("raise", "strokes"),
    "raise_hand": ("raise",),
    "call": ("raise",),
    "bow": ("bow",),
    "punch": ("punch",),
    "kick": ("kick",),
    "pick_up": ("grasp",),
}
"""Which detectors an action's takes are read with (an action not listed has only its start and end)."""


def semantic_keyframes(
    motion: Motion, action: str, *, tracks: BodyTracks | None = None
) -> list[SemanticKeyframe]:
    """The semantic keyframes of a take of ``action``, with ``action_start`` and ``action_end``.

    Parameters
    ----------
    motion : one take
    action : its action name (the command vocabulary's: "wave", "bow", "punch", ...)
    tracks : `body_tracks(motion)`, if the caller already has it

    Returns
    -------
    list of `SemanticKeyframe`, sorted by frame
    """
    tracks = body_tracks(motion) if tracks is None else tracks
    start, end = action_span(tracks)
    out = [
        SemanticKeyframe(start, "action_start", None, start, end, 0.0),
        SemanticKeyframe(max(start, end - 1), "action_end", None, start, end, 0.0),
    ]
    for detector in DETECTORS.get(action, ()):
        if detector == "raise":
            raises = hand_raises(tracks)
            out += raises
            if "strokes" in DETECTORS[action]:
                out += [s for r in raises for s in wave_strokes(tracks, r)]
        elif detector == "bow":
            out += bows(tracks)
        elif detector in ("punch", "kick"):
            out += strikes(tracks, "hand" if detector == "punch" else "foot")
        elif detector == "grasp":
            out += grasps(tracks)
    return sorted(out, key=lambda k: (k.frame, k.label))


def as_keyframes(events: list[SemanticKeyframe]) -> list[Keyframe]:
    """The events as unit keyframes, side first (``right_hand_highest``, ``bow_deepest``)."""
    return sorted(Keyframe(e.frame, f"{e.side}_{e.label}" if e.side else e.label) for e in events)
