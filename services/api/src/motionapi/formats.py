"""Motion -> format: the export formats (GLB, BVH, zip of BVH, PNG and GIF previews), their encoding,
and picking one from ``?format=`` or ``Accept`` (framework-free)."""

from __future__ import annotations

from dataclasses import dataclass

import motionmodel
from motionmodel.core.motion import Motion, Scene
from motionstore.errors import NotAcceptable


@dataclass(frozen=True)
class Format:
    """One export format: its name in ``?format=``, media type and file suffix."""

    name: str
    media_type: str
    suffix: str


FORMATS: dict[str, Format] = {
    f.name: f
    for f in (
        Format("glb", "model/gltf-binary", ".glb"),
        Format("bvh", "application/x-bvh", ".bvh"),
        Format("gif", "image/gif", ".gif"),
        Format("png", "image/png", ".png"),
        Format("zip", "application/zip", ".zip"),
    )
}


@dataclass(frozen=True)
class Export:
    """Bytes ready to send, with what to call them."""

    data: bytes
    format: Format
    filename: str


def safe_filename(name: str, suffix: str) -> str:
    stem = "".join(c if c.isalnum() or c in "-_." else "_" for c in name).strip("._") or "motion"
    return stem + suffix


def encode(
    source: Motion | Scene, fmt: Format, *, poses: int = 8, fps: float = 15.0, size: int = 320
) -> bytes:
    """``source`` as ``fmt``: GLB (one skinned character per motion), BVH (one character: a
    Scene's first), a zip of one BVH per character, a PNG of key poses and root paths, or a GIF
    of stick figures."""
    if fmt.name == "glb":
        from motionmodel.io.gltf import glb_bytes

        return glb_bytes(source)
    if fmt.name == "bvh":
        return motionmodel.format_bvh(source if isinstance(source, Motion) else source.motions[0]).encode()
    if fmt.name == "zip":
        import io

        from motionmodel.io.bvh_zip import write_scene_bvh_zip

        buffer = io.BytesIO()
        scene = source if isinstance(source, Scene) else Scene.of([source], [source.name or "motion"])
        write_scene_bvh_zip(scene, buffer)
        return buffer.getvalue()
    if fmt.name == "png":
        from motionmodel.render.preview import preview_png_bytes

        return preview_png_bytes(source, n_poses=poses)
    from motionmodel.render.animation import preview_gif_bytes

    return preview_gif_bytes(source, fps=fps, size=size)


def characters(motions: list[Motion]) -> Motion | Scene:
    """One motion as itself, several as a scene of ``character_1``, ``character_2``, ..."""
    if len(motions) == 1:
        return motions[0]
    return Scene.of(motions, [f"character_{k + 1}" for k in range(len(motions))])


def _accepted(accept: str) -> list[tuple[float, int, str]]:
    """The media ranges of an Accept header as (q, order, range), best first."""
    ranges = []
    for order, part in enumerate(accept.split(",")):
        media, *params = (p.strip() for p in part.split(";"))
        q = 1.0
        for param in params:
            key, _, value = param.partition("=")
            if key.strip() == "q":
                try:
                    q = float(value)
                except ValueError:
                    q = 0.0
        if media and q > 0:
            ranges.append((-q, order, media.lower()))
    return [(-q, order, media) for q, order, media in sorted(ranges)]


def negotiate(requested: str | None, accept: str | None, offered: tuple[str, ...], default: str) -> Format:
    """The format to answer in: ``?format=`` if given, else the best match of ``Accept``.

    Raises a 406 when neither names one of ``offered`` (``*/*`` or no header gives ``default``).
    """
    if requested is not None:
        if requested not in offered:
            raise NotAcceptable(f"format must be one of {', '.join(offered)}, got {requested!r}")
        return FORMATS[requested]
    if not accept:
        return FORMATS[default]
    for _, _, media in _accepted(accept):
        if media in ("*/*", "*"):
            return FORMATS[default]
        for name in offered:
            fmt = FORMATS[name]
            kind = fmt.media_type.split("/")[0]
            if media in (fmt.media_type, f"{kind}/*"):
                return fmt
    types = ", ".join(FORMATS[n].media_type for n in offered)
    raise NotAcceptable(f"cannot answer with any type in Accept: {accept!r}; offered: {types}")
