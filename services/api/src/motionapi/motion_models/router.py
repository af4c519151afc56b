"""/v1/models: train (a job), list, report, synthesise; /v1/units: the units they were trained on."""

from __future__ import annotations

import json
import uuid
from typing import Annotated, Literal

from fastapi import APIRouter, Header, Query, Response, status

from motionapi.deps import ModelsDep, QueueDep, SessionDep, SettingsDep, TenantDep
from motionapi.formats import FORMATS, negotiate
from motionapi.jobs.schemas import JOB_EXAMPLE, JobOut
from motionapi.motion_models import service
from motionapi.motion_models.schemas import (
    MODEL_EXAMPLE,
    ModelDetail,
    ModelOut,
    ModelPage,
    SynthesizeRequest,
    TrainRequest,
    UnitList,
    UnitOut,
)
from motionapi.openapi import example, problems
from motionapi.pagination import Limit, Offset
from motionmodel.io.export import encode_motion

# One router for the resource: /v1/models and its read-only view /v1/units (what the models
# were trained on), so the prefix is on each path.
router = APIRouter(prefix="/v1", tags=["models"])

BVH_SAMPLE = "HIERARCHY\nROOT joint_Root\n{\n..."
SYNTH_FORMATS = ("bvh", "glb", "gif", "png", "zip")


@router.post(
    "/models",
    status_code=status.HTTP_202_ACCEPTED,
    response_model=JobOut,
    summary="Train a deformable motion model in the background",
    responses={
        **example(202, "the queued training job", {**JOB_EXAMPLE, "kind": "models.train", "state": "queued"}),
        **problems(401, 422, 503),
    },
)
def start_training(
    body: TrainRequest,
    response: Response,
    session: SessionDep,
    queue: QueueDep,
    tenant: TenantDep,
    settings: SettingsDep,
) -> JobOut:
    """Train on the given motions (or every motion with a label): cut into gait cycles, align
    by segment-wise DTW, geometry and timing PCA, named knobs. Poll `GET /v1/jobs/{id}` (the
    `Location` header); its stages are units, layout, alignment, pca, knobs, report, and its
    result holds the `model_id`."""
    job = service.start_training(
        session=session,
        queue=queue,
        tenant=tenant,
        request=body,
        callback_allow=settings.callback_allow_list(),
    )
    response.headers["Location"] = f"/v1/jobs/{job.id}"
    return JobOut.of(job)


@router.get(
    "/models",
    response_model=ModelPage,
    summary="List models",
    responses={
        **example(200, "a page of models", {"items": [MODEL_EXAMPLE], "total": 1, "offset": 0, "limit": 50}),
        **problems(401),
    },
)
def list_models(
    session: SessionDep,
    tenant: TenantDep,
    offset: Offset = 0,
    limit: Limit = 50,
    action: Annotated[Literal["walk", "run"] | None, Query(description="only models of this action")] = None,
) -> ModelPage:
    """The tenant's trained models, newest first."""
    page = service.list_models(session=session, tenant=tenant, offset=offset, limit=limit, action=action)
    return ModelPage(items=[ModelOut.of(r) for r in page.items], total=page.total, offset=offset, limit=limit)


@router.get(
    "/models/{model_id}",
    response_model=ModelDetail,
    summary="Get a model and its training report",
    responses={
        **example(200, "the model", {**MODEL_EXAMPLE, "report": {"m": 9, "knobs": []}}),
        **problems(401, 404),
    },
)
def get_model(model_id: uuid.UUID, session: SessionDep, tenant: TenantDep) -> ModelDetail:
    """The model's summary and report: unit count, m and n, explained-variance curves, knobs
    with R^2 and training ranges, and the reconstruction error (cm) when computed."""
    return ModelDetail.of(service.get_model(session=session, tenant=tenant, model_id=model_id))


@router.post(
    "/models/{model_id}/synthesize",
    response_class=Response,
    summary="Synthesise a motion as BVH, GLB, GIF, PNG or a zip of BVH",
    responses={
        200: {
            "description": "the motion in the negotiated format (BVH unless asked otherwise)",
            "content": {
                "application/x-bvh": {"example": BVH_SAMPLE},
                **{
                    FORMATS[f].media_type: {"schema": {"type": "string", "format": "binary"}}
                    for f in SYNTH_FORMATS[1:]
                },
            },
        },
        **problems(401, 404, 406, 422),
    },
)
def synthesize(
    model_id: uuid.UUID,
    body: SynthesizeRequest,
    session: SessionDep,
    models: ModelsDep,
    tenant: TenantDep,
    requested: Annotated[
        str | None,
        Query(alias="format", description="bvh (default), glb, gif, png, or zip (one BVH per character)"),
    ] = None,
    accept: Annotated[
        str | None, Header(description="model/gltf-binary, application/x-bvh, image/gif, ...")
    ] = None,
) -> Response:
    """Synchronously: knobs (`{"speed": 1.2}`), raw `alpha`/`beta`, or a prior draw (`seed`),
    `cycles` or `steps`, and constraints (`to` [x, z] metres, end `heading` degrees,
    `duration` seconds). The root starts above `start` facing `start_heading` (default the
    origin, +Z). Unknown knobs and values outside a knob's range are a 422 naming what is
    allowed. The header `X-MotionModel-Synthesis` carries frames, pieces, the Mahalanobis
    distance and constraint errors as JSON. The format is `?format=` or else the best match
    of `Accept`: BVH (character 1), GLB (every character, skinned and animated), a GIF or PNG
    preview, or a zip of one BVH per character; anything else is a 406."""
    fmt = negotiate(requested, accept, SYNTH_FORMATS, "bvh")
    motions, facts = service.synthesize_motions(
        session=session, cache=models, tenant=tenant, model_id=model_id, request=body
    )
    return Response(
        content=encode_motion(motions, fmt.name),
        media_type=fmt.media_type,
        headers={"X-MotionModel-Synthesis": json.dumps(facts, separators=(",", ":"))},
    )


@router.get(
    "/units",
    response_model=UnitList,
    summary="List motion units",
    responses={
        **example(
            200,
            "the units of the tenant's models",
            {
                "items": [
                    {
                        "action": "walk",
                        "label_sequence": ["left_foot_strike"],
                        "instances": 227,
                        "takes": 34,
                        "model_id": MODEL_EXAMPLE["id"],
                    }
                ]
            },
        ),
        **problems(401),
    },
)
def list_units(session: SessionDep, tenant: TenantDep) -> UnitList:
    """Every unit a model was trained on: its action, keyframe-label sequence (for a walk,
    left foot landing to left foot landing) and how many instances from how many takes."""
    return UnitList(items=[UnitOut(**u) for u in service.list_units(session=session, tenant=tenant)])
