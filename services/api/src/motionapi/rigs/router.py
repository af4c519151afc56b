"""/v1/rigs: upload a skeleton (BVH or GLB) to receive motion on, list (built-in ones too), get, delete."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, File, Form, Request, Response, UploadFile, status

from motionapi.deps import (
    BlobsDep,
    RuntimeDep,
    SessionDep,
    SettingsDep,
    TenantDep,
    require_multipart,
    upload_of,
)
from motionapi.openapi import example, problems
from motionapi.pagination import Limit, Offset
from motionapi.rigs import service
from motionapi.rigs.schemas import RIG_DETAIL_EXAMPLE, RIG_EXAMPLE, RigDetail, RigOut, RigPage

router = APIRouter(prefix="/v1/rigs", tags=["rigs"])


@router.post(
    "",
    status_code=status.HTTP_201_CREATED,
    response_model=RigDetail,
    operation_id="uploadRig",
    summary="Upload a rig",
    responses={
        **example(201, "the stored rig, its joints and the map it will use", RIG_DETAIL_EXAMPLE),
        **problems(401, 413, 415, 422),
    },
)
def upload_rig(
    request: Request,
    response: Response,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    settings: SettingsDep,
    file: Annotated[
        UploadFile, File(description="a BVH file (its hierarchy; frames optional) or a GLB with a skin")
    ],
    joint_map: Annotated[
        str | None,
        Form(
            max_length=65536,
            description='JSON: rig joint -> the body part it plays, as a role ("left_thigh") or a known '
            'family\'s joint name ("LeftUpLeg", "UpperLeg_L"), for joints the names do not match',
        ),
    ] = None,
    name: Annotated[
        str | None, Form(max_length=255, description="the rig's name; the file's stem by default")
    ] = None,
) -> RigDetail:
    """Upload a skeleton to receive motion on: a BVH (its hierarchy; the MOTION section may be
    empty or left out: then undriven joints hold the rest pose, else the first frame) or a GLB
    (its first skin's joints and bind pose). The joints are matched to body parts by their
    names (Bandai, CMU, Mixamo, Perception Neuron, iClone, ASF, Unreal) and the torso's
    structure; `joint_map` names the rest. A file that is malformed (file, line and reason in
    `errors`), a map naming joints the rig lacks, or a rig without a joint for every required
    part (hips, chest, head, upper arms, forearms, hands, thighs, shins, feet) is a 422, and
    nothing is stored. Then ask any output with `rig=<id>`.
    `curl -H "Authorization: Bearer $KEY" -F file=@character.bvh .../v1/rigs`"""
    require_multipart(request, what="the rig file", example="file=@rig.bvh")
    row = service.upload_rig(
        session=session,
        blobs=blobs,
        tenant=tenant,
        upload=upload_of(file),
        joint_map=joint_map,
        name=name,
        quota_bytes=settings.tenant_quota_bytes or None,
    )
    response.headers["Location"] = f"/v1/rigs/{row.id}"
    return RigDetail.of(service.RigEntry(row=row))


@router.get(
    "",
    response_model=RigPage,
    operation_id="listRigs",
    summary="List rigs",
    responses={
        **example(200, "a page of rigs", {"items": [RIG_EXAMPLE], "total": 1, "offset": 0, "limit": 50}),
        **problems(401),
    },
)
def list_rigs(
    session: SessionDep, tenant: TenantDep, runtime: RuntimeDep, offset: Offset = 0, limit: Limit = 50
) -> RigPage:
    """The built-in rigs (`builtin:bandai`, `builtin:cmu`, `builtin:mixamo`, ...: those whose
    skeleton files this server has), then the tenant's own, oldest first."""
    entries, total = service.list_rigs(
        session=session,
        tenant=tenant,
        cache=runtime.rigs,
        data_dir=runtime.settings.data_dir,
        offset=offset,
        limit=limit,
    )
    return RigPage(items=[RigOut.of(e) for e in entries], total=total, offset=offset, limit=limit)


@router.get(
    "/{rig_id}",
    response_model=RigDetail,
    operation_id="getRig",
    summary="Get a rig",
    responses={**example(200, "the rig", RIG_DETAIL_EXAMPLE), **problems(401, 404)},
)
def get_rig(rig_id: str, session: SessionDep, tenant: TenantDep, runtime: RuntimeDep) -> RigDetail:
    """A rig's joints, naming family, leg length and the role -> joint map every retargeting
    onto it uses. Another tenant's id is a 404."""
    entry = service.get_rig(
        session=session, tenant=tenant, cache=runtime.rigs, data_dir=runtime.settings.data_dir, rig_id=rig_id
    )
    return RigDetail.of(entry)


@router.delete(
    "/{rig_id}",
    status_code=status.HTTP_204_NO_CONTENT,
    response_class=Response,
    operation_id="deleteRig",
    summary="Delete a rig",
    responses={**example(204, "deleted", None), **problems(401, 404, 409)},
)
def delete_rig(rig_id: str, session: SessionDep, blobs: BlobsDep, tenant: TenantDep) -> Response:
    """Delete an uploaded rig and its file; a built-in rig is a 409."""
    service.delete_rig(session=session, blobs=blobs, tenant=tenant, rig_id=rig_id)
    return Response(status_code=204)
