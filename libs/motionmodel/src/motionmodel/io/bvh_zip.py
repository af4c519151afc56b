"""Zip archives of BVH files: a scene written as one file per character, and a batch of
uploaded clips read member by member within limits."""

from __future__ import annotations

import re
import struct
import zipfile
import zlib
from collections.abc import Iterator
from dataclasses import dataclass
from os import PathLike
from pathlib import PurePosixPath
from typing import IO

from motionmodel.core.motion import Motion, Scene
from motionmodel.errors import MotionParseError, ZipArchiveError
from motionmodel.io.bvh import format_bvh
from motionmodel.io.checked import ClipLimits, check_limit_fields, read_checked_clip

CLIP_SUFFIXES = (".bvh",)
# What zipfile raises for damaged archives and members besides BadZipFile: truncated streams
# (EOFError), corrupt deflate data (zlib.error), short headers (struct.error), unsupported
# compression or encryption (NotImplementedError, RuntimeError), bad offsets (ValueError).
_ZIP_FAULTS = (
    zipfile.BadZipFile,
    zipfile.LargeZipFile,
    OSError,
    EOFError,
    zlib.error,
    struct.error,
    NotImplementedError,
    RuntimeError,
    ValueError,
)


def bvh_file_names(names: list[str]) -> list[str]:
    """Safe, unique archive member names (``alice.bvh``, ``bob.bvh``, ``bob_2.bvh``) for characters."""
    out: list[str] = []
    for k, name in enumerate(names):
        # Keep letters, digits, dot, dash and underscore: no folders, no surprises when unzipped.
        stem = re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._") or f"character_{k + 1}"
        candidate, n = f"{stem}.bvh", 2
        while candidate.lower() in {o.lower() for o in out}:
            candidate, n = f"{stem}_{n}.bvh", n + 1
        out.append(candidate)
    return out


def write_scene_bvh_zip(
    scene: Scene,
    path_or_file: str | PathLike[str] | IO[bytes],
    *,
    rotation_order: str | None = None,
    fps: float | None = None,
) -> list[str]:
    """Write every character of ``scene`` as its own BVH file inside one zip archive.

    Parameters
    ----------
    scene : K characters on one time axis; each file keeps the world frame, so the files
        loaded together reproduce the scene
    path_or_file : where to write the zip (a path or a binary file object)
    rotation_order, fps : as for :func:`motionmodel.io.bvh.format_bvh`, applied to every file

    Returns
    -------
    the member names, in character order
    """
    members = bvh_file_names(list(scene.names))
    with zipfile.ZipFile(path_or_file, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for motion, member in zip(scene.motions, members, strict=True):
            archive.writestr(member, format_bvh(motion, rotation_order=rotation_order, fps=fps))
    return members


# --------------------------------------------------------------------------- reading batches
@dataclass(frozen=True)
class ZipLimits:
    """Bounds on an uploaded zip of clips, all checked from its central directory before any
    member is decompressed.

    Parameters
    ----------
    max_entries : entries in the archive, of every kind (10,000)
    max_member_bytes : one clip, uncompressed (64 MiB, the default ``ClipLimits.max_bytes``); a
        member over it is reported and skipped, and no member is ever decompressed past it
    max_total_bytes : all clips, uncompressed (1 GiB)
    max_name_length : characters in a member's path (1,024)
    """

    max_entries: int = 10_000
    max_member_bytes: int = 64 * 2**20
    max_total_bytes: int = 2**30
    max_name_length: int = 1024

    def __post_init__(self) -> None:
        check_limit_fields(self, positive=True, integers=True)


@dataclass(frozen=True)
class ZipMember:
    """One clip member as the central directory describes it (sizes not yet verified)."""

    name: str
    size: int
    compressed_size: int


@dataclass(frozen=True)
class ZipClip:
    """One clip member's outcome: its bytes and motion, or the error that skipped it."""

    name: str
    data: bytes | None
    motion: Motion | None
    error: MotionParseError | None


def unsafe_reason(name: str) -> str | None:
    """Why a member name could escape an extraction folder or confuse a reader, or None."""
    normalized = name.replace("\\", "/")
    if "\x00" in name or any(ord(c) < 32 for c in name):
        return "control characters in the member name"
    if normalized.startswith("/") or (len(normalized) > 1 and normalized[1] == ":"):
        return "absolute path in archive"
    if ".." in PurePosixPath(normalized).parts:
        return "path escapes the archive ('..')"
    return None


def _is_clip(info: zipfile.ZipInfo) -> bool:
    path = PurePosixPath(info.filename.replace("\\", "/"))
    return (
        not info.is_dir()
        and path.name.lower().endswith(CLIP_SUFFIXES)
        and "__MACOSX" not in path.parts
        and not path.name.startswith("._")
    )


def open_zip(source: str | PathLike[str] | IO[bytes], *, name: str) -> zipfile.ZipFile:
    """``source`` opened as a zip, or a :class:`ZipArchiveError` naming ``name``."""
    try:
        return zipfile.ZipFile(source)
    except _ZIP_FAULTS as exc:
        raise ZipArchiveError(
            f"not a zip archive ({exc})", source=name, field="file", expected="a zip archive"
        ) from None


def clip_members(archive: zipfile.ZipFile, *, name: str, limits: ZipLimits | None = None) -> list[ZipMember]:
    """The archive's clip members (``.bvh``; folders and macOS metadata skipped), in name order.

    Checked from the central directory alone: every entry's name (unsafe paths refuse the
    whole archive, since they mean a hostile or broken tool), the entry count, and the total
    declared size of the clips. A member over ``max_member_bytes`` is listed; reading it
    reports it (see :func:`read_bvh_zip`).

    Raises
    ------
    ZipArchiveError
        naming the archive (``source``) and, for a bad entry, the entry (``field``).
    """
    limits = limits or ZipLimits()
    infos = archive.infolist()
    if len(infos) > limits.max_entries:
        raise ZipArchiveError(
            f"{len(infos):,} entries; expected at most {limits.max_entries:,}",
            source=name,
            field="entries",
            expected=f"at most {limits.max_entries:,} entries",
        )
    for info in infos:
        reason = unsafe_reason(info.filename)
        if reason is None and len(info.filename) > limits.max_name_length:
            reason = f"a member name of {len(info.filename):,} characters"
        if reason is not None:
            raise ZipArchiveError(
                f"{reason}: {info.filename[:80]!r}; nothing was read",
                source=name,
                field=info.filename[:200],
                expected="relative member paths inside the archive",
            )
    clips = sorted((info for info in infos if _is_clip(info)), key=lambda info: info.filename)
    seen: set[str] = set()
    for info in clips:
        if info.filename in seen:
            raise ZipArchiveError(
                f"member {info.filename[:80]!r} appears twice",
                source=name,
                field=info.filename[:200],
                expected="unique member names",
            )
        seen.add(info.filename)
    total = sum(info.file_size for info in clips)
    if total > limits.max_total_bytes:
        raise ZipArchiveError(
            f"the clips expand to {total:,} bytes; expected at most {limits.max_total_bytes:,}",
            source=name,
            field="size",
            expected=f"at most {limits.max_total_bytes:,} bytes uncompressed",
        )
    return [ZipMember(info.filename, info.file_size, info.compress_size) for info in clips]


def read_member(archive: zipfile.ZipFile, member: str, *, name: str, max_bytes: int) -> bytes:
    """One member's bytes, decompressed in one bounded read: never more than ``max_bytes`` + 1
    bytes whatever its header claims, so at most about twice ``max_bytes`` of memory at the
    peak (zipfile also stops at the declared size and checks the CRC, so a member that lies
    about its size fails instead of expanding).

    Raises
    ------
    ZipArchiveError
        the member is over ``max_bytes``, missing, damaged, encrypted or compressed with an
        unsupported method; ``source`` is the archive, ``field`` the member.
    """
    try:
        info = archive.getinfo(member)
    except KeyError:
        raise ZipArchiveError(
            f"no member {member[:80]!r}", source=name, field=member, expected="a member of the archive"
        ) from None
    expected = f"at most {max_bytes:,} bytes uncompressed"
    if info.file_size > max_bytes:
        raise ZipArchiveError(
            f"{member}: {info.file_size:,} bytes uncompressed; expected {expected}",
            source=name,
            field=member,
            expected=expected,
        )
    try:
        with archive.open(info) as stream:
            data = stream.read(max_bytes + 1)
            if len(data) <= max_bytes:
                stream.read(1)  # reach the end, where zipfile checks the CRC
    except _ZIP_FAULTS as exc:
        raise ZipArchiveError(
            f"{member}: cannot extract ({exc})", source=name, field=member, expected="an intact member"
        ) from None
    if len(data) > max_bytes:
        raise ZipArchiveError(
            f"{member}: over {max_bytes:,} bytes uncompressed; expected {expected}",
            source=name,
            field=member,
            expected=expected,
        )
    return data


def read_bvh_zip(
    source: str | PathLike[str] | IO[bytes],
    *,
    name: str,
    limits: ZipLimits | None = None,
    clip_limits: ClipLimits | None = None,
) -> Iterator[ZipClip]:
    """Every clip of a zip, one at a time: a bad member is reported in its :class:`ZipClip`
    and the rest are still read.

    What one member of N bytes costs at the peak: about 5 N (its bytes, then 4 N to parse
    them: measured 3.9-4.0 N with tracemalloc on a 3.3 MiB and a 26.6 MiB 100-joint clip), N
    at most ``limits.max_member_bytes``. Members are read one after another and a yielded
    clip is the caller's to keep or drop, so a batch costs its largest member.

    Parameters
    ----------
    source : the archive (a path or a seekable binary file)
    name : the archive's name, cited by every error
    limits, clip_limits : bounds on the archive and on each clip

    Raises
    ------
    ZipArchiveError
        when the archive as a whole cannot be read or is refused (see :func:`clip_members`);
        nothing is yielded then.
    """
    limits = limits or ZipLimits()
    clip_limits = clip_limits or ClipLimits(max_bytes=limits.max_member_bytes)
    archive = open_zip(source, name=name)
    with archive:
        members = clip_members(archive, name=name, limits=limits)
        for member in members:
            try:
                data = read_member(archive, member.name, name=name, max_bytes=limits.max_member_bytes)
                motion = read_checked_clip(data, name=member.name, limits=clip_limits)
            except MotionParseError as exc:
                yield ZipClip(member.name, None, None, exc)
                continue
            yield ZipClip(member.name, data, motion, None)
