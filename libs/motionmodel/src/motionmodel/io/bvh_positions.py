"""What a BVH file's position channels mean, and every joint's translation from them.

Real files disagree: the Bandai files' position channels replace the joint's OFFSET, the
iClone files' add to it (read the other way, the iClone character stands a metre under the
floor). The reader gathers all position channels at once, detects the convention from where
the feet land, and turns them into local translations, all as whole-array operations: a
Bandai file has 22 joints with position channels, and a numpy call per joint cost more than
the arithmetic.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionmodel.core.kinematics import point_heights
from motionmodel.core.skeleton import PositionMode
from motionmodel.io.bvh_layout import ChannelLayout

MODES: tuple[PositionMode, PositionMode] = ("replace", "add")
# Frames sampled, evenly over the clip, to detect the convention: the readings differ by a
# whole bone (about a metre for the iClone roots), so a few frames decide it, and the probe's
# FK costs in proportion.
_PROBE_FRAMES = 8


@dataclass(frozen=True)
class PositionChannels:
    """The position channels of every joint that has any, in file units.

    Attributes
    ----------
    joints : array, shape (P,), int, the joints in file order
    values : array, shape (T, P, 3), the channel values per axis, 0 where a joint has no
        channel for the axis
    given : array, shape (P, 3), bool, which axes have a channel; None when all do (the
        usual layout)
    """

    joints: np.ndarray
    values: np.ndarray
    given: np.ndarray | None

    def local(self, offsets: np.ndarray, mode: PositionMode, values: np.ndarray | None = None) -> np.ndarray:
        """The joints' local translations (T, P, 3) under ``mode``, from ``values`` (default
        all frames): the channels, or the OFFSET plus the channels; an axis without a channel
        keeps the OFFSET's value either way."""
        v = self.values if values is None else values
        base = offsets[self.joints]
        if mode == "add":
            return v + base
        return v if self.given is None else np.where(self.given, v, base)


def position_channels(values: np.ndarray, layout: ChannelLayout) -> PositionChannels:
    """Gather every position channel of ``values`` (T, C) in one copy."""
    index = layout.position_columns
    given = index >= 0
    gathered = values[:, np.where(given, index, 0)]
    if given.all():
        return PositionChannels(layout.position_joints, gathered, None)
    gathered[:, ~given] = 0.0
    return PositionChannels(layout.position_joints, gathered, given)


def _restates_offsets(offsets: np.ndarray, positions: PositionChannels) -> bool:
    """Whether some joint below the root has position channels that equal its nonzero
    OFFSET (on the axes given, to 0.1% of the bone) on every frame."""
    given = np.ones((len(positions.joints), 3), bool) if positions.given is None else positions.given
    base = offsets[positions.joints]
    candidates = np.flatnonzero((positions.joints != 0) & np.any((base != 0) & given, axis=1))
    if not len(candidates):
        return False
    deviation = np.abs(positions.values[:, candidates] - base[candidates])
    deviation[:, ~given[candidates]] = 0.0
    tolerance = 1e-3 * np.linalg.norm(base[candidates], axis=1)
    return bool(np.any(deviation.max(axis=(0, 2)) <= tolerance))


def _probe_frames(n_frames: int) -> list[int]:
    """Up to ``_PROBE_FRAMES`` frames spread evenly over the clip, first and last included:
    the frames of ``np.unique(np.linspace(0, n - 1, k).astype(int))`` (tested for every clip
    length to 3,000), in plain Python, where those two numpy calls cost tens of microseconds."""
    num = min(n_frames, _PROBE_FRAMES)
    if num <= 1:
        return [0]
    step = (n_frames - 1) / (num - 1)
    return sorted({int(i * step) for i in range(num - 1)} | {n_frames - 1})


def _quantile(values: list[float], q: float) -> float:
    """``np.quantile(values, q)`` (linear method, the same arithmetic) of a few numbers."""
    s = sorted(values)
    pos = q * (len(s) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(s) - 1)
    g = pos - lo
    a, b = s[lo], s[hi]
    return b - (b - a) * (1 - g) if g >= 0.5 else a + (b - a) * g


def detect_position_mode(
    parents: np.ndarray,
    offsets: np.ndarray,
    site_parents: list[int],
    site_offsets: np.ndarray,
    rotations: np.ndarray,
    positions: PositionChannels,
) -> PositionMode:
    """Pick the reading that puts the character's lowest point nearest the ground.

    The two readings differ only where a joint with position channels has a nonzero OFFSET.
    Each is scored by where the lowest joint or end site sits relative to y = 0, in units of
    the skeleton's height, over a sample of frames. Sinking under the floor costs three times
    what floating above it does: a climber may stand on a box, no one stands in the ground.
    "replace" wins unless "add" is clearly better: it is the common reading, and the one under
    which a file whose channels merely repeat their OFFSETs (Bandai) stays correct. Such a
    file is also recognised before any kinematics: a joint below the root whose position
    channels restate its nonzero OFFSET on every frame would, read as "add", have its bone
    doubled, so the file replaces.

    Parameters
    ----------
    parents, offsets : the hierarchy, OFFSETs in file units
    site_parents, site_offsets : the end sites
    rotations : array, shape (T, J, 4), every joint's local rotation
    """
    differs = np.any(offsets[positions.joints] != 0, axis=1)
    if not differs.any() or rotations.shape[0] == 0:
        return "replace"
    if _restates_offsets(offsets, positions):
        return "replace"
    frames = _probe_frames(rotations.shape[0])
    n = len(frames)
    sampled = positions.values[frames]
    local = {mode: np.repeat(offsets[None], n, axis=0) for mode in MODES}
    for mode in MODES:
        local[mode][:, positions.joints] = positions.local(offsets, mode, sampled)
    if positions.joints[differs].tolist() == [0]:
        # Only the root's reading differs, and the root has no parent: "add" moves every
        # point by the same vector, so one FK serves both readings.
        y = point_heights(parents, site_parents, site_offsets, local["replace"], rotations[frames])
        shift = float(local["add"][0, 0, 1] - local["replace"][0, 0, 1])
        low, high = y.min(axis=1).tolist(), y.max(axis=1).tolist()
        lows = {"replace": low, "add": [v + shift for v in low]}
        span = [h - v for h, v in zip(high, low, strict=True)]
        spans = {"replace": span, "add": span}
    else:
        # Both readings in one batch of frames: [replace frames..., add frames...].
        both = point_heights(
            parents,
            site_parents,
            site_offsets,
            np.concatenate([local["replace"], local["add"]]),
            np.concatenate([rotations[frames]] * 2),
        )
        low, high = both.min(axis=1).tolist(), both.max(axis=1).tolist()
        lows = {"replace": low[:n], "add": low[n:]}
        spans = {"replace": [h - v for h, v in zip(high[:n], low[:n], strict=True)]}
        spans["add"] = [h - v for h, v in zip(high[n:], low[n:], strict=True)]
    scores = {}
    for mode in MODES:
        lowest = _quantile(lows[mode], 0.1) / max(_quantile(spans[mode], 0.5), 1e-9)
        scores[mode] = 3.0 * max(-lowest, 0.0) + max(lowest, 0.0)
    return "add" if scores["add"] < 0.5 * scores["replace"] and scores["replace"] > 0.1 else "replace"
