"""/v1/model-sets: train a model per action in one job, list, get (by id or name)."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, Response, status

from motionapi import idempotency
from motionapi.deps import QueueDep, SessionDep, SettingsDep, TenantDep
from motionapi.jobs.schemas import JOB_EXAMPLE, JobOut
from motionapi.model_sets import service
from motionapi.model_sets.schemas import MODEL_SET_EXAMPLE, ModelSetOut, ModelSetPage, ModelSetRequest
from motionapi.openapi import example, problems
from motionapi.pagination import Limit, Offset

router = APIRouter(prefix="/v1/model-sets", tags=["models"])


@router.post(
    "",
    status_code=status.HTTP_202_ACCEPTED,
    response_model=JobOut,
    operation_id="createModelSet",
    summary="Train one model per action in one background job",
    responses={
        **example(202, "the queued job", {**JOB_EXAMPLE, "kind": "model-sets.train", "state": "queued"}),
        **problems(401, 422, 503),
    },
)
def create_model_set(
    body: ModelSetRequest,
    response: Response,
    session: SessionDep,
    queue: QueueDep,
    tenant: TenantDep,
    fingerprint: idempotency.FingerprintDep,
    settings: SettingsDep,
    idempotency_key: idempotency.KeyHeader = None,
) -> JobOut:
    """One job trains a model for each action (`labels`: the label is the action's name, or
    `actions`: each with its `label` or `motion_ids`). Poll `GET /v1/jobs/{id}` (the
    `Location` header): its stage names the action in training ("run: alignment"). If any
    action fails the job fails naming each one and why, and nothing is stored; otherwise its
    result holds `model_set_id` and the model id per action. Commands then take the set's id
    or name."""
    return idempotency.job_once(
        session=session,
        tenant=tenant,
        key=idempotency_key,
        fingerprint=fingerprint,
        operation="POST /v1/model-sets",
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
    "",
    response_model=ModelSetPage,
    operation_id="listModelSets",
    summary="List model sets",
    responses={
        **example(
            200, "a page of sets", {"items": [MODEL_SET_EXAMPLE], "total": 1, "offset": 0, "limit": 50}
        ),
        **problems(401),
    },
)
def list_model_sets(
    session: SessionDep, tenant: TenantDep, offset: Offset = 0, limit: Limit = 50
) -> ModelSetPage:
    """The tenant's model sets, newest first."""
    page = service.list_model_sets(session=session, tenant=tenant, offset=offset, limit=limit)
    return ModelSetPage(
        items=[ModelSetOut.of(r) for r in page.items], total=page.total, offset=offset, limit=limit
    )


@router.get(
    "/{model_set}",
    response_model=ModelSetOut,
    operation_id="getModelSet",
    summary="Get a model set by id or name",
    responses={**example(200, "the set", MODEL_SET_EXAMPLE), **problems(401, 404)},
)
def get_model_set(
    model_set: Annotated[str, Path(min_length=1, max_length=255, description="the set's id or name")],
    session: SessionDep,
    tenant: TenantDep,
) -> ModelSetOut:
    """The set's model per action (a name gives the newest set of that name)."""
    return ModelSetOut.of(service.get_model_set(session=session, tenant=tenant, key=model_set))
