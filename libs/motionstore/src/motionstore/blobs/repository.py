"""Blob metadata rows (the bytes are in the blob store)."""

from __future__ import annotations

import hashlib
import uuid
from typing import BinaryIO

from sqlalchemy.orm import Session

from motionstore.blobs.tables import Blob


class BlobRepository:
    """Blob metadata rows (the bytes are in the blob store)."""

    def __init__(self, session: Session) -> None:
        self.session = session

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
