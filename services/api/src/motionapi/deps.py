"""FastAPI dependencies: the runtime, a session per request, the authenticated tenant."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Annotated

from fastapi import Depends, Request
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from sqlalchemy.orm import Session

from motionapi.runtime import Runtime
from motionapi.settings import ApiSettings
from motionstore.base import TaskQueue
from motionstore.blobs import BlobStore
from motionstore.errors import Unauthorized
from motionstore.tenants.repository import TenantRepository
from motionstore.tenants.tables import Tenant

_bearer = HTTPBearer(auto_error=False, description="an API key: `Authorization: Bearer mmk_...`")


def get_runtime(request: Request) -> Runtime:
    runtime: Runtime = request.app.state.runtime
    return runtime


RuntimeDep = Annotated[Runtime, Depends(get_runtime)]


def get_session(runtime: RuntimeDep) -> Iterator[Session]:
    with runtime.sessions() as session:
        yield session


SessionDep = Annotated[Session, Depends(get_session)]


def get_settings(runtime: RuntimeDep) -> ApiSettings:
    return runtime.settings


def get_blobs(runtime: RuntimeDep) -> BlobStore:
    return runtime.blobs


def get_queue(runtime: RuntimeDep) -> TaskQueue:
    return runtime.queue


SettingsDep = Annotated[ApiSettings, Depends(get_settings)]
BlobsDep = Annotated[BlobStore, Depends(get_blobs)]
QueueDep = Annotated[TaskQueue, Depends(get_queue)]


def get_tenant(
    session: SessionDep, credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)]
) -> Tenant:
    if credentials is None:
        raise Unauthorized("missing API key: send 'Authorization: Bearer <key>'")
    tenant = TenantRepository(session).authenticate(credentials.credentials)
    if tenant is None:
        raise Unauthorized("the API key is not valid")
    return tenant


TenantDep = Annotated[Tenant, Depends(get_tenant)]
