"""Motion: one character's animation as a struct of arrays; Scene: K characters on one time axis."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from motionmodel.core.framerate import same_rate
from motionmodel.core.rotations import make_continuous
from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import MotionShapeError


@dataclass(eq=False)
class Motion:
    """One character's motion.

    Attributes
    ----------
    skeleton : the joint hierarchy
    fps : frames per second
    root_pos : array, shape (T, 3), metres: the file root's translation per frame
    rotations : array, shape (T, J, 4), unit quaternions (x, y, z, w), local to each parent,
        continuous in time (no q / -q jumps)
    joint_translations : joint index -> array (T, 3), metres: per-frame local translations of
        joints below the root that move (the Bandai ``Hips``). Joints not listed sit at their
        rest offset.
    name : free text, usually the source file's stem
    source_euler : array, shape (T, J, 3), degrees, or None: each joint's rotation channels
        as its file held them (in the joint's own channel order). Euler angles are ambiguous
        (two branches, any number of turns) and files differ in which they write; keeping the
        read values lets an unchanged motion be written back exactly. Writers use a frame's
        values only where they still match ``rotations``, so edits never write stale angles.
    """

    skeleton: Skeleton
    fps: float
    root_pos: np.ndarray
    rotations: np.ndarray
    joint_translations: Mapping[int, np.ndarray] = field(default_factory=dict)
    name: str = ""
    source_euler: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.root_pos = np.asarray(self.root_pos, dtype=np.float64)
        self.rotations = np.asarray(self.rotations, dtype=np.float64)
        n, j = self.root_pos.shape[0] if self.root_pos.ndim == 2 else -1, self.skeleton.n_joints
        if self.root_pos.ndim != 2 or self.root_pos.shape[1] != 3:
            raise MotionShapeError(f"root_pos must be (T, 3), got {self.root_pos.shape}")
        if self.rotations.shape != (n, j, 4):
            raise MotionShapeError(f"rotations must be ({n}, {j}, 4), got {self.rotations.shape}")
        if not (np.isfinite(self.fps) and self.fps > 0):
            raise MotionShapeError(f"fps must be a positive number, got {self.fps}")
        translations = {}
        for joint, values in self.joint_translations.items():
            arr = np.asarray(values, dtype=np.float64)
            if not 0 < joint < j:
                raise MotionShapeError(f"joint_translations key {joint} is not a non-root joint index")
            if arr.shape != (n, 3):
                raise MotionShapeError(f"joint_translations[{joint}] must be ({n}, 3), got {arr.shape}")
            translations[int(joint)] = arr
        self.joint_translations = translations
        if self.source_euler is not None and self.source_euler.shape != (n, j, 3):
            raise MotionShapeError(f"source_euler must be ({n}, {j}, 3), got {self.source_euler.shape}")

    # -- sizes ---------------------------------------------------------------------------
    @property
    def n_frames(self) -> int:
        return int(self.root_pos.shape[0])

    @property
    def n_joints(self) -> int:
        return self.skeleton.n_joints

    @property
    def duration(self) -> float:
        """Seconds from the first to the last frame."""
        return max(self.n_frames - 1, 0) / self.fps

    @property
    def frame_time(self) -> float:
        return 1.0 / self.fps

    # -- derived arrays ------------------------------------------------------------------
    def local_translations(self) -> np.ndarray:
        """Every joint's local translation per frame, shape (T, J, 3), metres."""
        t = np.broadcast_to(self.skeleton.offsets, (self.n_frames, self.n_joints, 3)).copy()
        t[:, 0] = self.root_pos
        for joint, values in self.joint_translations.items():
            t[:, joint] = values
        return t

    def pelvis_local_translation(self) -> np.ndarray:
        """The moving root's local translation per frame, shape (T, 3)."""
        p = self.skeleton.pelvis
        if p == 0:
            return self.root_pos
        if p in self.joint_translations:
            return self.joint_translations[p]
        return np.broadcast_to(self.skeleton.offsets[p], (self.n_frames, 3))

    # -- copies --------------------------------------------------------------------------
    def map_frames(self, fn: Callable[[np.ndarray], np.ndarray], *, fps: float | None = None) -> Motion:
        """A new motion whose per-frame arrays are ``fn(array)`` (fn acts on axis 0)."""
        return Motion(
            self.skeleton,
            self.fps if fps is None else fps,
            fn(self.root_pos),
            fn(self.rotations),
            {j: fn(v) for j, v in self.joint_translations.items()},
            self.name,
            None if self.source_euler is None else fn(self.source_euler),
        )

    def copy(self) -> Motion:
        return self.map_frames(np.copy)

    def with_arrays(
        self,
        *,
        root_pos: np.ndarray | None = None,
        rotations: np.ndarray | None = None,
        joint_translations: Mapping[int, np.ndarray] | None = None,
        fps: float | None = None,
        skeleton: Skeleton | None = None,
        name: str | None = None,
    ) -> Motion:
        return Motion(
            self.skeleton if skeleton is None else skeleton,
            self.fps if fps is None else fps,
            self.root_pos if root_pos is None else root_pos,
            self.rotations if rotations is None else rotations,
            self.joint_translations if joint_translations is None else joint_translations,
            self.name if name is None else name,
            self.source_euler if fps is None and skeleton is None else None,
        )

    def made_continuous(self) -> Motion:
        """The same motion with q / -q flips removed along time."""
        return self.with_arrays(rotations=make_continuous(self.rotations, axis=0))

    def __getitem__(self, frames: slice) -> Motion:
        """Frames ``frames`` (a slice) as a new motion."""
        if not isinstance(frames, slice):
            raise TypeError("index a Motion with a slice of frames")
        return self.map_frames(lambda a: a[frames].copy())

    def __repr__(self) -> str:
        return f"Motion(name={self.name!r}, frames={self.n_frames}, joints={self.n_joints}, fps={self.fps:g})"


@dataclass(eq=False)
class Scene:
    """K characters on one time axis (a multi-character clip). Character 0 is the anchor.

    Every motion shares the scene's fps and frame count; roots stay in one world frame.
    """

    motions: list[Motion]
    names: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        if not self.motions:
            raise MotionShapeError("a scene needs at least one character")
        fps, n = self.motions[0].fps, self.motions[0].n_frames
        for k, m in enumerate(self.motions):
            if not same_rate(m.fps, fps):
                raise MotionShapeError(f"character {k} runs at {m.fps:g} fps, the scene at {fps:g}")
            if m.n_frames != n:
                raise MotionShapeError(f"character {k} has {m.n_frames} frames, the scene {n}")
        if not self.names:
            self.names = [m.name or f"character_{k + 1}" for k, m in enumerate(self.motions)]
        if len(self.names) != len(self.motions):
            raise MotionShapeError("names must have one entry per character")
        if len(set(self.names)) != len(self.names):
            raise MotionShapeError(f"character names must be unique, got {self.names}")

    @property
    def fps(self) -> float:
        return self.motions[0].fps

    @property
    def n_frames(self) -> int:
        return self.motions[0].n_frames

    @property
    def n_characters(self) -> int:
        return len(self.motions)

    @classmethod
    def of(cls, motions: Sequence[Motion], names: Sequence[str] | None = None) -> Scene:
        return cls(list(motions), list(names) if names else [])

    @classmethod
    def held(cls, motions: Sequence[Motion], names: Sequence[str] | None = None) -> Scene:
        """Motions of different lengths on one time axis: the shorter hold their last pose."""
        n = max((m.n_frames for m in motions), default=0)

        def hold(m: Motion) -> Motion:
            extra = n - m.n_frames
            if extra <= 0:
                return m
            return m.map_frames(lambda a: np.concatenate([a, np.repeat(a[-1:], extra, axis=0)]))

        return cls.of([hold(m) for m in motions], names)
