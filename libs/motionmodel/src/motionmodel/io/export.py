"""Motions -> the bytes of a file people open (BVH, GLB, FBX, a zip of BVHs, PNG, GIF), size-bounded.

The output's size is estimated from frame and channel counts before anything is produced, so
a request that would make a huge file (a 31 MiB clip resampled to 240 fps is 260 MB of BVH)
is refused at once with what to change, instead of being built and streamed.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from motionmodel.core.motion import Motion, Scene
from motionmodel.core.skeleton import POSITION_CHANNELS, ROTATION_CHANNELS
from motionmodel.errors import ExportLimitError
from motionmodel.io.checked import check_limit_fields


@dataclass(frozen=True)
class ExportFormat:
    """One export format: its name, media type and file suffix."""

    name: str
    media_type: str
    suffix: str


FORMATS: dict[str, ExportFormat] = {
    f.name: f
    for f in (
        ExportFormat("bvh", "application/x-bvh", ".bvh"),
        ExportFormat("glb", "model/gltf-binary", ".glb"),
        ExportFormat("fbx", "model/vnd.autodesk.fbx", ".fbx"),
        ExportFormat("zip", "application/zip", ".zip"),
        ExportFormat("png", "image/png", ".png"),
        ExportFormat("gif", "image/gif", ".gif"),
    )
}

# What each format takes besides the motions (see encode_motion).
_OPTIONS = {
    "bvh": {"rotation_order", "fps"},
    "zip": {"rotation_order", "fps"},
    "glb": {"fps"},
    "fbx": {"fps", "timeout_s"},
    "png": {"poses"},
    "gif": {"fps", "size"},
}
# Bytes per value of BVH text ("%.6f" and a space: "-123.456789 "), for the size estimate.
_BVH_BYTES_PER_VALUE = 11


@dataclass(frozen=True)
class ExportLimits:
    """Bounds on one export.

    Parameters
    ----------
    max_values : frames x channels of the output, summed over characters (8,000,000: about
        88 MB of BVH text, 32 MB of GLB)
    max_bytes : the encoded file (128 MiB), checked again after encoding
    max_fps : frame rate a BVH/GLB may be resampled to (1,000)
    max_gif_fps : frame rate of a GIF preview (60)
    min_size, max_size : pixels per view of a GIF preview (32 to 1,024)
    max_poses : key poses in a PNG preview (32)
    """

    max_values: int = 8_000_000
    max_bytes: int = 128 * 2**20
    max_fps: float = 1000.0
    max_gif_fps: float = 60.0
    min_size: int = 32
    max_size: int = 1024
    max_poses: int = 32

    def __post_init__(self) -> None:
        check_limit_fields(self, positive=True)
        if self.min_size > self.max_size:
            raise ValueError("ExportLimits.min_size must not exceed max_size")


DEFAULT_EXPORT_LIMITS = ExportLimits()


def _bad(message: str, field: str, expected: str) -> ExportLimitError:
    return ExportLimitError(f"{message}; expected {expected}", field=field, expected=expected)


def _number(options: dict[str, Any], key: str, default: Any, lo: float, hi: float) -> Any:
    """``options[key]`` (or ``default``) checked: a whole number from ``lo`` to ``hi`` when
    ``default`` is an int, else a number above ``lo`` up to ``hi``."""
    value = options.get(key, default)
    if value is None:
        return None
    integer = isinstance(default, int)
    ok_type = isinstance(value, int) if integer else isinstance(value, int | float)
    in_range = ok_type and math.isfinite(value) and (lo <= value if integer else lo < value) and value <= hi
    if isinstance(value, bool) or not in_range:
        expected = (
            f"a whole number from {lo:g} to {hi:g}" if integer else f"a number above {lo:g}, up to {hi:g}"
        )
        raise _bad(f"{key}={value!r} is out of range", key, expected)
    return value


def _characters(source: Motion | Scene | Sequence[Motion]) -> Motion | Scene:
    """One motion as itself, several as a scene of ``character_1``, ``character_2``, ..."""
    if isinstance(source, Motion | Scene):
        return source
    motions = list(source)
    if not motions or not all(isinstance(m, Motion) for m in motions):
        raise ExportLimitError("nothing to export: expected a Motion, a Scene or a list of Motions")
    if len(motions) == 1:
        return motions[0]
    return Scene.of(motions, [f"character_{k + 1}" for k in range(len(motions))])


def _bvh_channels(motion: Motion, rotation_order: str | None) -> int:
    """Channels format_bvh writes for ``motion`` (the same rule as its layout)."""
    total = 0
    for j, chans in enumerate(motion.skeleton.channels):
        if rotation_order is not None and (any(c in ROTATION_CHANNELS for c in chans) or not chans):
            positions = sum(c in POSITION_CHANNELS for c in chans) if chans or j else 3
            total += positions + 3
        else:
            total += len(chans)
    return total


def _frames_at(motion: Motion, fps: float | None) -> int:
    """Frames after resampling to ``fps`` (see :func:`motionmodel.core.ops.resample`)."""
    if fps is None or abs(fps - motion.fps) <= 1e-9:
        return motion.n_frames
    return math.floor(motion.duration * fps + 1e-9) + 1


def _check_values(
    motions: list[Motion], per_frame: list[int], fps: float | None, fmt: str, limits: ExportLimits
) -> None:
    frames = [_frames_at(m, fps) for m in motions]
    values = sum(f * c for f, c in zip(frames, per_frame, strict=True))
    if values > limits.max_values:
        rate = f" at {fps:g} fps" if fps is not None else ""
        size = (
            f", about {values * _BVH_BYTES_PER_VALUE / 1e6:,.0f} MB"
            if fmt in ("bvh", "zip")
            else f", about {values * 4 / 1e6:,.0f} MB"
        )
        raise _bad(
            f"the {fmt.upper()}{rate} would hold {values:,} values ({frames[0]:,} frames x "
            f"{per_frame[0]:,} values per frame{' per character' if len(motions) > 1 else ''}{size}); "
            "ask for a lower fps or a shorter clip",
            "fps" if fps is not None else "frames",
            f"at most {limits.max_values:,} values",
        )


def encode_motion(
    source: Motion | Scene | Sequence[Motion],
    fmt: str,
    *,
    limits: ExportLimits | None = None,
    **options: Any,
) -> bytes:
    """``source`` encoded as ``fmt``, refused before encoding if the output would be too big.

    Parameters
    ----------
    source : one motion, a scene, or a list of motions (several become a scene of
        ``character_1``, ``character_2``, ...)
    fmt : "bvh" (one character: a scene's first), "glb" (one skinned character per motion),
        "zip" (one BVH per character), "png" (key poses and root paths) or "gif" (stick
        figures, two views)
    limits : the bounds; :class:`ExportLimits` () by default
    options : per format, each optional:
        bvh, zip: ``rotation_order`` (a permutation of "XYZ") and ``fps`` (resample first);
        glb: ``fps``; fbx: ``fps`` and ``timeout_s`` (Blender's time limit, seconds; see
        :func:`motionmodel.io.fbx.fbx_from_glb`); png: ``poses`` (key poses, 8); gif: ``fps``
        (15) and ``size`` (pixels per view, 320)

    Returns
    -------
    the file's bytes

    Raises
    ------
    ExportLimitError
        an unknown format or option, an option out of range, or an output beyond ``limits``
        (naming the option or bound in ``field``, and what is allowed in ``expected``).
    MotionShapeError
        a motion the format cannot hold (GLB: times or positions beyond float32).
    FBXExportError
        FBX only: Blender is missing (`FBXToolMissing`), failed, or ran past ``timeout_s``.
    """
    limits = limits or DEFAULT_EXPORT_LIMITS
    if fmt not in FORMATS:
        raise _bad(f"unknown export format {fmt!r}", "format", f"one of {', '.join(FORMATS)}")
    unknown = sorted(set(options) - _OPTIONS[fmt])
    if unknown:
        allowed = ", ".join(sorted(_OPTIONS[fmt]))
        raise _bad(f"{fmt} takes no option {unknown[0]!r}", unknown[0], f"options of {fmt}: {allowed}")
    options = {k: v for k, v in options.items() if v is not None}
    subject = _characters(source)
    motions = [subject] if isinstance(subject, Motion) else list(subject.motions)
    if fmt in ("bvh", "zip", "glb", "fbx"):
        fps = _number(options, "fps", None, 0.0, limits.max_fps)
        order = options.get("rotation_order")
        if order is not None and (not isinstance(order, str) or sorted(order.upper()) != ["X", "Y", "Z"]):
            raise _bad(f"rotation_order={order!r}", "rotation_order", "a permutation of XYZ, such as ZXY")
        if fmt == "bvh":
            motions = motions[:1]
        if fmt in ("glb", "fbx"):
            per_frame = [4 * m.n_joints + 3 + 3 * len(m.joint_translations) for m in motions]
        else:
            per_frame = [_bvh_channels(m, order) for m in motions]
        _check_values(motions, per_frame, fps, fmt, limits)
        data = _encode_motions(subject, motions, "glb" if fmt == "fbx" else fmt, order, fps)
        if fmt == "fbx":
            from motionmodel.io.fbx import DEFAULT_TIMEOUT_S, fbx_from_glb

            timeout = _number(options, "timeout_s", DEFAULT_TIMEOUT_S, 0.0, 24 * 3600.0)
            data = fbx_from_glb(data, timeout_s=timeout)
    elif fmt == "png":
        poses = _number(options, "poses", 8, 1, limits.max_poses)
        from motionmodel.render.preview import preview_png_bytes

        data = preview_png_bytes(subject, n_poses=poses)
    else:
        gif_fps = _number(options, "fps", 15.0, 0.0, limits.max_gif_fps)
        size = _number(options, "size", 320, limits.min_size, limits.max_size)
        from motionmodel.render.animation import preview_gif_bytes

        data = preview_gif_bytes(subject, fps=gif_fps, size=size)
    if len(data) > limits.max_bytes:
        raise _bad(
            f"the {fmt.upper()} is {len(data):,} bytes", "bytes", f"at most {limits.max_bytes:,} bytes"
        )
    return data


def _encode_motions(
    subject: Motion | Scene, motions: list[Motion], fmt: str, order: str | None, fps: float | None
) -> bytes:
    if fmt == "bvh":
        from motionmodel.io.bvh import format_bvh

        return format_bvh(motions[0], rotation_order=order, fps=fps).encode()
    if fmt == "zip":
        from motionmodel.io.bvh_zip import write_scene_bvh_zip

        buffer = io.BytesIO()
        scene = subject if isinstance(subject, Scene) else Scene.of([subject], [subject.name or "motion"])
        write_scene_bvh_zip(scene, buffer, rotation_order=order, fps=fps)
        return buffer.getvalue()
    from motionmodel.io.gltf import glb_bytes

    if fps is not None:
        from motionmodel.core.ops import resample

        subject = (
            resample(subject, fps)
            if isinstance(subject, Motion)
            else Scene.of([resample(m, fps) for m in subject.motions], subject.names)
        )
    return glb_bytes(subject)
