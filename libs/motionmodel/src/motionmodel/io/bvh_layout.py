"""Where each joint's channels sit in a BVH MOTION row, worked out once per channel layout.

Every file of one rig has the same layout (all 49 Bandai walks, every iClone clip), and
working it out is Python work per joint: 0.2 ms of each read of a 100-joint iClone clip,
half as much as converting its 20,800 rotations. The reader asks :func:`channel_layout` for
the plan, cached by the layout itself (the tuple of each joint's channel names), as forward
kinematics' callers reuse a skeleton's arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from motionmodel.core.skeleton import POSITION_CHANNELS, ROTATION_CHANNELS


@dataclass(frozen=True)
class EulerGroup:
    """Joints whose three rotation channels share one Euler order.

    ``columns`` (n, 3) are their angles' columns in channel order; ``stride`` is
    ``(first column, step)`` when the triples are evenly spaced (every common layout), so that
    the angles are a strided view of the MOTION values instead of a copy.
    """

    order: str
    joints: np.ndarray
    columns: np.ndarray
    stride: tuple[int, int] | None

    def angles(self, values: np.ndarray) -> np.ndarray:
        """The group's angles (T, n, 3), degrees, from ``values`` (T, C): a view when regular."""
        if self.stride is None:
            return values[:, self.columns]
        first, step = self.stride
        item = values.strides[1]
        return np.lib.stride_tricks.as_strided(
            values[:, first:],
            shape=(len(values), len(self.joints), 3),
            strides=(values.strides[0], step * item, item),
            writeable=False,
        )


@dataclass(frozen=True)
class ChannelLayout:
    """The plan for one layout.

    Attributes
    ----------
    euler : the joints with three rotation channels, one group per Euler order
    partial : (joint, axes, columns) of each joint with one or two rotation channels
    position_joints : array (P,), the joints with position channels
    position_columns : array (P, 3), each axis's column, -1 where the joint has none
    """

    euler: tuple[EulerGroup, ...]
    partial: tuple[tuple[int, str, tuple[int, ...]], ...]
    position_joints: np.ndarray
    position_columns: np.ndarray


def _read_only(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)  # shared through the cache
    return array


def _stride(columns: np.ndarray) -> tuple[int, int] | None:
    first = int(columns[0, 0])
    step = int(columns[1, 0] - columns[0, 0]) if len(columns) > 1 else 3
    expected = first + step * np.arange(len(columns))[:, None] + np.arange(3)
    return (first, step) if step >= 3 and np.array_equal(columns, expected) else None


@lru_cache(maxsize=64)
def channel_layout(channels: tuple[tuple[str, ...], ...]) -> ChannelLayout:
    euler: dict[str, tuple[list[int], list[list[int]]]] = {}
    partial = []
    position_joints: list[int] = []
    position_columns: list[list[int]] = []
    col = 0
    for j, chans in enumerate(channels):
        rotation = [(col + i, c[0]) for i, c in enumerate(chans) if c in ROTATION_CHANNELS]
        axes = "".join(axis for _, axis in rotation)
        if len(rotation) == 3:
            joints, columns = euler.setdefault(axes, ([], []))
            joints.append(j)
            columns.append([c for c, _ in rotation])
        elif rotation:
            partial.append((j, axes, tuple(c for c, _ in rotation)))
        if any(c in POSITION_CHANNELS for c in chans):
            position_joints.append(j)
            position_columns.append([col + chans.index(a) if a in chans else -1 for a in POSITION_CHANNELS])
        col += len(chans)
    groups = []
    for order, (joints, columns) in euler.items():
        cols = np.asarray(columns, dtype=np.intp)
        groups.append(
            EulerGroup(order, _read_only(np.asarray(joints, dtype=np.intp)), _read_only(cols), _stride(cols))
        )
    return ChannelLayout(
        tuple(groups),
        tuple(partial),
        _read_only(np.asarray(position_joints, dtype=np.intp)),
        _read_only(np.asarray(position_columns, dtype=np.intp).reshape(-1, 3)),
    )
