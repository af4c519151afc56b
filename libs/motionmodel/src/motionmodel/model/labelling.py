"""Semi-automatic keyframe labelling (METHOD.md section 3): a user labels a few exemplar clips,
the keyframes of the others are found with the Lee et al. (2002) frame distance.

For every label, each clip frame's distance to the nearest labelled exemplar frame of that
label is computed; the label is placed at the local minima of that distance that are close
enough, closeness judged against how far the exemplars' own instances of the label lie from
one another, or that stand out clearly below the clip's typical distance (a clip of another
style sits farther from the exemplars everywhere, but its instances are still the dips).

Lee et al. weight joints; ``joints`` restricts the distance to the ones a label is about (the
right arm for a wave): across styles the whole body differs more than the phase of a wave.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
from scipy.signal import find_peaks

from motionmodel.analysis.features import DEFAULT_NU, PoseFeatures, frame_distance_matrix, pose_features
from motionmodel.analysis.keyframes import Keyframe
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError

ACCEPT_FACTOR = 3.0
"""A clip frame takes a label when its distance is within this many times the largest distance
between an exemplar instance of the label and its nearest other instance."""
PROMINENCE = 0.5
"""A dip below the clip's median distance counts when it is at least this many times as deep as
the median stands above the clip's 5th percentile (a rest pose at the start of a take makes
the upper range useless as a scale)."""
MIN_GAP_S = 0.3
"""Two instances of one label closer than this (seconds) are one, when the exemplars do not
show a spacing of their own."""


def _label_frames(exemplars: Sequence[tuple[Motion, Sequence[Keyframe]]]) -> dict[str, list[tuple[int, int]]]:
    """label -> [(exemplar index, frame)]."""
    out: dict[str, list[tuple[int, int]]] = {}
    for i, (motion, keys) in enumerate(exemplars):
        for k in keys:
            if not 0 <= k.frame < motion.n_frames:
                raise ModelError(
                    f"exemplar {motion.name or i!r}: keyframe {k.label!r} at frame {k.frame} is outside "
                    f"0..{motion.n_frames - 1}"
                )
            out.setdefault(k.label, []).append((i, k.frame))
    return out


def propagate_keyframes(
    exemplars: Sequence[tuple[Motion, Sequence[Keyframe]]],
    clip: Motion,
    *,
    nu: float = DEFAULT_NU,
    accept: float = ACCEPT_FACTOR,
    joints: Sequence[str] | None = None,
) -> list[Keyframe]:
    """Keyframes of ``clip`` found from labelled exemplars.

    Parameters
    ----------
    exemplars : (motion, its labelled keyframes) pairs, the motions on the clip's skeleton
    clip : the clip to label
    nu : seconds squared, velocity weight of the frame distance
    accept : see ``ACCEPT_FACTOR``
    joints : names of the joints whose rotations the distance compares (default: all, with the
        root terms); e.g. ("Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R") for a wave

    Returns
    -------
    list of Keyframe sorted by frame

    Raises
    ------
    ModelError
        no exemplar keyframes, a keyframe outside its clip, or a different skeleton
    """
    if not exemplars or not any(keys for _, keys in exemplars):
        raise ModelError("need at least one exemplar with labelled keyframes")
    for motion, _ in exemplars:
        if not motion.skeleton.same_topology(clip.skeleton):
            raise ModelError(
                f"exemplar {motion.name!r} has a different skeleton ({motion.n_joints} joints) from "
                f"{clip.name!r} ({clip.n_joints}); label clips of one skeleton"
            )
    by_label = _label_frames(exemplars)
    first = pose_features(exemplars[0][0])
    ref = first.reference_rotations
    feats: list[PoseFeatures] = [first] + [
        pose_features(m, reference_rotations=ref) for m, _ in exemplars[1:]
    ]
    target = pose_features(clip, reference_rotations=ref)
    if joints is not None:
        missing = [j for j in joints if clip.skeleton.find(j) is None]
        if missing:
            raise ModelError(f"no joints {missing} in this skeleton; it has {', '.join(clip.skeleton.names)}")
        keep = set(joints)
        feats = [_only(f, keep) for f in feats]
        target = _only(target, keep)
    to_clip = [frame_distance_matrix(f, target, nu=nu) for f in feats]
    out: list[Keyframe] = []
    for label, frames in by_label.items():
        d = np.min([to_clip[i][f] for i, f in frames], axis=0)
        # How far apart the exemplars' own instances of this label are: the tolerance.
        spread = 0.0
        gaps = []
        if len(frames) > 1:
            for a, (i, f) in enumerate(frames):
                others = [
                    frame_distance_matrix(feats[i], feats[j], nu=nu)[f, g]
                    for b, (j, g) in enumerate(frames)
                    if b != a
                ]
                spread = max(spread, min(others))
            for i in {i for i, _ in frames}:
                mine = sorted(f for j, f in frames if j == i)
                gaps += list(np.diff(mine))
        if spread <= 0.0:
            spread = float(np.percentile(d, 5.0))
        min_gap = int(0.5 * np.median(gaps)) if gaps else round(MIN_GAP_S * clip.fps)
        lo, mid = np.percentile(d, [5.0, 50.0])
        peaks, props = find_peaks(-d, distance=max(1, min_gap), prominence=0.0)
        close = d[peaks] <= accept * spread
        dips = (d[peaks] <= mid) & (props["prominences"] >= PROMINENCE * (mid - lo))
        peaks = peaks[close | dips]
        # find_peaks skips the ends; a clip may open or close on a keyframe.
        for end in (0, clip.n_frames - 1):
            if d[end] <= accept * spread and all(abs(end - p) >= min_gap for p in peaks):
                peaks = np.append(peaks, end)
        out += [Keyframe(int(p), label) for p in peaks]
    return sorted(out)


def _only(features: PoseFeatures, joints: set[str]) -> PoseFeatures:
    """The features with every column but the named joints' rotations weighted zero."""
    weights = np.array(
        [
            w if label.split(".")[0] in joints else 0.0
            for label, w in zip(features.labels, features.weights, strict=True)
        ]
    )
    return dataclasses.replace(features, weights=weights)
