"""/v1/commands: play a command script (or plan) per character on a model set."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Body, Header, Query, Response
from fastapi.responses import JSONResponse

from motionapi.commands import service
from motionapi.commands.schemas import (
    EXAMPLE_CAST,
    EXAMPLE_CAST_ZH,
    EXAMPLE_EN,
    EXAMPLE_TWO,
    EXAMPLE_ZH,
    CommandRequest,
)
from motionapi.deps import BlobsDep, ModelsDep, QueueDep, SessionDep, SettingsDep, TenantDep
from motionapi.formats import FORMATS, negotiate, wants_json
from motionapi.jobs.schemas import JOB_EXAMPLE, JobOut
from motionapi.openapi import binary_content, example, problems
from motionapi.rigs.target import TargetRigDep, on_rig
from motionmodel.core.motion import Scene
from motionmodel.io.export import encode_motion
from motionstore.errors import NotAcceptable

router = APIRouter(prefix="/v1/commands", tags=["commands"])

COMMAND_FORMATS = ("bvh", "glb", "zip")
FACTS_HEADER = "X-MotionModel-Command"
COMMAND_FACTS_EXAMPLE: dict[str, Any] = {
    "characters": [
        {
            "name": "character_1",
            "frames": 97,
            "fps": 30.0,
            "ends": "start",
            "timeline": [
                {
                    "label": "walk 4 steps to A",
                    "action": "walk",
                    "start_frame": 0,
                    "end_frame": 96,
                    "steps": 4,
                    "span": [0, 20],
                    "quality": {"natural": True, "problems": []},
                }
            ],
            "quality": {"natural": True, "problems": []},
            "joins": [],
            "plan": {
                "version": 1,
                "script": "walk four steps to A",
                "characters": [
                    {
                        "name": None,
                        "segments": [
                            {"action": "walk", "steps": 4, "target": {"point": "A"}, "span": [0, 20]}
                        ],
                    }
                ],
            },
            "motion_id": "7e57d004-2b97-4e7a-b45f-4f4f2c3b1a10",
            "bvh": "/v1/motions/7e57d004-2b97-4e7a-b45f-4f4f2c3b1a10/bvh",
            "glb": "/v1/motions/7e57d004-2b97-4e7a-b45f-4f4f2c3b1a10/glb",
        }
    ]
}
COMMAND_PROBLEM_EXAMPLE: dict[str, Any] = {
    "type": "/problems/invalid-command",
    "title": "Invalid input",
    "status": 422,
    "detail": "characters/0/script: offset 5 ('fly'): unknown word; understood: walk, run, turn, ...",
    "field": "characters/0/script",
    "character": 0,
    "message": "unknown word",
    "offset": 5,
    "end": 8,
    "word": "fly",
    "path": None,
    "expected": ["walk", "run", "turn"],
    "errors": [{"file": "characters/0/script", "line": None, "column": None, "reason": "unknown word"}],
}


def _respond_async(prefer: str | None) -> bool:
    """RFC 7240 ``Prefer: respond-async``."""
    return prefer is not None and any(p.strip().lower() == "respond-async" for p in prefer.split(","))


@router.post(
    "",
    response_class=Response,
    operation_id="runCommand",
    summary="Play a command script or plan: the motion, its plan and quality, or a job",
    responses={
        200: {
            "description": "the motion in the negotiated format (BVH for one character, a zip of "
            "BVH for several, unless asked otherwise), or with `?format=json` the plans, "
            "timelines and quality reports with links to the stored motions",
            # The motion formats first, as binary strings (a client generator reads the first).
            "content": {
                **binary_content(*(FORMATS[f].media_type for f in COMMAND_FORMATS)),
                "application/json": {"example": COMMAND_FACTS_EXAMPLE},
            },
        },
        **example(202, "a long command's job", {**JOB_EXAMPLE, "kind": "commands.run", "state": "queued"}),
        **problems(401, 404, 406, 503),
        422: {
            "description": "an unknown word, action or point, or a target the steps cannot "
            "reach: where (character, offset, word or JSON path) and what is understood",
            "content": {"application/problem+json": {"example": COMMAND_PROBLEM_EXAMPLE}},
        },
    },
)
def run_command(
    body: Annotated[
        CommandRequest,
        Body(
            openapi_examples={
                "english": {"summary": "walk four steps to A", "value": EXAMPLE_EN},
                "chinese": {"summary": "走四步到达点A (the same command in Chinese)", "value": EXAMPLE_ZH},
                "two characters": {"summary": "a script and a plan, two characters", "value": EXAMPLE_TWO},
                "one script, two characters": {
                    "summary": "A walks to P; B waves (a script naming its characters)",
                    "value": EXAMPLE_CAST,
                },
                "one script, two characters, chinese": {
                    "summary": "小明走到P；小红挥手 (Chinese names, declared)",
                    "value": EXAMPLE_CAST_ZH,
                },
            }
        ),
    ],
    response: Response,
    session: SessionDep,
    models: ModelsDep,
    blobs: BlobsDep,
    queue: QueueDep,
    tenant: TenantDep,
    settings: SettingsDep,
    rig: TargetRigDep,
    requested: Annotated[
        str | None,
        Query(
            alias="format",
            description="bvh (one character), glb (every character), zip (one BVH per character), "
            "or json (plans, timelines, quality reports and links to the stored motions)",
        ),
    ] = None,
    accept: Annotated[str | None, Header(description="application/x-bvh, model/gltf-binary, ...")] = None,
    prefer: Annotated[
        str | None, Header(description="`respond-async` runs the command as a job whatever its length")
    ] = None,
) -> Response:
    """Each character has a `script` (English or Chinese: "walk four steps to A, then run to
    B", "走四步到达点A") or a `plan` (the JSON a script becomes), and starts at `start` facing
    `heading`; `scene` names the points scripts mention; `model_set` (id or name) or `models`
    (action -> model id) say what plays each action. An entry without a `name` may script
    several characters by name ("A walks to P; B waves", "A走到P；B挥手"): each is one motion,
    as if it had its own entry; an entry with only a `name` declares a character for such a
    script (its start and heading; scripts then name declared characters only). Scripts are
    checked first: an unknown word, action, point or character is a 422
    `/problems/invalid-command` with the entry (`character`), the offset, the word and what is
    understood there (a plan's errors carry its JSON `path`).

    A command of at most `MOTIONMODEL_MAX_SYNC_COMMAND_STEPS` estimated steps over all
    characters (24 by default: counted steps as given, a target's distance over 0.5 m, two
    steps a second of a duration) plays in the request: the motion in the format of
    `?format=` or `Accept`, with the plans, timelines and per-segment quality reports in the
    `X-MotionModel-Command` header; `?format=json` stores the motions and answers that JSON
    with their links. A target the steps cannot reach or an unnatural result is a 422 at the
    words. A longer command, or any with `Prefer: respond-async`, is `202` with a job
    (`Location`) whose result lists the stored motions; nothing is stored for one that fails."""
    as_json = requested == "json" or (requested is None and wants_json(accept))
    if not as_json:
        negotiate(requested, accept, COMMAND_FORMATS, "bvh")  # an unoffered format is a 406 before any work
    cast = service.checked_cast(session=session, cache=models, tenant=tenant, request=body)
    several = len(cast.names) > 1
    fmt = None if as_json else negotiate(requested, accept, COMMAND_FORMATS, "zip" if several else "bvh")
    if fmt is not None and fmt.name == "bvh" and several:
        raise NotAcceptable(
            f"BVH holds one character and this command has {len(cast.names)}: ask for zip or glb"
        )
    asked_async = _respond_async(prefer)
    if asked_async or cast.steps() > settings.max_sync_command_steps:
        job = service.start_command_job(
            session=session, queue=queue, tenant=tenant, cast=cast, allow_unnatural=body.allow_unnatural
        )
        headers = {"Location": f"/v1/jobs/{job.id}"}
        if asked_async:
            headers["Preference-Applied"] = "respond-async"
        return JSONResponse(JobOut.of(job).model_dump(mode="json"), status_code=202, headers=headers)
    played = service.play(cast, allow_unnatural=body.allow_unnatural)
    facts = service.facts(cast, played)
    if fmt is None:
        stored = service.store_motions(
            session=session,
            blobs=blobs,
            tenant=tenant,
            played=played,
            quota_bytes=settings.tenant_quota_bytes or None,
        )
        for character, links in zip(facts["characters"], stored, strict=True):
            character.update(links)
        return JSONResponse(facts)
    # On the request's rig, if it names one (the stored motions of ?format=json and of jobs keep
    # the models' skeleton: GET /v1/motions/{id}/bvh?rig= asks them on a rig later).
    motions = on_rig([c.motion for c in played], rig)
    subject = motions[0] if not several else Scene.held(motions, list(cast.names))
    return Response(
        content=encode_motion(subject, fmt.name),
        media_type=fmt.media_type,
        headers={FACTS_HEADER: service.facts_header(facts)},
    )
