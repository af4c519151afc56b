"""Foot contacts: which joints are the feet, and when each heel and toe is planted.

A point is in contact while it is near its planted height and nearly still (METHOD.md
section 3), with hysteresis (stricter to enter than to stay) and a minimum duration, so a
foot brushing past the floor mid-swing never counts as a step.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.core.ops import joint_side
from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import ContactError

SIDES = ("left", "right")

# Joint-name stems, sides and rig prefixes removed (see `name_stem`), best first. "ankle" is the
# 3dsMax-friendly CMU and mocapbank name; "foot" everyone else's (Bandai, cgspeed, iClone,
# ASF, Mixamo, Perception Neuron).
HEEL_STEMS = ("heel", "foot", "ankle")
TOE_STEMS = ("toebase", "toes", "toe", "ball", "toe0", "toesbase")

_PREFIXES = re.compile(r"^(?:.*:)?(?:cc_base_|bip0?1_?|mixamorig_?)?", re.IGNORECASE)


@dataclass(frozen=True)
class FootJoints:
    """The joints of one foot: ``heel`` (the ankle/foot joint) and ``toe`` (None if absent)."""

    heel: int
    toe: int | None = None


@dataclass(frozen=True, eq=False)
class FootContact:
    """Per-frame contact of one foot.

    Attributes
    ----------
    heel, toe : arrays, shape (T,), bool; ``toe`` is all False for a foot without a toe joint
    planted : array, shape (T,), bool, heel or toe in contact
    """

    heel: np.ndarray
    toe: np.ndarray
    planted: np.ndarray


def name_stem(name: str, known: tuple[str, ...] = ()) -> str:
    """A joint name without rig prefix and side: "CC_Base_L_ToeBase" -> "toebase",
    "mixamorig:LeftFoot" -> "foot", "Toes_L" -> "toes"; "lfoot" -> "foot" when "foot" is
    in ``known`` (ASF names glue the side letter on, and "lowerback" must stay whole)."""
    s = _PREFIXES.sub("", name)
    # Split camel case so "LToe" loses its "L" but "Leg" keeps its letters.
    s = re.sub(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", "_", s).lower()
    s = re.sub(r"[^a-z0-9]+", "_", s).strip("_")
    parts = [p for p in s.split("_") if p not in ("l", "r", "left", "right")]
    joined = "".join(parts)
    if len(parts) == 1 and joined[:1] in ("l", "r") and joined[1:] in known:
        joined = joined[1:]
    return joined


def _descendants(skeleton: Skeleton, joint: int) -> list[int]:
    inside = np.zeros(skeleton.n_joints, dtype=bool)
    inside[joint] = True
    for j in range(joint + 1, skeleton.n_joints):
        inside[j] = inside[skeleton.parents[j]]
    inside[joint] = False
    return [int(j) for j in np.flatnonzero(inside)]


def _best_match(candidates: list[int], stems: tuple[str, ...], skeleton: Skeleton) -> int | None:
    found = [(name_stem(skeleton.names[j], stems), j) for j in candidates]
    ranked = [(stems.index(stem), j) for stem, j in found if stem in stems]
    return min(ranked)[1] if ranked else None


def _resolve(skeleton: Skeleton, side: str, value: FootJoints | tuple[str, str | None] | str) -> FootJoints:
    if isinstance(value, FootJoints):
        return value
    heel_name, toe_name = (value, None) if isinstance(value, str) else value
    try:
        heel = skeleton.index(heel_name)
        toe = None if toe_name is None else skeleton.index(toe_name)
    except KeyError as exc:
        raise ContactError(f"{side} foot override: {exc.args[0]}") from None
    return FootJoints(heel, toe)


def find_feet(
    skeleton: Skeleton,
    overrides: Mapping[str, FootJoints | tuple[str, str | None] | str] | None = None,
) -> dict[str, FootJoints]:
    """The heel and toe joints of each foot, found by name.

    Parameters
    ----------
    skeleton : the joint hierarchy
    overrides : optional, per side ("left", "right"): a `FootJoints`, a heel joint name, or a
        (heel name, toe name or None) pair, used instead of the name search

    Returns
    -------
    dict with keys "left" and "right"

    Raises
    ------
    ContactError
        when a side has no joint whose name reads as a foot or ankle
    """
    overrides = dict(overrides or {})
    unknown = set(overrides) - set(SIDES)
    if unknown:
        raise ContactError(f"foot overrides must be keyed 'left'/'right', got {sorted(unknown)}")
    feet: dict[str, FootJoints] = {}
    for side in SIDES:
        if side in overrides:
            feet[side] = _resolve(skeleton, side, overrides[side])
            continue
        sided = [j for j in range(skeleton.n_joints) if joint_side(skeleton, j) == side]
        heel = _best_match(sided, HEEL_STEMS, skeleton)
        if heel is None:
            raise ContactError(
                f"no {side} foot joint found by name (looked for {', '.join(HEEL_STEMS)}) among "
                f"{', '.join(skeleton.names)}; pass overrides={{'{side}': (heel_name, toe_name)}}"
            )
        toe = _best_match(_descendants(skeleton, heel), TOE_STEMS, skeleton)
        feet[side] = FootJoints(heel, toe)
    return feet


def contact_intervals(mask: np.ndarray) -> list[tuple[int, int]]:
    """Runs of True in a (T,) bool mask as (start inclusive, end exclusive) frame pairs."""
    m = np.asarray(mask, dtype=bool)
    edges = np.flatnonzero(np.diff(np.concatenate(([False], m, [False])).astype(np.int8)))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def _hysteresis(enter: np.ndarray, stay: np.ndarray) -> np.ndarray:
    """True from each frame where ``enter`` holds until the first frame where ``stay`` fails.

    Vectorised: a frame is in contact when the last "enter" at or before it comes after the
    last "stay failed" at or before it. (``enter`` implies ``stay``.)
    """
    idx = np.arange(len(enter))
    last_enter = np.maximum.accumulate(np.where(enter, idx, -1))
    last_break = np.maximum.accumulate(np.where(~stay, idx, -1))
    return last_enter > last_break


def clean_mask(mask: np.ndarray, min_on: int, min_off: int) -> np.ndarray:
    """Close gaps shorter than ``min_off`` frames, then drop runs shorter than ``min_on``."""
    out = np.array(mask, dtype=bool)
    n = len(out)
    for a, b in contact_intervals(~out):
        if a > 0 and b < n and b - a < min_off:
            out[a:b] = True
    for a, b in contact_intervals(out):
        if b - a < min_on:
            out[a:b] = False
    return out


def point_speeds(points: np.ndarray, fps: float) -> np.ndarray:
    """Speed (m/s) of points (T, ..., 3) by central differences over about 1/15 s.

    The window is the same in seconds at every frame rate, so 120 fps capture noise does not
    read as motion.
    """
    n = len(points)
    # Past the clip's length a wider window changes nothing; clamped, an absurd frame rate
    # (1e300 fps) cannot overflow the index arithmetic.
    k = max(1, min(round(fps / 30.0), n))
    hi = np.minimum(np.arange(n) + k, n - 1)
    lo = np.maximum(np.arange(n) - k, 0)
    dt = np.maximum(hi - lo, 1) / fps
    return np.linalg.norm(points[hi] - points[lo], axis=-1) / dt.reshape(-1, *([1] * (points.ndim - 2)))


def floor_envelope(heights: np.ndarray, fps: float, window: float = 1.0) -> np.ndarray:
    """The height a point sits at when planted, per frame (metres): the lower envelope of
    ``heights`` (T,) or of the lowest of several points (T, K).

    A grey-scale opening (a running minimum, then a running maximum, over ``window``
    seconds) keeps slow changes of the floor (retargeted clips whose plants climb 7 cm over
    three seconds, a slope) and removes everything narrower than the window: swings, and
    flights of runs and jumps. Pool both feet so a clip in which one foot never lands still
    finds the floor.
    """
    h = np.asarray(heights, dtype=np.float64)
    return lower_envelope(h.min(axis=1) if h.ndim == 2 else h, fps, window)


def lower_envelope(lowest: np.ndarray, fps: float, window: float = 1.0) -> np.ndarray:
    """``floor_envelope`` of already-pooled heights, along axis 0: (T,) or (T, G) columns
    that are each their own floor (the foot clean-up does heels and toes in one call)."""
    from scipy.ndimage import maximum_filter1d, minimum_filter1d

    # A window of 2T + 1 frames already spans the whole clip from every frame (edges repeat),
    # so wider ones give the same result: clamped, a 1e-10 s frame time does not ask the
    # filters for a 1e10-frame buffer.
    size = max(1, min(round(window * fps), 2 * len(lowest) + 1)) | 1
    # A three-frame median first (edges repeated), so a single-frame capture glitch does not
    # dig a pit; in closed form, which is several times cheaper than a median filter call.
    padded = np.concatenate((lowest[:1], lowest, lowest[-1:]))
    a, b, c = padded[:-2], padded[1:-1], padded[2:]
    median = np.maximum(np.minimum(a, b), np.minimum(np.maximum(a, b), c))
    opened = minimum_filter1d(median, size, axis=0, mode="nearest")
    return maximum_filter1d(opened, size, axis=0, mode="nearest")


def ground_height(
    motion: Motion, *, feet: Mapping[str, FootJoints] | None = None, positions: np.ndarray | None = None
) -> float:
    """The floor's height for this clip (metres): the median planted height of its lowest foot point."""
    feet = find_feet(motion.skeleton) if feet is None else feet
    pos = forward_kinematics(motion) if positions is None else positions
    joints = [j for f in feet.values() for j in (f.heel, f.toe) if j is not None]
    return float(np.median(floor_envelope(pos[:, joints, 1], motion.fps)))


@dataclass(frozen=True)
class ContactThresholds:
    """Contact thresholds, metres above a point's planted height and metres per second.

    ``height_on`` / ``speed_on`` must both hold to enter a contact; it lasts while
    ``height_off`` / ``speed_off`` both hold. Runs shorter than ``min_duration`` seconds are
    dropped and gaps shorter than ``min_gap`` seconds closed. ``max_offset`` caps how far one
    foot's planted height may sit above the other's (`point_floors`).

    Why these values (measured on the shared clips): planted heels and toes move under
    0.1 m/s, swinging ones at 2-5 m/s, while a walking toe passes only 1-2 cm above its
    planted height mid-swing, so speed does the separating and the heights can be loose,
    which the iClone retargets need (their stance heels sink and rise by 5 cm). ``speed_off``
    sits well above the skating threshold (2.5 cm per 1/30 s = 0.75 m/s) so a sliding foot
    stays planted and is counted by `measurements.skating_ratio`.
    """

    height_on: float = 0.04
    height_off: float = 0.07
    speed_on: float = 0.5
    speed_off: float = 1.2
    min_duration: float = 0.05
    min_gap: float = 0.05
    max_offset: float = 0.05


def _point_contact(above: np.ndarray, speeds: np.ndarray, th: ContactThresholds, fps: float) -> np.ndarray:
    enter = (above < th.height_on) & (speeds < th.speed_on)
    stay = (above < th.height_off) & (speeds < th.speed_off)
    raw = _hysteresis(enter, stay)
    return clean_mask(raw, max(1, round(th.min_duration * fps)), max(1, round(th.min_gap * fps)))


def point_floors(
    points: np.ndarray, envelope: np.ndarray, speeds: np.ndarray, th: ContactThresholds
) -> np.ndarray:
    """Each point's own planted height per frame, shape (T, K): the pooled envelope (T,), or
    one envelope column per point (T, K), plus the point's offset from it while still.

    The two feet of a retargeted rig need not plant at one height (the ACCAD swagger's left
    toe rests 3 cm above its right toe). The offset is a low percentile of the point's height
    above the envelope over the frames it is still, capped at ``th.max_offset``, so a foot
    held up for half a clip is not taken to rest there.
    """
    env = envelope[:, None] if envelope.ndim == 1 else envelope
    above = points[:, :, 1] - env
    offsets = np.clip(percentile_where(above, speeds < th.speed_on, 10.0), 0.0, th.max_offset)
    return env + offsets


def percentile_where(values: np.ndarray, keep: np.ndarray, q: float) -> np.ndarray:
    """``np.percentile(values[keep[:, k], k], q)`` for every column k (linear method), 0 where
    a column keeps nothing; shape (K,). One sort instead of one percentile call per column."""
    count = keep.sum(axis=0)
    ordered = np.sort(np.where(keep, values, np.inf), axis=0)
    last = np.maximum(count - 1, 0)
    at = q / 100.0 * last
    lo = np.floor(at).astype(np.int64)
    hi = np.minimum(lo + 1, last)
    columns = np.arange(values.shape[1])
    low, high = ordered[lo, columns], ordered[hi, columns]
    # An empty column sorts to all inf: read it as 0 before any arithmetic.
    low = np.where(count > 0, low, 0.0)
    high = np.where(hi > lo, high, low)
    return low + (at - lo) * (high - low)


@dataclass(frozen=True, eq=False)
class FootPoint:
    """One heel or toe joint's track: ``joint``; ``height`` (T,), metres above its planted
    height; ``speed`` (T,), m/s; ``position`` (T, 3), metres, world."""

    joint: int
    height: np.ndarray
    speed: np.ndarray
    position: np.ndarray


def foot_points(
    motion: Motion,
    feet: Mapping[str, FootJoints],
    positions: np.ndarray,
    thresholds: ContactThresholds | None = None,
) -> dict[tuple[str, str], FootPoint]:
    """Heights above the floor and speeds of every heel and toe joint, keyed (side, "heel"/"toe").

    An ankle joint plants higher than a toe, so each kind gets its own floor envelope,
    pooled over both feet, plus each point's own offset (`point_floors`).
    """
    th = ContactThresholds() if thresholds is None else thresholds
    out: dict[tuple[str, str], FootPoint] = {}
    for kind in ("heel", "toe"):
        sides = [s for s in SIDES if getattr(feet[s], kind) is not None]
        if not sides:
            continue
        joints = [int(getattr(feet[s], kind)) for s in sides]
        points = positions[:, joints]
        speeds = point_speeds(points, motion.fps)
        floors = point_floors(points, floor_envelope(points[:, :, 1], motion.fps), speeds, th)
        for k, side in enumerate(sides):
            out[side, kind] = FootPoint(joints[k], points[:, k, 1] - floors[:, k], speeds[:, k], points[:, k])
    return out


def detect_contacts(
    motion: Motion,
    *,
    feet: Mapping[str, FootJoints] | None = None,
    thresholds: ContactThresholds | None = None,
    positions: np.ndarray | None = None,
) -> dict[str, FootContact]:
    """Heel and toe contact of each foot, per frame.

    Parameters
    ----------
    motion : the clip
    feet : the foot joints; found by name (`find_feet`) if omitted
    thresholds : contact thresholds; `ContactThresholds()` if omitted
    positions : array, shape (T, J, 3), metres, optional: the clip's forward kinematics, if
        the caller already has it

    Returns
    -------
    dict "left"/"right" -> `FootContact`
    """
    feet = find_feet(motion.skeleton) if feet is None else feet
    th = ContactThresholds() if thresholds is None else thresholds
    pos = forward_kinematics(motion) if positions is None else positions
    return contacts_from_points(foot_points(motion, feet, pos, th), motion.n_frames, motion.fps, th)


def contacts_from_points(
    points: Mapping[tuple[str, str], FootPoint], n_frames: int, fps: float, thresholds: ContactThresholds
) -> dict[str, FootContact]:
    """`detect_contacts` from already computed `foot_points` (to share them with measurements)."""
    none = np.zeros(n_frames, dtype=bool)
    out = {}
    for side in SIDES:
        masks = {}
        for kind in ("heel", "toe"):
            p = points.get((side, kind))
            masks[kind] = none if p is None else _point_contact(p.height, p.speed, thresholds, fps)
        out[side] = FootContact(heel=masks["heel"], toe=masks["toe"], planted=masks["heel"] | masks["toe"])
    return out
