"""/v1/trajectories: upload pedestrian paths directly (ETH/UCY, ``frame id x y``, MOT), read them back."""

from __future__ import annotations

import uuid
from typing import Annotated, Any

from fastapi import APIRouter, File, Form, Request, Response, UploadFile, status

from motionapi import idempotency
from motionapi.deps import (
    BlobsDep,
    SessionDep,
    SettingsDep,
    TenantDep,
    optional_upload,
    require_multipart,
    upload_of,
)
from motionapi.openapi import example, problems
from motionapi.trajectories import service
from motionapi.trajectories.schemas import TRAJECTORY_SET_EXAMPLE, TrajectorySetOut

router = APIRouter(prefix="/v1/trajectories", tags=["videos"])


@router.post(
    "",
    operation_id="uploadTrajectories",
    status_code=status.HTTP_201_CREATED,
    response_model=TrajectorySetOut,
    summary="Upload pedestrian paths",
    responses={
        **example(201, "the stored paths", TRAJECTORY_SET_EXAMPLE),
        **problems(401, 413, 422),
    },
)
def upload_trajectories(
    request: Request,
    response: Response,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    fingerprint: idempotency.FingerprintDep,
    settings: SettingsDep,
    file: Annotated[
        UploadFile, File(description="an ETH obsmat.txt, a UCY .vsp, frame-id-x-y text or MOT text")
    ],
    format: Annotated[
        str, Form(description="auto, eth, ucy, frame-id-x-y, mot or tracks-json (auto: by name and columns)")
    ] = "auto",
    vsp_to_world: Annotated[
        UploadFile | None, File(description="for a .vsp: the 3x3 spline-to-world matrix, for metres")
    ] = None,
    name: Annotated[str | None, Form(max_length=255, description="a name; the file name by default")] = None,
    idempotency_key: idempotency.KeyHeader = None,
) -> TrajectorySetOut:
    """Paths for people who already have them. The file is parsed at once; a bad one gets a 422
    naming its line, and nothing is stored."""
    require_multipart(request, what="the file", example="file=@obsmat.txt")

    def run() -> Any:
        row = service.upload_trajectories(
            session=session,
            quota_bytes=settings.tenant_quota_bytes or None,
            blobs=blobs,
            tenant=tenant,
            upload=upload_of(file),
            fmt=format,
            vsp_to_world=optional_upload(vsp_to_world),
            name=name,
        )
        response.headers["Location"] = f"/v1/trajectories/{row.id}"
        return TrajectorySetOut.of(row)

    return idempotency.once(
        session=session,
        tenant=tenant,
        key=idempotency_key,
        fingerprint=fingerprint,
        operation="POST /v1/trajectories",
        response=response,
        status=201,
        run=run,
    )


@router.get(
    "/{set_id}",
    operation_id="getTrajectories",
    response_model=TrajectorySetOut,
    summary="Get uploaded paths' summary",
    responses={**example(200, "the paths' summary", TRAJECTORY_SET_EXAMPLE), **problems(401, 404)},
)
def get_trajectories(set_id: uuid.UUID, session: SessionDep, tenant: TenantDep) -> TrajectorySetOut:
    """How many paths, over which frames, in which units."""
    return TrajectorySetOut.of(service.get_trajectory_set(session=session, tenant=tenant, set_id=set_id))


@router.get(
    "/{set_id}/tracks",
    operation_id="getTrajectoryTracks",
    response_class=Response,
    summary="Download uploaded paths as tracks JSON",
    responses={**example(200, "tracks JSON", {"format": "motionmodel.tracks/1"}), **problems(401, 404)},
)
def get_trajectory_tracks(
    set_id: uuid.UUID, session: SessionDep, blobs: BlobsDep, tenant: TenantDep
) -> Response:
    """The paths in the same JSON format as a tracked video's tracks."""
    data = service.trajectory_tracks(session=session, blobs=blobs, tenant=tenant, set_id=set_id)
    return Response(data, media_type="application/json")
