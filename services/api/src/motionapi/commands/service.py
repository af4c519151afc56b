"""Commands: check each character's script or plan against the models, then play it in the
request (short) or queue a job that stores the motions (long).

Every entry is parsed (or its plan read) and checked before anything runs, and a script that
names several characters becomes one plan per character (``checked_cast``), so unknown
words, actions, points and characters are a 422 in the request whatever its length; what only playing
finds (a target its steps cannot reach, an unnatural result) is a 422 of a short command, or
the failure of a long one's job. Nothing is stored for a command that fails.
"""

from __future__ import annotations

import json
import uuid
from collections.abc import Collection, Sequence
from dataclasses import dataclass, replace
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
from motionmodel.semantics import TRAINABLE_ACTIONS, Plan, parse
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
    """A checked command: each character's name, one-character plan, start and heading, and
    the request entry it came from (a script may play several: their errors point there)."""

    names: tuple[str, ...]
    plans: tuple[Plan, ...]
    starts: tuple[tuple[float, float], ...]
    headings: tuple[float, ...]
    points: dict[str, tuple[float, ...]]
    """The scene: (x, z), or (x, y, z) for an object at a height."""
    model_ids: dict[str, uuid.UUID]
    models: ModelSet
    entries: tuple[int, ...]
    clauses: tuple[int, ...]
    """Which character of its entry's plan each is (a plan's errors name it in their path)."""

    def steps(self) -> int:
        ground = {name: (p[0], p[-1]) for name, p in self.points.items()}
        return sum(estimated_steps(p, ground, s) for p, s in zip(self.plans, self.starts, strict=True))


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
    wrong = []
    for action, model_id in given.items():
        if action not in TRAINABLE_ACTIONS:
            wrong.append(
                FileProblem(
                    file=f"models/{action}",
                    reason=f"unknown action {action!r}",
                    expected=", ".join(TRAINABLE_ACTIONS),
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


def _plan(
    k: int,
    entry: CharacterCommand,
    models: ModelSet,
    points: dict[str, Any],
    declared: Collection[str],
) -> Plan:
    """The entry's plan, checked against the set's actions, the scene and the names it may
    give: a named entry's script is its own; an unnamed one names the declared characters,
    or any when none is declared."""
    field = "script" if entry.script is not None else "plan"
    names = (entry.name,) if entry.name is not None else (tuple(declared) or None)
    try:
        if entry.script is not None:
            return parse(entry.script, actions=models.playable, points=points, characters=names)
        return Plan.from_dict(entry.plan, actions=models.playable, points=points, characters=names)
    except CommandError as exc:
        raise _command_error(k, field, exc) from None


def _given_twice(names: Sequence[str], file: str) -> InvalidInput | None:
    twice = sorted({n for n in names if names.count(n) > 1})
    if not twice:
        return None
    return InvalidInput(
        f"character names must differ: {', '.join(twice)} given twice",
        [FileProblem(file=file, field="name", reason=f"{n!r} given twice") for n in twice],
    )


def _placement(
    entry: CharacterCommand, declared: CharacterCommand | None, i: int, index: int
) -> tuple[tuple[float, float], float]:
    """Where the ``i``-th character of ``entry``'s script starts and what it faces: its
    declared entry's start and heading where given; else the entry's (the script's later
    characters ``CHARACTER_SPACING_M`` apart along +X from its start); else, as for an entry
    of its own, ``CHARACTER_SPACING_M`` times its ``index`` in the output along +X."""
    if declared is not None and declared.start is not None:
        start = (float(declared.start[0]), float(declared.start[1]))
    elif entry.start is not None:
        start = (float(entry.start[0]) + CHARACTER_SPACING_M * i, float(entry.start[1]))
    else:
        start = (CHARACTER_SPACING_M * index, 0.0)
    turned = declared is not None and "heading" in declared.model_fields_set
    return start, float(declared.heading if declared is not None and turned else entry.heading)


def checked_cast(*, session: Session, cache: ModelCache, tenant: Tenant, request: CommandRequest) -> Cast:
    """The command's characters checked against its models and scene (422s say where and
    what): one per entry with a script or plan, or one per character an unnamed entry's
    script names, in order; a declared entry (a name alone) places the character of its name."""
    entries = request.characters
    twice = _given_twice([c.name for c in entries if c.name is not None], "characters")
    if twice is not None:
        raise twice
    ids = _model_ids(session, tenant, request)
    models = _model_set(session, cache, tenant, ids)
    points = {name: tuple(float(v) for v in p) for name, p in request.scene.items()}
    declared = {c.name: c for c in entries if c.declared and c.name is not None}
    names: list[str] = []
    plans: list[Plan] = []
    starts: list[tuple[float, float]] = []
    headings: list[float] = []
    origin: list[int] = []
    clauses: list[int] = []
    for k, entry in enumerate(entries):
        if entry.declared:
            continue
        plan = _plan(k, entry, models, points, declared)
        for i, character in enumerate(plan.characters):
            name = entry.name or character.name or f"character_{len(names) + 1}"
            start, heading = _placement(entry, declared.get(name), i, len(names))
            names.append(name)
            plans.append(Plan((character,), script=plan.script))
            starts.append(start)
            headings.append(heading)
            origin.append(k)
            clauses.append(i)
    twice = _given_twice(names, "characters")
    if twice is not None:
        raise twice
    idle = [(k, c.name) for k, c in enumerate(entries) if c.declared and c.name not in names]
    if idle:
        raise InvalidInput(
            f"no script names {', '.join(repr(n) for _, n in idle)}: a declared character needs an "
            "unnamed entry's script to name it",
            [
                FileProblem(file=f"characters/{k}", field="name", reason=f"no script names {n!r}")
                for k, n in idle
            ],
        )
    return Cast(
        tuple(names),
        tuple(plans),
        tuple(starts),
        tuple(headings),
        points,
        ids,
        models,
        tuple(origin),
        tuple(clauses),
    )


def _in_entry(exc: CommandError, clause: int) -> CommandError:
    """``exc`` of a character played alone, its plan path (``/characters/0/...``) pointing at
    the character's place in its entry's plan instead."""
    prefix = "/characters/0"
    if clause == 0 or exc.path is None or not exc.path.startswith(prefix):
        return exc
    path = f"/characters/{clause}{exc.path[len(prefix) :]}"
    return CommandError(
        exc.message, offset=exc.offset, end=exc.end, word=exc.word, path=path, expected=exc.expected
    )


def play(cast: Cast, *, allow_unnatural: bool) -> list[CharacterMotion]:
    """Every character's motion, named as in the output (a refusal is a 422 at its words)."""
    out = []
    for i, (k, plan) in enumerate(zip(cast.entries, cast.plans, strict=True)):
        field = "script" if plan.script is not None else "plan"
        try:
            played = plan_motion(
                plan,
                cast.models,
                points=cast.points,
                start=cast.starts[i],
                heading=cast.headings[i],
                allow_unnatural=allow_unnatural,
            ).characters[0]
        except CommandError as exc:
            raise _command_error(k, field, _in_entry(exc, cast.clauses[i])) from None
        name = cast.names[i]
        out.append(replace(played, name=name, motion=played.motion.with_arrays(name=name)))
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
    """``facts`` as the header's JSON; when too large for a header, the timelines and joins keep
    each one's verdict (natural, problems) and ``"full": "?format=json"`` says where the rest is."""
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
                "ends": c["ends"],
                "quality": verdict(c["quality"]),
                "timeline": [{**e, "quality": verdict(e["quality"])} for e in c["timeline"]],
                "joins": [{**j, "quality": verdict(j["quality"])} for j in c["joins"]],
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
