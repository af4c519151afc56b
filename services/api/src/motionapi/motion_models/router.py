"""/v1/models: train (a job), list, report, synthesise; /v1/units: the units they were trained on."""

from __future__ import annotations

import json
import uuid
from typing import Annotated, Any

from fastapi import APIRouter, Header, Query, Response, status
from fastapi.responses import JSONResponse

from motionapi import idempotency
from motionapi.deps import QueueDep, RuntimeDep, SessionDep, SettingsDep, TenantDep
from motionapi.exports import encode_output
from motionapi.formats import FORMATS, negotiate, wants_json
from motionapi.jobs.schemas import JOB_EXAMPLE, JobOut
from motionapi.motion_models import service
from motionapi.motion_models.schemas import (
    MODEL_EXAMPLE,
    ModelDetail,
    ModelOut,
    ModelPage,
    SynthesizeRequest,
    TrainableAction,
    TrainRequest,
    UnitList,
    UnitOut,
)
from motionapi.openapi import binary_content, example, problems
from motionapi.pagination import Limit, Offset
from motionapi.problem_examples import UNNATURAL_EXAMPLE
from motionapi.rigs.target import TargetRigDep, on_rig
from motionapi.viewer import viewer_url

# One router for the resource: /v1/models and its read-only view /v1/units (what the models
# were trained on), so the prefix is on each path.
router = APIRouter(prefix="/v1", tags=["models"])

BVH_SAMPLE = "HIERARCHY\nROOT joint_Root\n{\n..."
SYNTH_FORMATS = ("bvh", "glb", "fbx", "gif", "png", "zip")
SYNTHESIS_FACTS_EXAMPLE: dict[str, Any] = {
    "frames": 137,
    "fps": 30.0,
    "pieces": 5,
    "characters": 1,
    "mahalanobis": 0.46,
    "constraint_errors": {"end_position_m": 1e-05},
    "quality": {
        "natural": True,
        "problems": [],
        "speed_mps": 0.99,
        "pelvis_accel_p99": 4.4,
        "joint_accel_p99": 20.1,
        "pelvis_accel_ratio": 0.5,
        "joint_accel_ratio": 0.73,
        "pelvis_accel_ratio_to_median": 0.56,
        "joint_accel_ratio_to_median": 0.76,
        "skating": 0.0,
        "skating_limit": 0.019,
        "foot_plant_residual_m": 0.058,
        "mahalanobis": 0.46,
        "mahalanobis_limit": 7.0,
        "constraint_errors": {"end_position_m": 1e-05},
    },
    "links": {"viewer": "/viewer?src=/v1/models/0b7c5d4e-1111-4a2b-9c3d-5e6f7a8b9c0d/synthesize&body=%7B%7D"},
}


@router.post(
    "/models",
    operation_id="trainModel",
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
    fingerprint: idempotency.FingerprintDep,
    settings: SettingsDep,
    idempotency_key: idempotency.KeyHeader = None,
) -> JobOut:
    """Train a model of `action` on the given motions (or every motion with a label). A gait is
    cut into cycles; any other action (a gait's start, standing, a gesture with its side)
    becomes one unit per take, from standing to standing. Then segment-wise DTW, geometry and
    timing PCA, and the named knobs of a gait. Poll `GET /v1/jobs/{id}` (the `Location`
    header): its stages are units, layout, alignment, pca, knobs, report, and its result holds
    the `model_id`. A job whose takes do not show the action fails with the reason. A model
    of one or two takes is `few_takes`."""
    return idempotency.job_once(
        session=session,
        tenant=tenant,
        key=idempotency_key,
        fingerprint=fingerprint,
        operation="POST /v1/models",
        response=response,
        start=lambda: service.start_training(
            session=session,
            queue=queue,
            tenant=tenant,
            request=body,
            callback_allow=settings.callback_allow_list(),
        ),
    )


@router.get(
    "/models",
    operation_id="listModels",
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
    action: Annotated[TrainableAction | None, Query(description="only models of this action")] = None,
) -> ModelPage:
    """The tenant's trained models, newest first."""
    page = service.list_models(
        session=session,
        tenant=tenant,
        offset=offset,
        limit=limit,
        action=None if action is None else action.value,
    )
    return ModelPage(items=[ModelOut.of(r) for r in page.items], total=page.total, offset=offset, limit=limit)


@router.get(
    "/models/{model_id}",
    operation_id="getModel",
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
    operation_id="synthesize",
    response_class=Response,
    summary="Synthesise a motion as BVH, GLB, FBX, GIF, PNG or a zip of BVH",
    responses={
        200: {
            "description": "the motion in the negotiated format (BVH unless asked otherwise), or "
            "with `?format=json` its facts and quality report alone",
            # The motion formats first: a generated client reads the body as bytes in any format.
            "content": {
                **binary_content(*(FORMATS[f].media_type for f in SYNTH_FORMATS)),
                "application/json": {"schema": {"type": "object"}, "example": SYNTHESIS_FACTS_EXAMPLE},
            },
        },
        **problems(401, 404, 406, 422, 503, 504, more={422: {"unnatural-motion": UNNATURAL_EXAMPLE}}),
    },
)
def synthesize(
    model_id: uuid.UUID,
    body: SynthesizeRequest,
    # The runtime rather than a session, the reader, the cache and the FBX pool as dependencies
    # of their own: solving those nodes cost each synthesis about as much as writing its BVH header.
    runtime: RuntimeDep,
    tenant: TenantDep,
    rig: TargetRigDep,
    requested: Annotated[
        str | None,
        Query(
            alias="format",
            description="bvh (default), glb, fbx, gif, png, zip (one BVH per character), or json "
            "(the facts and quality report alone)",
        ),
    ] = None,
    accept: Annotated[
        str | None,
        Header(description="model/gltf-binary, model/vnd.autodesk.fbx, application/x-bvh, image/gif, ..."),
    ] = None,
) -> Response:
    """Synchronously: knobs (`{"speed": 1.2}`), raw `alpha`/`beta`, or a prior draw (`seed`),
    `cycles` or `steps`, and constraints (`to` [x, z] metres, end `heading` degrees,
    `duration` seconds). The root starts above `start` facing `start_heading` (default the
    origin, +Z). Unknown knobs and values outside a knob's range are a 422 naming what is
    allowed; so is a target the model's steps cannot reach ("4 steps reach at most 4.1 m").
    Every output is judged against the model's training takes (acceleration p99 of the pelvis
    and of all joints, foot skating, plant drift, Mahalanobis, constraint residuals): one that
    fails is a 422 `/problems/unnatural-motion` carrying the report, unless `allow_unnatural`.
    The header `X-MotionModel-Synthesis` carries frames, pieces, the Mahalanobis distance,
    constraint errors and the quality report as JSON; `?format=json` (or `Accept:
    application/json`) answers that JSON alone, with `links.viewer`, the /viewer page playing
    this very synthesis. Otherwise the format is `?format=` or the best
    match of `Accept`: BVH (character 1), GLB (every character, skinned and animated), FBX
    (the same, by Blender: a 503 with Retry-After when every converter is busy, 504 past the
    time limit), a GIF or PNG preview, or a zip of one BVH per character; anything else is a
    406. With `rig`, every character is performed by that rig (its joints, names and
    proportions; planted feet stay planted)."""
    as_json = requested == "json" or (requested is None and wants_json(accept))
    fmt = None if as_json else negotiate(requested, accept, SYNTH_FORMATS, "bvh")
    motions, facts = service.synthesize_motions(
        sessions=runtime.sessions,
        reads=runtime.reads,
        cache=runtime.models,
        tenant=tenant,
        model_id=model_id,
        request=body,
    )
    if fmt is None:
        src = f"/v1/models/{model_id}/synthesize" + (f"?rig={rig.id}" if rig is not None else "")
        links = {"viewer": viewer_url(src, body.model_dump_json(exclude_defaults=True))}
        return JSONResponse({**facts, "links": links})
    return Response(
        content=encode_output(on_rig(motions, rig), fmt, fbx=runtime.fbx),
        media_type=fmt.media_type,
        headers={"X-MotionModel-Synthesis": json.dumps(facts, separators=(",", ":"))},
    )


@router.get(
    "/units",
    operation_id="listUnits",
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
