"""Tenant-scoped access to videos."""

from __future__ import annotations

import uuid

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from motionstore.base import Page
from motionstore.errors import NotFound
from motionstore.videos.tables import Video


class VideoRepository:
    """Videos of one tenant."""

    def __init__(self, session: Session, tenant_id: uuid.UUID) -> None:
        self.session = session
        self.tenant_id = tenant_id

    def get(self, video_id: uuid.UUID) -> Video:
        video = self.session.get(Video, video_id, populate_existing=True)
        if video is None or video.tenant_id != self.tenant_id:
            raise NotFound(f"no video {video_id}")
        return video

    def list(self, *, offset: int, limit: int) -> Page[Video]:
        query = select(Video).where(Video.tenant_id == self.tenant_id)
        total = self.session.scalar(select(func.count()).select_from(query.subquery())) or 0
        items = self.session.scalars(
            query.order_by(Video.created_at, Video.id).offset(offset).limit(limit)
        ).all()
        return Page(items=list(items), total=total)
