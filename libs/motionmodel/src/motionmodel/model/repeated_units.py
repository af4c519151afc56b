"""One unit from a take that repeats its action without standing between (the pick-up's scoops).

The iClone pick-up (CMU 02_06) stands, then bends, scoops, rises and lifts its arm six times
over, and stands again only at the end: standing pose to standing pose it holds six grasps. A
unit of one grasp is the first repetition's opening (standing, down to its grasp, up to the
next near-still pose) joined to the last repetition's closing (from its near-still pose most
like that one, down to standing), root-aligned and cross-faded there, as a motion graph joins
two clips at matching poses. Both stretches are the capture's own frames; only the cross-fade
is made.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.ndimage import gaussian_filter1d

from motionmodel.analysis.contacts import find_feet
from motionmodel.analysis.semantic_keyframes import BodyTracks
from motionmodel.core.motion import Motion
from motionmodel.core.ops import concatenate, headings, transform_motion
from motionmodel.core.rotations import quat_rotate, quats_about_y
from motionmodel.errors import ModelError

SPLICE_SECONDS = 0.5
"""The cross-fade at the splice, where both sides are near still (the pick-up's fastest joint
at 0.11-0.13 m/s there). The pick-up unit's largest joint acceleration (``action_units`` on the
retargeted take): 19.0 m/s2 with 0.3 s, 15.7 with 0.5, 15.9 and 16.5
with 0.7 and 0.9 s, against the take's own 17.9; its p99 11.2-11.5 for all four (the take's
9.6: the unit is the take's densest stretch, the bend from standing and the rise)."""
JUMP_SIGMA_FRAMES = 1.0
"""The Gaussian (frames) the spliced unit's pelvis ground path is smoothed with (``without_jumps``)."""
STILLNESS_SECONDS = 0.2
"""Weight of the two frames' fastest-joint speeds (m/s) against their pose distance (m) when
choosing where to splice: a pose 2 cm closer is worth a joint 0.1 m/s slower."""


def splice_frames(motion: Motion, tracks: BodyTracks, first: range, last: range) -> tuple[int, int, float]:
    """The frames (a in ``first``, b in ``last``) whose poses are most alike and stillest, and
    the mean joint distance (m) between the two poses, each seen from its own pelvis and heading.
    """
    if len(first) == 0 or len(last) == 0:
        raise ModelError(f"take {motion.name!r}: no frames to splice between its repetitions")
    yaw = headings(motion)
    fa, fb = np.asarray(first), np.asarray(last)

    def local(frames: np.ndarray) -> np.ndarray:
        rel = tracks.positions[frames] - tracks.pelvis[frames][:, None]
        turn = quats_about_y(-yaw[frames])[:, None]
        return quat_rotate(np.broadcast_to(turn, (*rel.shape[:2], 4)), rel)

    pa, pb = local(fa), local(fb)
    distance = np.linalg.norm(pa[:, None] - pb[None], axis=-1).mean(axis=-1)
    cost = distance + STILLNESS_SECONDS * (tracks.max_speed[fa][:, None] + tracks.max_speed[fb][None])
    i, j = np.unravel_index(int(np.argmin(cost)), cost.shape)
    return int(fa[i]), int(fb[j]), float(distance[i, j])


def _feet_centre(motion: Motion, tracks: BodyTracks, frame: int) -> np.ndarray:
    """Ground point (3,) midway among both feet's heel and toe joints at ``frame``, metres."""
    joints = [j for f in find_feet(motion.skeleton).values() for j in (f.heel, f.toe) if j is not None]
    centre = tracks.positions[frame, joints].mean(axis=0)
    return np.array([centre[0], 0.0, centre[2]])


def on_the_same_feet(motion: Motion, tracks: BodyTracks, b: int, a: int) -> Motion:
    """``motion`` from frame ``b`` on, turned to face at ``b`` as the pelvis did at frame ``a``
    and moved so its feet's centre stands where it did at ``a``: at the splice the body
    moves over the planted feet, not the feet under it."""
    yaw = headings(motion)
    closing = motion[b:]
    return transform_motion(
        closing, float(yaw[a] - yaw[b]), _feet_centre(motion, tracks, b), _feet_centre(motion, tracks, a)
    )


def first_repetition(
    motion: Motion, tracks: BodyTracks, keys: list[int], start: int, end: int
) -> tuple[Motion, int]:
    """One repetition from a take that repeats its action: frames ``start`` (standing) through
    the first of ``keys`` on to the splice, then the last repetition's closing from its splice
    to ``end`` (standing), placed on the opening's feet and cross-faded.

    Parameters
    ----------
    keys : frames of the take's main keyframes (two or more, in order), e.g. its grasps
    start, end : the standing frames before the first and after the last of them

    Returns
    -------
    the spliced motion, and the frame of the first keyframe in it (``keys[0] - start``)
    """
    if len(keys) < 2:
        raise ModelError(f"take {motion.name!r} does not repeat its action")
    a, b, _ = splice_frames(motion, tracks, range(keys[0] + 1, keys[1]), range(keys[-1] + 1, end))
    fade = max(0, min(round(SPLICE_SECONDS * motion.fps), a - keys[0] - 1, end - b))
    opening = motion[start : a + 1]
    closing = on_the_same_feet(motion[: end + 1], tracks, b, a - fade)
    joined = concatenate(opening, closing, blend_frames=fade, align=False)
    return without_jumps(joined).with_arrays(name=motion.name), keys[0] - start


def without_jumps(motion: Motion) -> Motion:
    """``motion`` with its pelvis's ground path smoothed by a Gaussian of ``JUMP_SIGMA_FRAMES``.

    The iClone pick-up's pelvis jumps 2 cm sideways and back within two frames at 0.35 s,
    standing still, its height unchanged (76 and 66 m/s2 at 60 fps, where the take's p99 is
    32): a capture glitch that a unit starting standing there replays, and every joint with
    it. The bend itself moves the pelvis over a second, which a one-frame Gaussian leaves be.
    """
    p = motion.skeleton.pelvis
    path = motion.root_pos if p == 0 else motion.joint_translations.get(p)
    if path is None or len(path) < 3:
        return motion
    smooth = path.copy()
    smooth[:, [0, 2]] = gaussian_filter1d(path[:, [0, 2]], JUMP_SIGMA_FRAMES, axis=0, mode="nearest")
    if p == 0:
        return motion.with_arrays(root_pos=smooth)
    return motion.with_arrays(joint_translations={**motion.joint_translations, p: smooth})


def repetitions(motion: Motion, tracks: BodyTracks, keys: list[int], start: int, end: int) -> list[Motion]:
    """The take cut into its repetitions, at the stillest frame between each two ``keys``:
    what a unit of one repetition is compared with (``quality_reference``), since the peaks a
    2 s window of it holds are those of one repetition, not the 1% of a whole 18 s take.
    Each piece is named ``{take}#{k}``."""
    cuts = [start]
    for a, b in itertools.pairwise(keys):
        between = np.arange(a + 1, b)
        cuts.append(int(between[np.argmin(tracks.max_speed[between])]) if len(between) else a)
    cuts.append(end)
    return [
        motion[lo : hi + 1].with_arrays(name=f"{motion.name}#{k + 1}")
        for k, (lo, hi) in enumerate(itertools.pairwise(cuts))
    ]
