"""A SQLite store with one tenant and a queued batch-import job over real bandai2 clips."""

from __future__ import annotations

import io
import uuid
import zipfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest
from sqlalchemy.orm import Session, sessionmaker

from motionstore import jobs
from motionstore.blobs import LocalDiskBlobStore
from motionstore.db import make_engine, make_sessionmaker
from motionstore.motions.tasks import IMPORT_MOTIONS, ImportMotionsParams
from motionstore.tables import metadata
from motionstore.tenants.repository import TenantRepository


@dataclass
class Store:
    sessions: sessionmaker[Session]
    blobs: LocalDiskBlobStore
    tenant_id: uuid.UUID

    def queue_import(self, entries: dict[str, bytes], *, callback_url: str | None = None) -> uuid.UUID:
        buffer = io.BytesIO()
        with zipfile.ZipFile(buffer, "w") as archive:
            for name, data in entries.items():
                archive.writestr(name, data)
        key = f"uploads/{uuid.uuid4()}.zip"
        buffer.seek(0)
        self.blobs.put(key, buffer)
        params = ImportMotionsParams(archive_blob_key=key, archive_name="test.zip", members=sorted(entries))
        with self.sessions() as session:
            job = jobs.create_job(
                session,
                tenant_id=self.tenant_id,
                kind=IMPORT_MOTIONS.kind,
                params=params.model_dump(mode="json"),
                callback_url=callback_url,
            )
        return job.id


@pytest.fixture
def store(tmp_path: Path) -> Iterator[Store]:
    engine = make_engine(f"sqlite:///{tmp_path / 'w.sqlite3'}")
    metadata.create_all(engine)
    sessions = make_sessionmaker(engine)
    with sessions() as session:
        tenant = TenantRepository(session).create("acme")
        session.commit()
    yield Store(sessions, LocalDiskBlobStore(tmp_path / "blobs"), tenant.id)
    engine.dispose()


@pytest.fixture(scope="session")
def clips(mocap_dir: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((mocap_dir / "walk" / "bandai2").glob("*.bvh"))[:6]}
