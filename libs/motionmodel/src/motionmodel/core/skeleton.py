"""Skeleton: the joint hierarchy, rest offsets and the BVH channel layout it was read with."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from motionmodel.errors import MotionShapeError

PositionMode = Literal["replace", "add"]
"""What a joint's position channels mean in its file: the joint's translation ("replace" the
OFFSET, as in the Bandai files) or a displacement from the OFFSET ("add", as in iClone)."""

ROTATION_CHANNELS = ("Xrotation", "Yrotation", "Zrotation")
POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")


@dataclass(frozen=True)
class EndSite:
    """A BVH End Site: a leaf point fixed to ``parent`` at ``offset`` (metres)."""

    parent: int
    offset: np.ndarray


@dataclass(frozen=True, eq=False)
class Skeleton:
    """A joint hierarchy in file order (every parent comes before its children).

    Attributes
    ----------
    names : joint names, file order
    parents : array, shape (J,), int, -1 for the root
    offsets : array, shape (J, 3), metres, each joint's rest translation in its parent's frame
    channels : per joint, the BVH channel names in file order (empty for none)
    end_sites : the leaf points, metres
    pelvis : index of the character's moving root: the joint that carries the body's
        translation (``Hips`` in the Bandai files, whose file root stays at the origin)
    unit : the length unit of the source file ("cm", "inch/0.45" for CMU, "m", ...)
    metres_per_unit : scale from file units to metres
    position_mode : what position channels meant in the source file
    file_offsets : array, shape (J, 3), metres, or None: the OFFSETs as the source file wrote
        them, where they differ from ``offsets`` (files whose constant position channels
        override their OFFSETs); kept so that writing reproduces the file
    """

    names: tuple[str, ...]
    parents: np.ndarray
    offsets: np.ndarray
    channels: tuple[tuple[str, ...], ...]
    end_sites: tuple[EndSite, ...] = ()
    pelvis: int = 0
    unit: str = "m"
    metres_per_unit: float = 1.0
    position_mode: PositionMode = "replace"
    file_offsets: np.ndarray | None = None
    _index: dict[str, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        n = len(self.names)
        parents = np.asarray(self.parents, dtype=np.int64)
        offsets = np.asarray(self.offsets, dtype=np.float64)
        if parents.shape != (n,):
            raise MotionShapeError(f"parents must be ({n},), got {parents.shape}")
        if offsets.shape != (n, 3):
            raise MotionShapeError(f"offsets must be ({n}, 3), got {offsets.shape}")
        if len(self.channels) != n:
            raise MotionShapeError(f"channels must list {n} joints, got {len(self.channels)}")
        if n == 0 or parents[0] != -1:
            raise MotionShapeError("the first joint must be the root (parent -1)")
        if np.any(parents[1:] < 0) or np.any(parents[1:] >= np.arange(1, n)):
            raise MotionShapeError("every parent must come before its child in file order")
        if not 0 <= self.pelvis < n:
            raise MotionShapeError(f"pelvis index {self.pelvis} out of range for {n} joints")
        parents.setflags(write=False)
        offsets.setflags(write=False)
        object.__setattr__(self, "parents", parents)
        object.__setattr__(self, "offsets", offsets)
        object.__setattr__(self, "_index", {name: i for i, name in enumerate(self.names)})

    @property
    def n_joints(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        """Index of the joint called ``name``; KeyError naming the joints if absent."""
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"no joint {name!r}; joints are {', '.join(self.names)}") from None

    def find(self, name: str) -> int | None:
        return self._index.get(name)

    def children(self, joint: int) -> list[int]:
        return [int(j) for j in np.flatnonzero(self.parents == joint)]

    def depths(self) -> np.ndarray:
        """Depth of each joint (root 0)."""
        d = np.zeros(self.n_joints, dtype=np.int64)
        for j in range(1, self.n_joints):
            d[j] = d[self.parents[j]] + 1
        return d

    def rotation_order(self, joint: int) -> str | None:
        """The joint's Euler order from its channels ("ZXY"), or None without rotations."""
        order = "".join(c[0] for c in self.channels[joint] if c in ROTATION_CHANNELS)
        return order or None

    def has_position_channels(self, joint: int) -> bool:
        return any(c in POSITION_CHANNELS for c in self.channels[joint])

    def rest_positions(self) -> np.ndarray:
        """Global joint positions of the rest pose (cumulative offsets), shape (J, 3), metres."""
        pos = np.zeros((self.n_joints, 3))
        pos[0] = self.offsets[0]
        for j in range(1, self.n_joints):
            pos[j] = pos[self.parents[j]] + self.offsets[j]
        return pos

    def same_topology(self, other: Skeleton) -> bool:
        """Same joint names and parents (offsets may differ slightly between takes)."""
        return self.names == other.names and np.array_equal(self.parents, other.parents)

    def with_changes(self, **changes: object) -> Skeleton:
        """A copy with some fields replaced."""
        fields = {
            "names": self.names,
            "parents": self.parents,
            "offsets": self.offsets,
            "channels": self.channels,
            "end_sites": self.end_sites,
            "pelvis": self.pelvis,
            "unit": self.unit,
            "metres_per_unit": self.metres_per_unit,
            "position_mode": self.position_mode,
            "file_offsets": self.file_offsets,
        }
        fields.update(changes)
        return Skeleton(**fields)  # type: ignore[arg-type]


def skeleton_from_parents(
    names: Sequence[str],
    parents: Sequence[int],
    offsets: np.ndarray,
    *,
    rotation_order: str = "ZXY",
    pelvis: int = 0,
) -> Skeleton:
    """A skeleton with the usual BVH channels: 6 on the root, 3 rotations elsewhere."""
    rot = tuple(f"{a}rotation" for a in rotation_order)
    channels = tuple((POSITION_CHANNELS + rot) if i == 0 else rot for i in range(len(names)))
    return Skeleton(tuple(names), np.asarray(parents), np.asarray(offsets, float), channels, pelvis=pelvis)
