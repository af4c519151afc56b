"""Motions in the formats people open: GLB, BVH, PNG and GIF previews (framework-free)."""

from __future__ import annotations

import uuid
from dataclasses import dataclass

from sqlalchemy.orm import Session

import motionmodel
from motionapi.services import motions
from motionmodel.core.motion import Motion, Scene
from motionstore.blobs import BlobStore
from motionstore.tenants.tables import Tenant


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


def export_motion(
    *,
    session: Session,
    blobs: BlobStore,
    tenant: Tenant,
    motion_id: uuid.UUID,
    fmt: Format,
    poses: int = 8,
    fps: float = 15.0,
    size: int = 320,
    rotation_order: str | None = None,
    bvh_fps: float | None = None,
) -> Export:
    """A stored motion in ``fmt``. BVH is the uploaded file itself, byte for byte, unless a
    ``rotation_order`` or a frame rate (``bvh_fps``) asks for it rewritten."""
    row, data = motions.motion_bvh(session=session, blobs=blobs, tenant=tenant, motion_id=motion_id)
    if fmt.name == "bvh" and (rotation_order is not None or bvh_fps is not None):
        motion = motionmodel.read_bvh(data, name=row.name)
        data = motionmodel.format_bvh(motion, rotation_order=rotation_order, fps=bvh_fps).encode()
    elif fmt.name != "bvh":
        motion = motionmodel.read_bvh(data, name=row.name)
        data = encode(motion, fmt, poses=poses, fps=fps, size=size)
    return Export(data, fmt, safe_filename(row.name, fmt.suffix))
