"""Blob metadata rows (the bytes are in the blob store)."""

from __future__ import annotations

import hashlib
import uuid
from typing import BinaryIO

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from motionstore.blobs.tables import Blob
from motionstore.errors import LimitExceeded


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
