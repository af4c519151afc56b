"""Commands: check each character's script or plan against the models, then play it in the
request (short) or queue a job that stores the motions (long).

Every character is parsed (or its plan read) and checked before anything runs, so unknown
words, actions and points are a 422 in the request whatever its length; what only playing
finds (a target its steps cannot reach, an unnatural result) is a 422 of a short command, or
the failure of a long one's job. Nothing is stored for a command that fails.
"""

from __future__ import annotations

import json
import uuid
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sqlalchemy.orm import Session

from motionapi.commands.schemas import CharacterCommand, CommandRequest
from motionapi.commands.workload import estimated_steps
from motionapi.jobs.service import start_job
from motionapi.motion_models.cache import ModelCache
from motionapi.motion_models.service import loaded_model
from motionmodel.analysis.summary import summarize_motion
from motionmodel.errors import CommandError, MotionModelError
from motionmodel.io.bvh import format_bvh
from motionmodel.semantics import Plan, default_vocabulary, parse
from motionmodel.semantics.planner import CHARACTER_SPACING_M, CharacterMotion, ModelSet, plan_motion
from motionstore.base import TaskQueue
from motionstore.blobs import BlobStore
from motionstore.commands.tasks import RUN_COMMAND, RunCommandParams
from motionstore.commands.tasks import CharacterCommand as CharacterTask
from motionstore.errors import FileProblem, InvalidCommand, InvalidInput
from motionstore.jobs.tables import Job
from motionstore.model_sets.repository import ModelSetRepository
from motionstore.motion_models.repository import MotionModelRepository
from motionstore.motions.ingest import ParsedClip, store_clips
from motionstore.tenants.tables import Tenant


@dataclass(frozen=True)
class Cast:
    """A checked command: each character's name, one-character plan, start and heading."""

    names: tuple[str, ...]
    plans: tuple[Plan, ...]
    starts: tuple[tuple[float, float], ...]
    headings: tuple[float, ...]
    points: dict[str, tuple[float, float]]
    model_ids: dict[str, uuid.UUID]
    models: ModelSet

    def steps(self) -> int:
        return sum(estimated_steps(p, self.points, s) for p, s in zip(self.plans, self.starts, strict=True))


def _command_error(k: int, field: str, exc: CommandError) -> InvalidCommand:
    where = {"character": k, **exc.to_dict()}
    return InvalidCommand(f"characters/{k}/{field}: {exc}", field=f"characters/{k}/{field}", where=where)


def _model_ids(session: Session, tenant: Tenant, request: CommandRequest) -> dict[str, uuid.UUID]:
    """Action -> model id, from the tenant's set or as given (each read as the tenant's: a
    model of another tenant is a 404, one of another action a 422)."""
    if request.model_set is not None:
        return ModelSetRepository(session, tenant.id).find(request.model_set).model_ids
    given = dict(request.models or {})
    repo = MotionModelRepository(session, tenant.id)
    vocabulary = default_vocabulary().actions
    wrong = []
    for action, model_id in given.items():
        if action not in vocabulary:
            wrong.append(
                FileProblem(
                    file=f"models/{action}",
                    reason=f"unknown action {action!r}",
                    expected=", ".join(a for a, w in vocabulary.items() if w.kind != "turn"),
                )
            )
            continue
        row = repo.get(model_id)
        if row.action != action:
            wrong.append(
                FileProblem(
                    file=f"models/{action}", reason=f"model {model_id} plays {row.action!r}, not {action!r}"
                )
            )
    if wrong:
        raise InvalidInput("; ".join(p.reason for p in wrong), wrong)
    return given


def _model_set(session: Session, cache: ModelCache, tenant: Tenant, ids: dict[str, uuid.UUID]) -> ModelSet:
    models = {
        action: loaded_model(session=session, cache=cache, tenant=tenant, model_id=model_id, owned=True)
        for action, model_id in ids.items()
    }
    try:
        return ModelSet(models)
    except MotionModelError as exc:
        raise InvalidInput(
            f"these models do not chain: {exc}", [FileProblem(file="models", reason=str(exc))]
        ) from None


def _plan(k: int, character: CharacterCommand, models: ModelSet, points: dict[str, Any]) -> Plan:
    """The character's one-character plan, checked against the set's actions and the scene."""
    field = "script" if character.script is not None else "plan"
    try:
        if character.script is not None:
            plan = parse(character.script, actions=models.playable, points=points)
        else:
            plan = Plan.from_dict(character.plan, actions=models.playable, points=points)
    except CommandError as exc:
        raise _command_error(k, field, exc) from None
    if len(plan.characters) != 1:
        message = f"this {field} has {len(plan.characters)} characters: give each its own entry in characters"
        raise _command_error(k, field, CommandError(message))
    return plan


def checked_cast(*, session: Session, cache: ModelCache, tenant: Tenant, request: CommandRequest) -> Cast:
    """The command's characters checked against its models and scene (422s say where and what)."""
    ids = _model_ids(session, tenant, request)
    models = _model_set(session, cache, tenant, ids)
    points = {name: (float(p[0]), float(p[1])) for name, p in request.scene.items()}
    plans = tuple(_plan(k, c, models, points) for k, c in enumerate(request.characters))
    names = tuple(
        c.name or p.characters[0].name or f"character_{k + 1}"
        for k, (c, p) in enumerate(zip(request.characters, plans, strict=True))
    )
    if len(set(names)) != len(names):
        twice = sorted({n for n in names if names.count(n) > 1})
        raise InvalidInput(
            f"character names must differ: {', '.join(twice)} given twice",
            [FileProblem(file="characters", field="name", reason=f"{n!r} given twice") for n in twice],
        )
    starts = tuple(
        (float(c.start[0]), float(c.start[1])) if c.start is not None else (CHARACTER_SPACING_M * k, 0.0)
        for k, c in enumerate(request.characters)
    )
    headings = tuple(float(c.heading) for c in request.characters)
    return Cast(names, plans, starts, headings, points, ids, models)


def play(cast: Cast, *, allow_unnatural: bool) -> list[CharacterMotion]:
    """Every character's motion, named as in the output (a refusal is a 422 at its words)."""
    out = []
    for k, plan in enumerate(cast.plans):
        field = "script" if plan.script is not None else "plan"
        try:
            played = plan_motion(
                plan,
                cast.models,
                points=cast.points,
                start=cast.starts[k],
                heading=cast.headings[k],
                allow_unnatural=allow_unnatural,
            ).characters[0]
        except CommandError as exc:
            raise _command_error(k, field, exc) from None
        out.append(
            CharacterMotion(
                cast.names[k], played.motion.with_arrays(name=cast.names[k]), played.timeline, played.quality
            )
        )
    return out


def facts(cast: Cast, played: Sequence[CharacterMotion]) -> dict[str, Any]:
    """Each character's plan, frames, timeline and quality report per segment and overall."""
    return {
        "characters": [
            {**c.to_dict(), "plan": plan.to_dict()} for c, plan in zip(played, cast.plans, strict=True)
        ]
    }


MAX_FACTS_HEADER_BYTES = 8 * 1024
"""The largest facts header sent in full: common HTTP clients and proxies refuse header blocks
from 8 to 16 KiB, and ten characters with chained segments exceed that."""


def facts_header(facts: dict[str, Any]) -> str:
    """``facts`` as the header's JSON; when too large for a header, the timelines keep each
    segment's verdict (natural, problems) and ``"full": "?format=json"`` says where the rest is."""
    text = json.dumps(facts, separators=(",", ":"))
    if len(text) <= MAX_FACTS_HEADER_BYTES:
        return text

    def verdict(quality: dict[str, Any] | None) -> dict[str, Any] | None:
        return None if quality is None else {"natural": quality["natural"], "problems": quality["problems"]}

    compact = {
        "full": "?format=json",
        "characters": [
            {
                "name": c["name"],
                "frames": c["frames"],
                "fps": c["fps"],
                "quality": verdict(c["quality"]),
                "timeline": [{**e, "quality": verdict(e["quality"])} for e in c["timeline"]],
            }
            for c in facts["characters"]
        ],
    }
    return json.dumps(compact, separators=(",", ":"))


def store_motions(
    *,
    session: Session,
    blobs: BlobStore,
    tenant: Tenant,
    played: Sequence[CharacterMotion],
    quota_bytes: int | None = None,
) -> list[dict[str, str]]:
    """Store each character's motion as a motion (BVH; all or, past the quota, none) and
    return where to fetch it."""
    clips = [
        (
            uuid.uuid4(),
            ParsedClip.of(
                c.motion,
                bvh=format_bvh(c.motion).encode(),
                source_format="bvh",
                summary=dict(summarize_motion(c.motion).to_dict()),
            ),
            f"command: {c.name}",
        )
        for c in played
    ]
    rows = store_clips(session, blobs, tenant_id=tenant.id, clips=clips, quota_bytes=quota_bytes)
    return [
        {"motion_id": str(r.id), "bvh": f"/v1/motions/{r.id}/bvh", "glb": f"/v1/motions/{r.id}/glb"}
        for r in rows
    ]


def start_command_job(
    *, session: Session, queue: TaskQueue, tenant: Tenant, cast: Cast, allow_unnatural: bool
) -> Job:
    """Queue the checked command as a job whose result lists the stored motions."""
    params = RunCommandParams(
        characters=[
            CharacterTask(name=name, plan=plan.to_dict(), start=start, heading=heading)
            for name, plan, start, heading in zip(
                cast.names, cast.plans, cast.starts, cast.headings, strict=True
            )
        ],
        points=cast.points,
        models=cast.model_ids,
        allow_unnatural=allow_unnatural,
    )
    return start_job(session=session, queue=queue, tenant=tenant, task=RUN_COMMAND, params=params)
