"""Tenant-scoped access to trajectory sets."""

from __future__ import annotations

import uuid

from sqlalchemy.orm import Session

from motionstore.errors import NotFound
from motionstore.trajectories.tables import TrajectorySet


class TrajectorySetRepository:
    """Trajectory sets of one tenant."""

    def __init__(self, session: Session, tenant_id: uuid.UUID) -> None:
        self.session = session
        self.tenant_id = tenant_id

    def get(self, set_id: uuid.UUID) -> TrajectorySet:
        row = self.session.get(TrajectorySet, set_id)
        if row is None or row.tenant_id != self.tenant_id:
            raise NotFound(f"no trajectory set {set_id}")
        return row
