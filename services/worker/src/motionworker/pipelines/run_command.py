"""A long command: each character's checked plan played on the job's models, stored as one
motion per character (BVH in the blob store, rows like an upload's), listed in the result.

Motion ids are ``uuid5(job id, "character:<k>")``: a re-delivered job finds the characters it
already stored and does not store them twice.
"""

from __future__ import annotations

import uuid
from typing import Any

from motionmodel.analysis.summary import summarize_motion
from motionmodel.errors import CommandError, MotionModelError
from motionmodel.io.bvh import format_bvh
from motionmodel.model.storage import model_from_bytes
from motionmodel.semantics import Plan
from motionmodel.semantics.planner import CharacterMotion, ModelSet, plan_motion
from motionstore.commands.tasks import RunCommandParams
from motionstore.errors import NotFound
from motionstore.motion_models.repository import MotionModelRepository
from motionstore.motions.ingest import ParsedClip, json_safe, store_clips
from motionworker.runner import JobContext, JobFailed


def motion_id_for(job_id: uuid.UUID, k: int) -> uuid.UUID:
    return uuid.uuid5(job_id, f"character:{k}")


def _models(context: JobContext, params: RunCommandParams) -> ModelSet:
    repo = MotionModelRepository(context.session, context.job.tenant_id)
    loaded = {}
    for action, model_id in params.models.items():
        try:
            row = repo.get(model_id, with_data=True)
        except NotFound:
            raise JobFailed("model-not-found", f"the {action!r} model {model_id} no longer exists") from None
        loaded[action] = model_from_bytes(row.data, source=str(model_id))
    try:
        return ModelSet(loaded)
    except MotionModelError as exc:
        raise JobFailed("incompatible-models", str(exc)) from None


def run(context: JobContext, *, quota_bytes: int | None = None) -> dict[str, Any]:
    """Play, then store (within the tenant's ``quota_bytes``, when set)."""
    job = context.job
    params = RunCommandParams.model_validate(job.params)
    context.progress(0.0, "loading models")
    models = _models(context, params)
    played: list[CharacterMotion] = []
    for k, character in enumerate(params.characters):
        context.progress(0.05 + 0.85 * k / len(params.characters), f"playing {character.name}")
        try:
            plan = Plan.from_dict(character.plan, actions=models.playable, points=params.points)
            played += plan_motion(
                plan,
                models,
                points=params.points,
                start=character.start,
                heading=character.heading,
                allow_unnatural=params.allow_unnatural,
            ).characters
        except CommandError as exc:
            raise JobFailed(
                "command-failed",
                f"character {character.name!r}: {exc}",
                result={"character": character.name, **exc.to_dict()},
            ) from None
    # Stored only once every character played: a failing command leaves nothing behind.
    context.progress(0.9, "storing")
    clips = []
    for k, (character, result) in enumerate(zip(params.characters, played, strict=True)):
        motion = result.motion.with_arrays(name=character.name)
        clip = ParsedClip.of(
            motion,
            bvh=format_bvh(motion).encode(),
            source_format="bvh",
            summary=dict(summarize_motion(motion).to_dict()),
        )
        clips.append((motion_id_for(job.id, k), clip, f"command: {character.name}"))
    stored = store_clips(
        context.session,
        context.blobs,
        tenant_id=job.tenant_id,
        clips=clips,
        source_job_id=job.id,
        quota_bytes=quota_bytes,
    )
    out = [
        {
            **result.to_dict(),
            "name": character.name,
            "motion_id": str(row.id),
            "bvh": f"/v1/motions/{row.id}/bvh",
            "glb": f"/v1/motions/{row.id}/glb",
        }
        for character, result, row in zip(params.characters, played, stored, strict=True)
    ]
    return json_safe({"characters": out})
