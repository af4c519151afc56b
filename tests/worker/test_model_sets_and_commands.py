"""The model-set and command pipelines on real walk and run takes: progress per action, one
set per job however often it is delivered, and a command's motions stored once."""

from __future__ import annotations

import functools
import uuid
from pathlib import Path

import pytest
from sqlalchemy import func, select

from motionmodel.analysis.measurements import measure
from motionmodel.io.bvh import read_bvh
from motionmodel.semantics import parse
from motionstore import jobs
from motionstore.commands.tasks import RUN_COMMAND, CharacterCommand, RunCommandParams
from motionstore.errors import LimitExceeded
from motionstore.jobs.tables import Job
from motionstore.model_sets.tables import ModelSetRow
from motionstore.model_sets.tasks import TRAIN_MODEL_SET, ActionTraining, TrainModelSetParams
from motionstore.motion_models.tables import MotionModelRow
from motionstore.motions.ingest import ParsedClip, store_clip, store_clips
from motionstore.motions.tables import Motion
from motionworker.clips import parse_clip
from motionworker.pipelines import run_command, train_model_set
from motionworker.runner import JobContext, run_job
from tests.worker.conftest import Store

TAKES = {
    "walk": [f"walk/bandai2/dataset-2_walk_normal_00{k}.bvh" for k in (1, 2, 3)],
    "run": [f"run/bandai2/dataset-2_run_normal_00{k}.bvh" for k in (1, 2, 3)],
}


def _queue(store: Store, kind: str, params: object) -> uuid.UUID:
    with store.sessions() as session:
        job = jobs.create_job(
            session,
            tenant_id=store.tenant_id,
            kind=kind,
            params=params.model_dump(mode="json"),  # type: ignore[attr-defined]
        )
    return job.id


def _count(store: Store, table: type) -> int:
    with store.sessions() as session:
        return int(session.scalar(select(func.count()).select_from(table)) or 0)


@pytest.fixture
def labelled(store: Store, mocap_dir: Path) -> Store:
    """The store with three walk takes labelled "walk" and three run takes labelled "run"."""
    with store.sessions() as session:
        for label, files in TAKES.items():
            for name in files:
                path = mocap_dir / name
                clip = parse_clip(path.name, path.read_bytes(), name=path.stem)
                assert not hasattr(clip, "reason"), clip
                store_clip(session, store.blobs, tenant_id=store.tenant_id, clip=clip, labels=[label])  # type: ignore[arg-type]
    return store


def test_a_set_job_reports_progress_per_action_and_is_stored_once(
    labelled: Store, monkeypatch: pytest.MonkeyPatch
) -> None:
    store = labelled
    seen: list[tuple[float, str]] = []
    original = JobContext.progress

    def recording(self: JobContext, fraction: float, stage: str) -> None:
        seen.append((fraction, stage))
        original(self, fraction, stage)

    monkeypatch.setattr(JobContext, "progress", recording)
    params = TrainModelSetParams(
        actions=[ActionTraining(action="walk", label="walk"), ActionTraining(action="run", label="run")],
        name="gaits",
    )
    job_id = _queue(store, TRAIN_MODEL_SET.kind, params)
    assert run_job(job_id, train_model_set.run, sessions=store.sessions, blobs=store.blobs) == "succeeded"
    walk = [f for f, stage in seen if stage.startswith("walk: ")]
    run = [f for f, stage in seen if stage.startswith("run: ")]
    assert walk and run and [s for _, s in seen] == [s for _, s in seen if s.split(":")[0] in TAKES]
    assert max(walk) <= 0.5 <= min(run) and max(run) <= 1.0
    assert [f for f, _ in seen] == sorted(f for f, _ in seen)  # never backwards
    assert any(stage == "run: alignment" for _, stage in seen)
    with store.sessions() as session:
        job = session.get_one(Job, job_id)
        (row,) = session.scalars(select(ModelSetRow)).all()
        assert job.result is not None and job.result["model_set_id"] == str(row.id)
        assert set(row.model_ids) == {"walk", "run"}
        actions = dict(session.execute(select(MotionModelRow.id, MotionModelRow.action)).all())
        assert {actions[m] for m in row.model_ids.values()} == {"walk", "run"}
    # A second delivery of the same job (re-queued, as after a lost worker) stores nothing new.
    with store.sessions() as session:
        session.get_one(Job, job_id).state = "queued"
        session.commit()
    assert run_job(job_id, train_model_set.run, sessions=store.sessions, blobs=store.blobs) == "succeeded"
    assert (_count(store, ModelSetRow), _count(store, MotionModelRow)) == (1, 2)

    # A command job on the set's models: played, stored once even when delivered twice.
    plan = parse("walk 30 steps", actions=("walk", "run", "turn"))
    command = RunCommandParams(
        characters=[CharacterCommand(name="anna", plan=plan.to_dict())], models=row.model_ids
    )
    command_id = _queue(store, RUN_COMMAND.kind, command)
    before = _count(store, Motion)
    for _ in range(2):
        assert run_job(command_id, run_command.run, sessions=store.sessions, blobs=store.blobs) == "succeeded"
        with store.sessions() as session:
            session.get_one(Job, command_id).state = "queued"
            session.commit()
    assert _count(store, Motion) == before + 1
    with store.sessions() as session:
        result = session.get_one(Job, command_id).result
        assert result is not None
        (character,) = result["characters"]
        stored = session.get_one(Motion, uuid.UUID(character["motion_id"]))
        motion = read_bvh(store.blobs.get(stored.blob_key))
    assert character["name"] == "anna" and measure(motion).step_count == 30

    # Past the tenant's quota the command fails and stores nothing.
    over_id = _queue(store, RUN_COMMAND.kind, command)
    over = functools.partial(run_command.run, quota_bytes=1)
    assert run_job(over_id, over, sessions=store.sessions, blobs=store.blobs) == "failed"
    with store.sessions() as session:
        assert session.get_one(Job, over_id).error_code == "limit-exceeded"
    assert _count(store, Motion) == before + 1


def test_clips_stored_together_are_all_or_none_within_the_quota(
    store: Store, clips: dict[str, bytes]
) -> None:
    parsed = [parse_clip(name, data, name=name) for name, data in list(clips.items())[:2]]
    assert all(isinstance(p, ParsedClip) for p in parsed)
    together = [(uuid.uuid4(), p, "together") for p in parsed if isinstance(p, ParsedClip)]
    room = len(together[0][1].bvh) + 1  # room for one of the two, not both
    with store.sessions() as session, pytest.raises(LimitExceeded, match="quota"):
        store_clips(session, store.blobs, tenant_id=store.tenant_id, clips=together, quota_bytes=room)
    assert _count(store, Motion) == 0 and not list(store.blobs.root.rglob("*.bvh"))
    with store.sessions() as session:
        rows = store_clips(session, store.blobs, tenant_id=store.tenant_id, clips=together)
        again = store_clips(session, store.blobs, tenant_id=store.tenant_id, clips=together)
        assert [r.id for r in again] == [r.id for r in rows] == [i for i, _, _ in together]
    assert _count(store, Motion) == 2
