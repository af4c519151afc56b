"""Uploaded bytes -> a parsed motion inside sanity bounds: the one check the API and worker share.

A parser accepts any well-formed file; a service must also refuse the well-formed absurd ones
(a frame time of 1e-10 s, a 5,000-deep skeleton, a 1.8e197 m bone) before they are stored,
because every later step (contacts, previews, GLB and BVH export) trusts them. The BVH bounds
are checked on the header, before any frame data are read, so a refused file costs little.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields
from pathlib import Path, PurePosixPath
from typing import IO

import numpy as np

from motionmodel.core.motion import Motion
from motionmodel.core.skeleton import POSITION_CHANNELS
from motionmodel.errors import ClipLimitError, MotionParseError
from motionmodel.io.bvh import UNITS, BVHHeader

ClipSource = bytes | bytearray | memoryview | IO[bytes] | str | os.PathLike[str]


def check_limit_fields(limits: object, *, positive: bool = False, integers: bool = False) -> None:
    """Every field of a limits dataclass is a finite number (a whole one when ``integers``),
    >= 0, or > 0 when ``positive``; else a ValueError naming the class and the field."""
    kind = "a whole number" if integers else "a finite number"
    for f in fields(limits):  # type: ignore[arg-type]
        value = getattr(limits, f.name)
        number = isinstance(value, int) if integers else isinstance(value, int | float)
        if isinstance(value, bool) or not (
            number and math.isfinite(value) and (value > 0 or (not positive and value == 0))
        ):
            bound = "> 0" if positive else ">= 0"
            raise ValueError(f"{type(limits).__name__}.{f.name} must be {kind} {bound}, got {value!r}")


@dataclass(frozen=True)
class ClipLimits:
    """Sanity bounds for one uploaded clip. The defaults hold every clip of the shared data
    (30-125 fps, 19-101 joints, depth 7-13, bones up to 4.6 m, 354k values) with wide margins.

    Parameters
    ----------
    max_bytes : the file's size, checked before it is read (64 MiB)
    min_frame_time_s, max_frame_time_s : seconds per frame, 0.001 to 10 (1,000 to 0.1 fps)
    min_frames, max_frames : frames in the clip, 1 to 1,000,000
    max_joints : joints in the hierarchy, end sites not counted (1,000)
    max_depth : joints on the longest root-to-leaf chain, root included (64)
    min_bone_length_m, max_bone_length_m : every non-root joint's and end site's offset
        length, metres (0 to 10)
    max_values : frames x channels, the size of the frame data (20,000,000 values: 160 MB as
        float64)
    max_translation_m : largest coordinate of the root's offset and of any position channel,
        metres (100 km: far inside float32, which GLB stores)
    """

    max_bytes: int = 64 * 2**20
    min_frame_time_s: float = 0.001
    max_frame_time_s: float = 10.0
    min_frames: int = 1
    max_frames: int = 1_000_000
    max_joints: int = 1_000
    max_depth: int = 64
    min_bone_length_m: float = 0.0
    max_bone_length_m: float = 10.0
    max_values: int = 20_000_000
    max_translation_m: float = 100_000.0

    def __post_init__(self) -> None:
        check_limit_fields(self)
        for lo, hi in (
            ("min_frame_time_s", "max_frame_time_s"),
            ("min_frames", "max_frames"),
            ("min_bone_length_m", "max_bone_length_m"),
        ):
            if getattr(self, lo) > getattr(self, hi):
                raise ValueError(f"ClipLimits.{lo} must not exceed {hi}")
        if self.min_frame_time_s <= 0 or self.max_joints < 1 or self.max_depth < 1:
            raise ValueError("ClipLimits: min_frame_time_s must be > 0, max_joints and max_depth >= 1")

    @property
    def min_fps(self) -> float:
        return 1.0 / self.max_frame_time_s

    @property
    def max_fps(self) -> float:
        return 1.0 / self.min_frame_time_s


DEFAULT_LIMITS = ClipLimits()


def _limit(
    message: str, *, source: str, field: str, expected: str, line: int | None = None
) -> ClipLimitError:
    return ClipLimitError(
        f"{message}; expected {expected}", line=line, source=source, field=field, expected=expected
    )


def _read_bounded(source: ClipSource, name: str, max_bytes: int) -> bytes:
    """The file's bytes, refusing one larger than ``max_bytes`` before reading it (a path, by its
    size) or after reading at most one byte more (a file object)."""
    if isinstance(source, bytes | bytearray | memoryview):
        data = bytes(source)
    elif isinstance(source, str | os.PathLike):
        try:
            with Path(source).open("rb") as handle:
                size = os.fstat(handle.fileno()).st_size
                # A file over the limit is refused by its size, unread; one read of at most
                # max_bytes + 1 also catches a file that grows meanwhile.
                data = b"" if size > max_bytes else handle.read(max_bytes + 1)
        except OSError as exc:
            raise MotionParseError(
                f"cannot read the file: {exc.strerror}", source=name, field="file"
            ) from None
        if size > max_bytes:
            raise _limit(
                f"the file is {size:,} bytes",
                source=name,
                field="size",
                expected=f"at most {max_bytes:,} bytes",
            )
    else:
        data = source.read(max_bytes + 1)
        if not isinstance(data, bytes):
            raise TypeError(
                f"read_checked_clip needs a binary file object, got one that reads {type(data).__name__}"
            )
    if len(data) > max_bytes:
        raise _limit(
            f"the file is larger than {max_bytes:,} bytes",
            source=name,
            field="size",
            expected=f"at most {max_bytes:,} bytes",
        )
    if not data or data.isspace():
        raise MotionParseError("the file is empty", source=name, field="file", expected="a motion file")
    return data


def _depths(parents: list[int] | np.ndarray) -> list[int]:
    """Joints on the chain from the root to each joint, root included (parents come first)."""
    depth = [1] * len(parents)
    for j in range(1, len(parents)):
        depth[j] = depth[parents[j]] + 1
    return depth


def _check_bvh_header(header: BVHHeader, unit: str, limits: ClipLimits, source: str) -> None:
    """Everything the header alone says: frame time, frame count, size, depth, bone lengths."""
    ft = header.frame_time
    if not limits.min_frame_time_s <= ft <= limits.max_frame_time_s:
        raise _limit(
            f"frame time {ft:g} s ({1.0 / ft:.4g} fps) is out of range",
            source=source,
            field="Frame Time",
            line=header.frame_time_line,
            expected=f"{limits.min_frame_time_s:g} to {limits.max_frame_time_s:g} s "
            f"({limits.min_fps:g} to {limits.max_fps:g} fps)",
        )
    _check_counts(header.n_frames, header.n_channels, limits, source, header.frames_line)
    depth = _depths(header.parents)
    deepest = max(range(len(depth)), key=depth.__getitem__)
    if depth[deepest] > limits.max_depth:
        first = depth.index(limits.max_depth + 1)
        raise _limit(
            f"joint {header.names[first][:60]!r} is {limits.max_depth + 1} levels deep",
            source=source,
            field="JOINT",
            line=header.joint_lines[first],
            expected=f"a hierarchy at most {limits.max_depth} joints deep",
        )
    scale = UNITS[unit]
    bones = [(header.names[j], header.joint_lines[j], header.offsets[j]) for j in range(1, len(header.names))]
    bones += [
        (f"End Site of {header.names[p]}", line, offset)
        for (p, offset), line in zip(header.end_sites, header.site_lines, strict=True)
    ]
    for what, line, offset in bones:
        length = math.hypot(*offset) * scale
        if not limits.min_bone_length_m <= length <= limits.max_bone_length_m:
            raise _limit(
                f"{what[:60]!r} has a bone of {length:.4g} m (OFFSET in {unit})",
                source=source,
                field="OFFSET",
                line=line,
                expected=f"bone lengths of {limits.min_bone_length_m:g} to {limits.max_bone_length_m:g} m",
            )


def _check_counts(n_frames: int, n_channels: int, limits: ClipLimits, source: str, line: int | None) -> None:
    if not limits.min_frames <= n_frames <= limits.max_frames:
        raise _limit(
            f"{n_frames:,} frames" if n_frames else "the MOTION section has no frames",
            source=source,
            field="Frames",
            line=line,
            expected=f"{limits.min_frames:,} to {limits.max_frames:,} frames",
        )
    if n_frames * n_channels > limits.max_values:
        raise _limit(
            f"{n_frames:,} frames x {n_channels} channels = {n_frames * n_channels:,} values",
            source=source,
            field="Frames",
            line=line,
            expected=f"at most {limits.max_values:,} values",
        )


def check_clip(motion: Motion, limits: ClipLimits | None = None, *, source: str = "") -> Motion:
    """``motion`` itself if it lies inside ``limits``, else a :class:`ClipLimitError` naming
    the field (no line: use :func:`read_checked_clip` for a file's lines).

    Parameters
    ----------
    motion : the clip to check, in metres
    limits : the bounds; :class:`ClipLimits` () by default
    source : the file name to cite in the error
    """
    limits = limits or DEFAULT_LIMITS
    sk = motion.skeleton
    if not limits.min_frame_time_s <= motion.frame_time <= limits.max_frame_time_s:
        raise _limit(
            f"{motion.fps:.4g} fps is out of range",
            source=source,
            field="fps",
            expected=f"{limits.min_fps:g} to {limits.max_fps:g} fps",
        )
    if sk.n_joints > limits.max_joints:
        raise _limit(
            f"{sk.n_joints:,} joints",
            source=source,
            field="joints",
            expected=f"at most {limits.max_joints:,} joints",
        )
    _check_counts(motion.n_frames, sum(len(c) for c in sk.channels), limits, source, None)
    depth = max(_depths(sk.parents))
    if depth > limits.max_depth:
        raise _limit(
            f"the hierarchy is {depth} joints deep",
            source=source,
            field="parents",
            expected=f"at most {limits.max_depth} joints deep",
        )
    lengths = np.linalg.norm(
        np.concatenate([sk.offsets[1:], [s.offset for s in sk.end_sites]]).reshape(-1, 3), axis=1
    )
    if lengths.size and not (
        limits.min_bone_length_m <= lengths.min() and lengths.max() <= limits.max_bone_length_m
    ):
        bad = lengths[(lengths < limits.min_bone_length_m) | (lengths > limits.max_bone_length_m)][0]
        raise _limit(
            f"a bone of {bad:.4g} m",
            source=source,
            field="offsets",
            expected=f"bone lengths of {limits.min_bone_length_m:g} to {limits.max_bone_length_m:g} m",
        )
    _check_translations(motion, limits, source, None)
    return motion


def _check_translations(motion: Motion, limits: ClipLimits, source: str, header: BVHHeader | None) -> None:
    """Root offset, root path and moving joints within ``max_translation_m`` (a BVH error
    cites the frame's line)."""
    bound = limits.max_translation_m
    root = float(np.abs(motion.skeleton.offsets[0]).max())
    if root > bound:
        raise _limit(
            f"the root's offset is {root:.4g} m from the origin",
            source=source,
            field="OFFSET",
            line=header.joint_lines[0] if header is not None else None,
            expected=f"coordinates within {bound:g} m",
        )
    for values in (motion.root_pos, *motion.joint_translations.values()):
        if values.size and float(np.abs(values).max()) > bound:
            frame = int(np.argwhere(np.abs(values) > bound)[0][0])
            raise _limit(
                f"a position of {float(np.abs(values[frame]).max()):.4g} m in frame {frame}",
                source=source,
                field="/".join(POSITION_CHANNELS),
                line=header.data_line + frame + 1 if header is not None else None,
                expected=f"coordinates within {bound:g} m",
            )


def read_checked_clip(
    source: ClipSource,
    *,
    name: str,
    limits: ClipLimits | None = None,
    motion_name: str | None = None,
    asf: ClipSource | None = None,
    asf_name: str | None = None,
    fps: float = 120.0,
) -> Motion:
    """One uploaded clip, parsed and inside ``limits``.

    The format is the suffix of ``name``: ``.glb`` is read as glTF, ``.amc`` as an AMC motion
    with its ``asf`` skeleton, anything else as BVH (uploads come as ``.bvh``, ``.txt`` or no
    suffix at all). A BVH file is refused by its header, before its frame data are read, when
    the header is out of bounds. Memory: a BVH of N bytes needs about 4 N at the peak besides
    its bytes (tracemalloc, 100-joint clips of 3.3 and 26.6 MiB: 3.9-4.0 N), so
    ``limits.max_bytes`` bounds one parse at about 5 x ``max_bytes``.

    Parameters
    ----------
    source : the file's bytes, a binary file object (read up to ``limits.max_bytes`` + 1
        bytes) or a path (refused by its size before reading)
    name : the file's name as the uploader gave it (a zip member's name); every error cites it
    limits : the bounds; :class:`ClipLimits` () by default
    motion_name : the motion's name; the stem of ``name`` by default
    asf, asf_name : the ASF skeleton of an ``.amc`` file, and its name for errors
    fps : an AMC file's frame rate (AMC files do not store it)

    Returns
    -------
    the :class:`Motion`, metres and quaternions

    Raises
    ------
    MotionParseError
        a :class:`BVHParseError`, :class:`ASFAMCParseError` or :class:`GLTFParseError` for a
        malformed file, :class:`ClipLimitError` for one out of bounds; each carries ``source``
        (``name``), ``line`` where known, ``field`` and ``expected``, and is a ``ValueError``.
    """
    limits = limits or DEFAULT_LIMITS
    if motion_name is None:
        motion_name = PurePosixPath(name.replace("\\", "/")).stem or "motion"
    suffix = PurePosixPath(name.replace("\\", "/")).suffix.lower()
    data = _read_bounded(source, name, limits.max_bytes)
    if suffix == ".glb":
        from motionmodel.io.glb_read import read_glb_motion

        motion = read_glb_motion(data)
        motion.name = motion_name
        return check_clip(motion, limits, source=name)
    if suffix == ".amc":
        from motionmodel.io.asfamc import motion_from_asf_amc_text

        if asf is None:
            raise MotionParseError(
                "an AMC motion needs its ASF skeleton",
                source=name,
                field="asf",
                expected="the .asf file beside it",
            )
        skeleton_name = asf_name or "skeleton.asf"
        asf_data = _read_bounded(asf, skeleton_name, limits.max_bytes)
        motion = motion_from_asf_amc_text(
            asf_data.decode("utf-8", errors="replace"),
            data.decode("utf-8", errors="replace"),
            asf_source=skeleton_name,
            amc_source=name,
            fps=fps,
            name=motion_name,
            max_bones=limits.max_joints,
        )
        return check_clip(motion, limits, source=name)
    from motionmodel.io.bvh import read_bvh

    seen: list[BVHHeader] = []

    def check(header: BVHHeader, unit: str) -> None:
        seen.append(header)
        _check_bvh_header(header, unit, limits, name)

    motion = read_bvh(
        data, name=motion_name, source_name=name, max_joints=limits.max_joints, check_header=check
    )
    _check_translations(motion, limits, name, seen[0])
    return motion
