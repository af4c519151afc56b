"""Claiming, completing and replaying idempotency keys, per tenant."""

from __future__ import annotations

import uuid
from typing import Any

from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from motionstore.errors import Conflict
from motionstore.idempotency.tables import IdempotencyKey


class IdempotencyRepository:
    """Idempotency keys of one tenant."""

    def __init__(self, session: Session, tenant_id: uuid.UUID) -> None:
        self.session = session
        self.tenant_id = tenant_id

    def claim(self, key: str, operation: str, fingerprint: str | None = None) -> IdempotencyKey | None:
        """Record that ``key`` starts ``operation`` (committed) and return None; or, if the key
        was seen before, the finished row to replay. :class:`Conflict` if it names another
        operation, another request (its ``fingerprint`` differs), or its first request is still
        running."""
        try:
            self.session.add(
                IdempotencyKey(
                    tenant_id=self.tenant_id, key=key, operation=operation, fingerprint=fingerprint
                )
            )
            self.session.commit()
            return None
        except IntegrityError:
            self.session.rollback()
        row = self.session.get(IdempotencyKey, (self.tenant_id, key), populate_existing=True)
        if row is None:  # released between our insert and our read: the caller may retry
            raise Conflict(f"Idempotency-Key {key!r} is being released; retry")
        if row.operation != operation:
            raise Conflict(f"Idempotency-Key {key!r} was used for {row.operation}, not {operation}")
        if fingerprint is not None and row.fingerprint is not None and row.fingerprint != fingerprint:
            raise Conflict(
                f"Idempotency-Key {key!r} was used for a different {operation} request: a key names "
                "one request and its retries; send a new key for a new request"
            )
        if row.status is None:
            raise Conflict(f"a request with Idempotency-Key {key!r} is still running; retry later")
        return row

    def complete(self, key: str, *, status: int, body: dict[str, Any], location: str | None) -> None:
        row = self.session.get_one(IdempotencyKey, (self.tenant_id, key))
        row.status, row.body, row.location = status, body, location
        self.session.commit()

    def release(self, key: str) -> None:
        """Forget a key whose request failed, so a retry runs it again."""
        self.session.rollback()
        row = self.session.get(IdempotencyKey, (self.tenant_id, key))
        if row is not None and row.status is None:
            self.session.delete(row)
            self.session.commit()
