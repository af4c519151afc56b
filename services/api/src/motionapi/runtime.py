"""The process-wide objects a request needs: engine, sessions, blob store, task queue, model and
rig caches, the FBX pool."""

from __future__ import annotations

from dataclasses import dataclass

from sqlalchemy.engine import Engine
from sqlalchemy.orm import Session, sessionmaker

from motionapi.exports import FBXPool
from motionapi.key_cache import KeyCache
from motionapi.motion_models.cache import ModelCache
from motionapi.queue import CeleryQueue
from motionapi.rigs.cache import RigCache
from motionapi.settings import ApiSettings
from motionstore.base import TaskQueue
from motionstore.blobs import BlobStore, blob_store_from_url
from motionstore.db import make_engine, make_reader, make_sessionmaker


@dataclass
class Runtime:
    """What one API process holds: settings, engine and sessions, blobs, queue, loaded models and
    recently authenticated keys, rigs, and the pool FBX conversions run on."""

    settings: ApiSettings
    engine: Engine
    sessions: sessionmaker[Session]
    reads: Engine  # the engine's pool in autocommit: one-statement reads (GET a motion) pay no transaction
    blobs: BlobStore
    queue: TaskQueue
    models: ModelCache
    keys: KeyCache
    rigs: RigCache
    fbx: FBXPool

    @classmethod
    def from_settings(cls, settings: ApiSettings, *, queue: TaskQueue | None = None) -> Runtime:
        engine = make_engine(settings.database_url, **settings.engine_options())
        return cls(
            settings=settings,
            engine=engine,
            sessions=make_sessionmaker(engine),
            reads=make_reader(engine),
            blobs=blob_store_from_url(settings.blob_store, engine=engine),
            queue=queue or CeleryQueue(settings.broker_url),
            models=ModelCache(settings.model_cache_size),
            keys=KeyCache(settings.auth_cache_ttl_s),
            rigs=RigCache(settings.rig_cache_size),
            fbx=FBXPool(
                workers=settings.fbx_workers, waiting=settings.fbx_waiting, timeout_s=settings.fbx_timeout_s
            ),
        )

    def close(self) -> None:
        self.fbx.close()
        self.engine.dispose()
