"""Blob metadata rows (the bytes are in the blob store)."""

from __future__ import annotations

import contextlib
import hashlib
import io
import uuid
from collections.abc import Iterator
from typing import TYPE_CHECKING, BinaryIO

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from motionstore.blobs.tables import Blob
from motionstore.errors import LimitExceeded

if TYPE_CHECKING:
    from motionstore.blobs.store import BlobStore


class BlobRepository:
    """Blob metadata rows (the bytes are in the blob store)."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def used_bytes(self, tenant_id: uuid.UUID) -> int:
        """Bytes of every blob the tenant holds (clips, uploads, videos, tracks)."""
        return int(
            self.session.scalar(
                select(func.coalesce(func.sum(Blob.size), 0)).where(Blob.tenant_id == tenant_id)
            )
            or 0
        )

    def check_quota(self, tenant_id: uuid.UUID, incoming: int, quota_bytes: int | None) -> None:
        """:class:`LimitExceeded` if ``incoming`` more bytes would take the tenant past its quota.

        Concurrent uploads are checked against the same total, so the quota can be overrun by at
        most the uploads in flight at once.
        """
        if quota_bytes is None:
            return
        used = self.used_bytes(tenant_id)
        if used + incoming > quota_bytes:
            raise LimitExceeded(
                f"storage quota exceeded: {used:,} bytes stored + {incoming:,} new > {quota_bytes:,}; "
                "delete motions or videos first",
                used_bytes=used,
                quota_bytes=quota_bytes,
            )

    def record(self, *, key: str, tenant_id: uuid.UUID, stream: BinaryIO, content_type: str) -> Blob:
        """Record a blob's size and SHA-256, read from ``stream`` in chunks (then rewound)."""
        digest = hashlib.sha256()
        size = 0
        while chunk := stream.read(1 << 20):
            digest.update(chunk)
            size += len(chunk)
        stream.seek(0)
        blob = Blob(
            key=key, tenant_id=tenant_id, size=size, sha256=digest.hexdigest(), content_type=content_type
        )
        self.session.merge(blob)
        return blob


@contextlib.contextmanager
def blob_with_rows(
    session: Session, blobs: BlobStore, *, key: str, data: bytes, tenant_id: uuid.UUID, content_type: str
) -> Iterator[None]:
    """Store ``data`` under ``key`` and record it; the block adds the rows that point at it, and
    all is committed at the end. On any failure the session is rolled back and the blob deleted,
    so nothing half-written stays behind."""
    blobs.put(key, io.BytesIO(data))
    try:
        BlobRepository(session).record(
            key=key, tenant_id=tenant_id, stream=io.BytesIO(data), content_type=content_type
        )
        yield
        session.commit()
    except BaseException:
        session.rollback()
        blobs.delete(key)
        raise


def delete_with_blob(session: Session, blobs: BlobStore, row: object, key: str) -> None:
    """Delete ``row``, then the blob ``key`` it points at (its metadata row, then the bytes): a
    crash in between leaves an orphan blob, never a row pointing at nothing."""
    session.delete(row)
    session.flush()
    blob = session.get(Blob, key)
    if blob is not None:
        session.delete(blob)
    session.commit()
    blobs.delete(key)
