"""/v1/motions: upload, list, get, download (BVH, GLB, FBX, previews; on a rig), relabel, delete, import."""

from __future__ import annotations

import uuid
from typing import Annotated, Any

from fastapi import APIRouter, File, Form, Query, Request, Response, UploadFile, status

from motionapi import idempotency
from motionapi.deps import (
    BlobsDep,
    FBXDep,
    QueueDep,
    ReadsDep,
    SessionDep,
    SettingsDep,
    TenantDep,
    optional_upload,
    require_multipart,
    upload_of,
)
from motionapi.formats import FORMATS, Export
from motionapi.jobs.schemas import JOB_EXAMPLE, JobOut
from motionapi.motions import service
from motionapi.motions.schemas import MOTION_EXAMPLE, KeyframesBody, MotionOut, MotionPage, MotionPatch
from motionapi.openapi import binary, example, problems
from motionapi.pagination import Limit, Offset
from motionapi.rigs.target import TargetRigDep
from motionstore.callbacks import MAX_URL_LENGTH

router = APIRouter(prefix="/v1/motions", tags=["motions"])


@router.post(
    "",
    operation_id="uploadMotion",
    status_code=status.HTTP_201_CREATED,
    response_model=MotionOut,
    summary="Upload a motion clip",
    responses={
        **example(201, "the stored motion and its summary", MOTION_EXAMPLE),
        **example(200, "these exact bytes are already stored: the existing motion", MOTION_EXAMPLE),
        **problems(401, 413, 415, 422),
    },
)
def upload_motion(
    request: Request,
    response: Response,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    fingerprint: idempotency.FingerprintDep,
    settings: SettingsDep,
    file: Annotated[UploadFile | None, File(description="a BVH file")] = None,
    asf: Annotated[UploadFile | None, File(description="an ASF skeleton (with `amc`)")] = None,
    amc: Annotated[UploadFile | None, File(description="an AMC motion (with `asf`)")] = None,
    labels: Annotated[list[str], Form(description="labels, e.g. the action name; repeat the field")] = [],  # noqa: B006
    name: Annotated[
        str | None, Form(max_length=255, description="the motion's name; the file's stem by default")
    ] = None,
    idempotency_key: idempotency.KeyHeader = None,
) -> MotionOut:
    """Upload one BVH file (part `file`), or an ASF skeleton with its AMC motion (parts `asf` and
    `amc`). The clip is parsed and validated; a bad file gets a 422 naming the line and the
    reason, and nothing is stored. The same bytes uploaded again answer 200 with the motion
    already stored. With `Idempotency-Key`, a retried request gets the first one's response.
    `curl -H "Authorization: Bearer $KEY" -F file=@walk.bvh .../v1/motions`
    """
    require_multipart(request, what="the file", example="file=@clip.bvh")

    def run() -> Any:
        motion, created = service.upload_motion(
            session=session,
            quota_bytes=settings.tenant_quota_bytes or None,
            blobs=blobs,
            tenant=tenant,
            bvh=optional_upload(file),
            asf=optional_upload(asf),
            amc=optional_upload(amc),
            labels=labels,
            name=name,
        )
        response.headers["Location"] = f"/v1/motions/{motion.id}"
        if not created:
            response.status_code = status.HTTP_200_OK
        return MotionOut.of(motion)

    return idempotency.once(
        session=session,
        tenant=tenant,
        key=idempotency_key,
        fingerprint=fingerprint,
        operation="POST /v1/motions",
        response=response,
        status=201,
        run=run,
    )


@router.post(
    ":batch",
    operation_id="importMotions",
    status_code=status.HTTP_202_ACCEPTED,
    response_model=JobOut,
    summary="Import a zip of clips in the background",
    responses={
        **example(202, "the queued import job", {**JOB_EXAMPLE, "state": "queued", "progress": 0.0}),
        **problems(401, 413, 415, 422, 503),
    },
)
def batch_import(
    request: Request,
    response: Response,
    session: SessionDep,
    blobs: BlobsDep,
    queue: QueueDep,
    tenant: TenantDep,
    fingerprint: idempotency.FingerprintDep,
    settings: SettingsDep,
    archive: Annotated[UploadFile, File(description="a zip of .bvh files")],
    labels: Annotated[list[str], Form(description="labels given to every imported clip")] = [],  # noqa: B006
    callback_url: Annotated[
        str | None,
        Form(
            max_length=MAX_URL_LENGTH,
            description="POSTed a signed JSON body when the job ends (public http(s))",
        ),
    ] = None,
    idempotency_key: idempotency.KeyHeader = None,
) -> JobOut:
    """Upload a zip of BVH clips; a job imports them in the worker. Poll `GET /v1/jobs/{id}`
    (the `Location` header) for progress; the result lists each file's motion id or error.
    Member paths that could escape the archive (`../x`, `/etc/x`) reject the whole upload."""
    require_multipart(request, what="the file", example="file=@clip.bvh")

    def run() -> Any:
        job = service.start_batch_import(
            session=session,
            quota_bytes=settings.tenant_quota_bytes or None,
            blobs=blobs,
            queue=queue,
            tenant=tenant,
            archive=upload_of(archive),
            labels=labels,
            callback_url=callback_url,
            callback_allow=settings.callback_allow_list(),
            max_files=settings.max_batch_files,
            max_uncompressed_bytes=settings.max_batch_uncompressed_bytes,
        )
        response.headers["Location"] = f"/v1/jobs/{job.id}"
        return JobOut.of(job)

    return idempotency.once(
        session=session,
        tenant=tenant,
        key=idempotency_key,
        fingerprint=fingerprint,
        operation="POST /v1/motions:batch",
        response=response,
        status=202,
        run=run,
    )


@router.get(
    "",
    operation_id="listMotions",
    response_model=MotionPage,
    summary="List motions",
    responses={
        **example(
            200, "a page of motions", {"items": [MOTION_EXAMPLE], "total": 1, "offset": 0, "limit": 50}
        ),
        **problems(401),
    },
)
def list_motions(
    session: SessionDep,
    tenant: TenantDep,
    offset: Offset = 0,
    limit: Limit = 50,
    label: Annotated[str | None, Query(description="only motions with this label")] = None,
    skeleton: Annotated[str | None, Query(description="only motions with this skeleton fingerprint")] = None,
    job_id: Annotated[uuid.UUID | None, Query(description="only motions imported by this job")] = None,
) -> MotionPage:
    """The tenant's motions, oldest first, filtered by label, skeleton or importing job."""
    page = service.list_motions(
        session=session,
        tenant=tenant,
        offset=offset,
        limit=limit,
        label=label,
        skeleton=skeleton,
        job_id=job_id,
    )
    return MotionPage(
        items=[MotionOut.of(m) for m in page.items], total=page.total, offset=offset, limit=limit
    )


@router.get(
    "/{motion_id}",
    operation_id="getMotion",
    response_model=MotionOut,
    summary="Get a motion",
    responses={**example(200, "the motion", MOTION_EXAMPLE), **problems(401, 404)},
)
def get_motion(motion_id: uuid.UUID, reads: ReadsDep, tenant: TenantDep) -> Response:
    """One motion with its summary. Another tenant's id is a 404."""
    motion = MotionOut.of(service.get_motion(reads=reads, tenant=tenant, motion_id=motion_id))
    # Serialised here: returned as a model, FastAPI would validate it again against
    # response_model (which stays, for the documented schema) before serialising it.
    return Response(motion.model_dump_json(), media_type="application/json")


@router.get(
    "/{motion_id}/bvh",
    operation_id="downloadMotionBvh",
    response_class=Response,
    summary="Download a motion as BVH",
    responses={
        **binary(200, "the BVH text", FORMATS["bvh"].media_type),
        **problems(401, 404, 422),
    },
)
def download_bvh(
    motion_id: uuid.UUID,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    rig: TargetRigDep,
    rotation_order: Annotated[
        str | None,
        Query(pattern="^(XYZ|XZY|YXZ|YZX|ZXY|ZYX)$", description="rewrite every joint in this Euler order"),
    ] = None,
    fps: Annotated[float | None, Query(gt=0, le=1000, description="resample to this frame rate")] = None,
) -> Response:
    """The clip as BVH: the uploaded bytes as they were (ASF/AMC uploads as converted BVH), or
    rewritten in another rotation order and/or frame rate, or performed by another `rig`."""
    if rotation_order is not None or fps is not None or rig is not None:
        export = service.export_motion(
            session=session,
            blobs=blobs,
            tenant=tenant,
            motion_id=motion_id,
            fmt=FORMATS["bvh"],
            rotation_order=rotation_order,
            bvh_fps=fps,
            rig=rig,
        )
        return Response(
            export.data,
            media_type="application/x-bvh",
            headers={"Content-Disposition": f'attachment; filename="{export.filename}"'},
        )
    motion, data = service.motion_bvh(session=session, blobs=blobs, tenant=tenant, motion_id=motion_id)
    filename = "".join(c if c.isalnum() or c in "-_." else "_" for c in motion.name) or "motion"
    return Response(
        data,
        media_type="application/x-bvh",
        headers={"Content-Disposition": f'attachment; filename="{filename}.bvh"'},
    )


@router.patch(
    "/{motion_id}",
    operation_id="updateMotion",
    response_model=MotionOut,
    summary="Rename or relabel a motion",
    responses={**example(200, "the updated motion", MOTION_EXAMPLE), **problems(401, 404, 422)},
)
def patch_motion(
    motion_id: uuid.UUID, body: MotionPatch, session: SessionDep, tenant: TenantDep
) -> MotionOut:
    """Set the name and/or replace the labels (e.g. the action name)."""
    return MotionOut.of(
        service.update_motion(
            session=session, tenant=tenant, motion_id=motion_id, name=body.name, labels=body.labels
        )
    )


@router.delete(
    "/{motion_id}",
    operation_id="deleteMotion",
    status_code=status.HTTP_204_NO_CONTENT,
    response_class=Response,
    summary="Delete a motion",
    responses={**example(204, "deleted", None), **problems(401, 404)},
)
def delete_motion(motion_id: uuid.UUID, session: SessionDep, blobs: BlobsDep, tenant: TenantDep) -> Response:
    """Delete the motion and its stored BVH."""
    service.delete_motion(session=session, blobs=blobs, tenant=tenant, motion_id=motion_id)
    return Response(status_code=204)


def _send(export: Export, *, inline: bool = False) -> Response:
    disposition = "inline" if inline else "attachment"
    return Response(
        export.data,
        media_type=export.format.media_type,
        headers={"Content-Disposition": f'{disposition}; filename="{export.filename}"'},
    )


@router.get(
    "/{motion_id}/glb",
    operation_id="downloadMotionGlb",
    response_class=Response,
    summary="Download a motion as GLB (binary glTF 2.0)",
    responses={
        **binary(200, "a skinned, animated figure", FORMATS["glb"].media_type),
        **problems(401, 404, 422),
    },
)
def download_glb(
    motion_id: uuid.UUID, session: SessionDep, blobs: BlobsDep, tenant: TenantDep, rig: TargetRigDep
) -> Response:
    """The clip as a GLB file: one node per joint, a skin and a box mesh per bone so viewers show a
    figure, one animation (every joint's rotation, the root's translation, LINEAR, seconds).
    Metres, +Y up, facing +Z. Opens in Blender, three.js, Babylon.js and glTF viewers."""
    fmt = FORMATS["glb"]
    return _send(
        service.export_motion(
            session=session, blobs=blobs, tenant=tenant, motion_id=motion_id, fmt=fmt, rig=rig
        )
    )


@router.get(
    "/{motion_id}/fbx",
    response_class=Response,
    operation_id="downloadMotionFbx",
    summary="Download a motion as FBX (binary FBX 7.4, made by Blender)",
    responses={
        **binary(200, "a skinned, animated armature, every frame keyed", "model/vnd.autodesk.fbx"),
        **problems(401, 404, 422, 503, 504),
    },
)
def download_fbx(
    motion_id: uuid.UUID,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    fbx: FBXDep,
    rig: TargetRigDep,
) -> Response:
    """The clip as FBX: one armature with a bone per joint and its mesh skinned to it, the
    animation baked at every frame; Y up, metres (Unity, Unreal, Maya and Blender import it).
    Made by Blender headless in seconds, on a bounded pool: when every converter is busy the
    answer is a 503 with Retry-After, past the server's time limit a 504."""
    return _send(
        service.export_motion(
            session=session,
            blobs=blobs,
            tenant=tenant,
            motion_id=motion_id,
            fmt=FORMATS["fbx"],
            rig=rig,
            fbx=fbx,
        )
    )


@router.get(
    "/{motion_id}/preview.png",
    operation_id="getMotionPreviewPng",
    response_class=Response,
    summary="A still preview: key poses and the root path",
    responses={**binary(200, "the preview image", FORMATS["png"].media_type), **problems(401, 404, 422)},
)
def preview_png(
    motion_id: uuid.UUID,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    rig: TargetRigDep,
    poses: Annotated[int, Query(ge=1, le=16, description="how many key poses")] = 8,
) -> Response:
    """A strip of key poses seen from the side (walking left to right) above a top view of the
    root path, as PNG."""
    export = service.export_motion(
        session=session,
        blobs=blobs,
        tenant=tenant,
        motion_id=motion_id,
        fmt=FORMATS["png"],
        poses=poses,
        rig=rig,
    )
    return _send(export, inline=True)


@router.get(
    "/{motion_id}/preview.gif",
    operation_id="getMotionPreviewGif",
    response_class=Response,
    summary="An animated preview: stick figures from the side and the front",
    responses={**binary(200, "the looping animation", FORMATS["gif"].media_type), **problems(401, 404, 422)},
)
def preview_gif(
    motion_id: uuid.UUID,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    rig: TargetRigDep,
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
        rig=rig,
    )
    return _send(export, inline=True)


@router.put(
    "/{motion_id}/keyframes",
    operation_id="setMotionKeyframes",
    response_model=KeyframesBody,
    summary="Label a motion's keyframes",
    responses={
        **example(200, "the stored keyframes", {"keyframes": [{"frame": 31, "label": "left_foot_strike"}]}),
        **problems(401, 404, 422),
    },
)
def put_keyframes(
    motion_id: uuid.UUID, body: KeyframesBody, session: SessionDep, tenant: TenantDep
) -> KeyframesBody:
    """Replace the motion's labelled keyframes (exemplars for semi-automatic labelling: the
    same labels are then found on other clips by the Lee et al. frame distance). Frames
    beyond the clip are a 422."""
    stored = service.put_keyframes(session=session, tenant=tenant, motion_id=motion_id, body=body)
    return KeyframesBody.model_validate({"keyframes": stored})
