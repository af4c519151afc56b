"""/v1/motions/{id}/glb, /preview.png, /preview.gif: a motion in the formats people open.

``negotiate`` picks a format from ``?format=`` or the ``Accept`` header, for any operation that
can answer in several formats (synthesis).
"""

from __future__ import annotations

import uuid
from typing import Annotated, Any

from fastapi import APIRouter, HTTPException, Query, Response

from motionapi.deps import BlobsDep, SessionDep, TenantDep
from motionapi.routers.openapi import problems
from motionapi.services import exports as service
from motionapi.services.exports import FORMATS, Export, Format

router = APIRouter(prefix="/v1/motions", tags=["motions"])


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
            raise HTTPException(406, f"format must be one of {', '.join(offered)}, got {requested!r}")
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
    raise HTTPException(406, f"cannot answer with any type in Accept: {accept!r}; offered: {types}")


def _send(export: Export, *, inline: bool = False) -> Response:
    disposition = "inline" if inline else "attachment"
    return Response(
        export.data,
        media_type=export.format.media_type,
        headers={"Content-Disposition": f'{disposition}; filename="{export.filename}"'},
    )


def _binary(media: str, description: str) -> dict[int | str, Any]:
    return {
        200: {
            "description": description,
            "content": {media: {"schema": {"type": "string", "format": "binary"}}},
        }
    }


@router.get(
    "/{motion_id}/glb",
    response_class=Response,
    summary="Download a motion as GLB (binary glTF 2.0)",
    responses={**_binary("model/gltf-binary", "a skinned, animated figure"), **problems(401, 404)},
)
def download_glb(motion_id: uuid.UUID, session: SessionDep, blobs: BlobsDep, tenant: TenantDep) -> Response:
    """The clip as a GLB file: one node per joint, a skin and a box mesh per bone so viewers show a
    figure, one animation (every joint's rotation, the root's translation, LINEAR, seconds).
    Metres, +Y up, facing +Z. Opens in Blender, three.js, Babylon.js and glTF viewers."""
    fmt = FORMATS["glb"]
    return _send(
        service.export_motion(session=session, blobs=blobs, tenant=tenant, motion_id=motion_id, fmt=fmt)
    )


@router.get(
    "/{motion_id}/preview.png",
    response_class=Response,
    summary="A still preview: key poses and the root path",
    responses={**_binary("image/png", "the preview image"), **problems(401, 404, 422)},
)
def preview_png(
    motion_id: uuid.UUID,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    poses: Annotated[int, Query(ge=1, le=16, description="how many key poses")] = 8,
) -> Response:
    """A strip of key poses seen from the side (walking left to right) above a top view of the
    root path, as PNG."""
    export = service.export_motion(
        session=session, blobs=blobs, tenant=tenant, motion_id=motion_id, fmt=FORMATS["png"], poses=poses
    )
    return _send(export, inline=True)


@router.get(
    "/{motion_id}/preview.gif",
    response_class=Response,
    summary="An animated preview: stick figures from the side and the front",
    responses={**_binary("image/gif", "the looping animation"), **problems(401, 404, 422)},
)
def preview_gif(
    motion_id: uuid.UUID,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    fps: Annotated[float, Query(gt=0, le=30, description="frames per second of the GIF")] = 15.0,
    size: Annotated[int, Query(ge=64, le=640, description="pixels per view (the GIF is 2 views wide)")] = 320,
) -> Response:
    """The clip as a looping GIF: the figure from the side and from the front, the camera
    following it."""
    export = service.export_motion(
        session=session,
        blobs=blobs,
        tenant=tenant,
        motion_id=motion_id,
        fmt=FORMATS["gif"],
        fps=fps,
        size=size,
    )
    return _send(export, inline=True)
