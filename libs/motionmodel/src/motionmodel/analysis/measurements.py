"""Gait and quality measurements of a clip: speed, stride, cadence, arm swing, turn, skating.

One forward-kinematics pass feeds everything: measuring the 2752-frame CMU 01_01 takes about
11 ms on one core.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass

import numpy as np

from motionmodel.analysis.contacts import (
    SIDES,
    ContactThresholds,
    FootContact,
    FootJoints,
    FootPoint,
    contacts_from_points,
    detect_contacts,
    find_feet,
    foot_points,
    name_stem,
)
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.core.kinematics import forward_kinematics_full
from motionmodel.core.motion import Motion
from motionmodel.core.ops import joint_side, pelvis_forward_axis
from motionmodel.core.rotations import heading_angles
from motionmodel.core.skeleton import Skeleton

# Skating (the usual definition in motion-synthesis papers): a foot within SKATE_HEIGHT of
# the floor that slides more than SKATE_STEP in one frame step of 1/30 s (see skating_ratio).
SKATE_HEIGHT = 0.05
SKATE_STEP = 0.025
SKATE_FPS = 30.0

_ELBOW_STEMS = ("forearm", "lowerarm", "elbow", "radius")


@dataclass(frozen=True)
class Measurements:
    """What `measure` reports about a clip. NaN where a quantity is undefined (no steps).

    Attributes
    ----------
    frames, fps, duration_s : size and length (seconds from first to last frame)
    speed_mps : ground distance over time across whole gait cycles (m/s), what a user means
        by "walk at 1.2 m/s": the pelvis's ground displacement from each landing of a foot to
        its next, summed, over the time from the first such landing to the last
        (`cycle_speed`); without two landings of one foot, the pelvis's ground path with its
        sway averaged out over one second, over the duration
    median_speed_mps : the median over frames of the pelvis's ground-plane speed (m/s), the
        figure SOURCES.md lists (within 0.7% on all 49 Bandai walks); a pelvis that hitches
        every step can meet it while covering more or less ground
    mean_speed_mps : ground-plane path length of the pelvis, sway included, over the duration
        (m/s); it overshoots ``speed_mps`` (by up to 8% on the Bandai walks)
    distance_m : that path length (m)
    step_count : foot landings (`keyframes.foot_plants`)
    stride_length_m : median distance between successive footprints of the same foot (m)
    cadence_spm : steps per minute between the first and the last landing
    arm_swing_deg : forward-backward swing of the upper arms in the body's sagittal plane,
        peak to peak (5th to 95th percentile), mean of both arms (degrees)
    turn_angle_deg : heading change from the first to the last half second, positive = left
        (counter-clockwise seen from above) (degrees)
    root_height_range_m : highest minus lowest pelvis height (m)
    skating_ratio : share of frame steps in which a foot slides (see `skating_ratio`)
    """

    frames: int
    fps: float
    duration_s: float
    speed_mps: float
    median_speed_mps: float
    mean_speed_mps: float
    distance_m: float
    step_count: int
    stride_length_m: float
    cadence_spm: float
    arm_swing_deg: float
    turn_angle_deg: float
    root_height_range_m: float
    skating_ratio: float

    def to_dict(self) -> dict[str, float | int]:
        return asdict(self)


def planar_speeds(path: np.ndarray, fps: float) -> np.ndarray:
    """Per-step ground-plane speeds (T-1,), m/s, of a path (T, 3)."""
    return np.linalg.norm(np.diff(path[:, [0, 2]], axis=0), axis=1) * fps


def smoothed_path_length(track: np.ndarray, fps: float, window: float = 1.0) -> float:
    """Length (m) of a ground track (T, 2) with its sway averaged out over ``window`` seconds
    (a moving mean), joined to the track's true end points."""
    w = min(len(track), max(1, round(window * fps)))
    if len(track) < 2:
        return 0.0
    if w <= 1:
        return float(np.linalg.norm(np.diff(track, axis=0), axis=1).sum())
    c = np.cumsum(np.vstack((np.zeros((1, 2)), track)), axis=0)
    smooth = (c[w:] - c[:-w]) / w
    inner = float(np.linalg.norm(np.diff(smooth, axis=0), axis=1).sum())
    return inner + float(np.linalg.norm(smooth[0] - track[0]) + np.linalg.norm(track[-1] - smooth[-1]))


def cycle_speed(path: np.ndarray, fps: float, landings: list[tuple[int, str]]) -> float:
    """Ground distance over time across whole gait cycles (m/s).

    Parameters
    ----------
    path : array (T, 3), metres, the pelvis's world positions
    landings : (frame, side) of every foot landing (`keyframes.foot_plants`)

    Per side with two landings or more, the pelvis's ground displacement from each landing to
    the next of the same foot (one cycle, so the sway cancels), summed, over the time from the
    first to the last; the side spanning more time counts. Without, the sway-averaged path
    length over the whole duration (`smoothed_path_length`).
    """
    best: tuple[float, float] | None = None
    for side in SIDES:
        frames = [f for f, s in landings if s == side]
        if len(frames) < 2:
            continue
        ground = path[frames][:, [0, 2]]
        span = (frames[-1] - frames[0]) / fps
        distance = float(np.linalg.norm(np.diff(ground, axis=0), axis=1).sum())
        if best is None or span > best[0]:
            best = (span, distance)
    if best is not None and best[0] > 0:
        return best[1] / best[0]
    duration = (len(path) - 1) / fps
    return smoothed_path_length(path[:, [0, 2]], fps) / duration if duration > 0 else 0.0


def skating_from_points(
    points: Mapping[tuple[str, str], FootPoint], contacts: Mapping[str, FootContact], fps: float
) -> float:
    n = contacts[SIDES[0]].planted.shape[0]
    if n < 2:
        return 0.0
    skating = np.zeros(n - 1, dtype=bool)
    scale = fps / SKATE_FPS  # one frame's displacement, in 1/30 s frame steps
    for side in SIDES:
        for kind in ("heel", "toe"):
            p = points.get((side, kind))
            if p is None:
                continue
            # The point itself must be down: a heel turning about a planted toe is not sliding.
            contact = getattr(contacts[side], kind)
            down = contact[1:] & contact[:-1]
            step = np.linalg.norm(np.diff(p.position[:, [0, 2]], axis=0), axis=1) * scale
            low = np.maximum(p.height[1:], p.height[:-1]) < SKATE_HEIGHT
            skating |= down & low & (step > SKATE_STEP)
    return float(skating.mean())


def skating_ratio(
    motion: Motion,
    *,
    feet: Mapping[str, FootJoints] | None = None,
    contacts: Mapping[str, FootContact] | None = None,
) -> float:
    """Share of frame steps in which a foot on the ground slides.

    A step t -> t+1 skates when a heel or toe joint is in contact at both frames
    (`detect_contacts`), within 5 cm of its planted height, and moves more than 2.5 cm along
    the ground, the displacement scaled to a 1/30 s step (times fps / 30) so clips at 30 and
    120 fps compare.

    Whether a point is down comes from the contact detector, not from height alone: a walking
    toe passes 1-2 cm above its planted height mid-swing at 3-4 m/s, and a height test alone
    would call 40% of every real walk skating; counting any low point of a planted foot, the
    heel turning about the planted toe at push-off would count (mean 1.3%, up to 10% of the
    Bandai walks' frames). The price: a point sliding
    faster than the detector's stay speed (1.2 m/s) reads as lifted, so gross sliding is
    under-counted.
    """
    feet = find_feet(motion.skeleton) if feet is None else feet
    pos, _ = forward_kinematics_full(motion)
    contacts = detect_contacts(motion, feet=feet, positions=pos) if contacts is None else contacts
    return skating_from_points(foot_points(motion, feet, pos), contacts, motion.fps)


def _stride_length(contacts: Mapping[str, FootContact], points: Mapping[tuple[str, str], FootPoint]) -> float:
    strides = []
    for side in SIDES:
        frames = [f for f, s in foot_plants(contacts) if s == side]
        where = points[side, "heel"].position[frames][:, [0, 2]]
        strides += list(np.linalg.norm(np.diff(where, axis=0), axis=1))
    return float(np.median(strides)) if strides else math.nan


def _cadence(contacts: Mapping[str, FootContact], fps: float) -> float:
    frames = [f for f, _ in foot_plants(contacts)]
    if len(frames) < 2 or frames[-1] == frames[0]:
        return math.nan
    return (len(frames) - 1) / ((frames[-1] - frames[0]) / fps) * 60.0


def arm_joints(skeleton: Skeleton) -> dict[str, tuple[int, int]]:
    """Per side, (upper-arm joint, elbow joint): the elbow found by name (forearm, lowerarm,
    elbow, radius), the upper arm as its parent. Sides without one are left out."""
    out: dict[str, tuple[int, int]] = {}
    for j, name in enumerate(skeleton.names):
        side = joint_side(skeleton, j)
        if side is not None and side not in out and name_stem(name, _ELBOW_STEMS) in _ELBOW_STEMS:
            out[side] = (int(skeleton.parents[j]), j)
    return out


def _arm_swing(skeleton: Skeleton, positions: np.ndarray, heading: np.ndarray) -> float:
    arms = arm_joints(skeleton)
    if not arms:
        return math.nan
    forward = np.stack([np.sin(heading), np.cos(heading)], axis=1)
    swings = []
    for shoulder, elbow in arms.values():
        v = positions[:, elbow] - positions[:, shoulder]
        ahead = np.sum(v[:, [0, 2]] * forward, axis=1)
        angle = np.degrees(np.arctan2(ahead, -v[:, 1]))
        lo, hi = np.percentile(angle, [5.0, 95.0])
        swings.append(hi - lo)
    return float(np.mean(swings))


def _turn_angle(heading: np.ndarray, fps: float) -> float:
    h = np.unwrap(heading)
    w = max(1, min(round(0.5 * fps), len(h) // 3))
    return float(np.degrees(np.mean(h[-w:]) - np.mean(h[:w])))


def measure(
    motion: Motion,
    *,
    feet: Mapping[str, FootJoints] | None = None,
    contacts: Mapping[str, FootContact] | None = None,
    kinematics: tuple[np.ndarray, np.ndarray] | None = None,
) -> Measurements:
    """Speed, steps, stride, cadence, arm swing, turn, root height range and skating of a clip.

    Parameters
    ----------
    motion : the clip
    feet : foot joints (`contacts.find_feet` if omitted)
    contacts : foot contacts (`contacts.detect_contacts` if omitted)
    kinematics : (positions (T, J, 3), orientations (T, J, 4)) from `forward_kinematics_full`,
        if the caller already has them
    """
    feet = find_feet(motion.skeleton) if feet is None else feet
    positions, orientations = forward_kinematics_full(motion) if kinematics is None else kinematics
    points = foot_points(motion, feet, positions)
    if contacts is None:
        contacts = contacts_from_points(points, motion.n_frames, motion.fps, ContactThresholds())
    pelvis = motion.skeleton.pelvis
    path = positions[:, pelvis]
    axis = pelvis_forward_axis(motion, positions=positions, orientations=orientations)
    heading = heading_angles(orientations[:, pelvis], axis)
    speeds = planar_speeds(path, motion.fps)
    distance = float(speeds.sum() / motion.fps)
    return Measurements(
        frames=motion.n_frames,
        fps=float(motion.fps),
        duration_s=motion.duration,
        speed_mps=cycle_speed(path, motion.fps, foot_plants(contacts)),
        median_speed_mps=float(np.median(speeds)) if speeds.size else 0.0,
        mean_speed_mps=distance / motion.duration if motion.duration > 0 else 0.0,
        distance_m=distance,
        step_count=len(foot_plants(contacts)),
        stride_length_m=_stride_length(contacts, points),
        cadence_spm=_cadence(contacts, motion.fps),
        arm_swing_deg=_arm_swing(motion.skeleton, positions, heading),
        turn_angle_deg=_turn_angle(heading, motion.fps),
        root_height_range_m=float(np.ptp(path[:, 1])),
        skating_ratio=skating_from_points(points, contacts, motion.fps),
    )
