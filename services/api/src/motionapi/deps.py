"""FastAPI dependencies: the runtime, a session per request, the authenticated tenant."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Annotated

from fastapi import Depends, Request, UploadFile
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from sqlalchemy.orm import Session

from motionapi.motion_models.cache import ModelCache
from motionapi.runtime import Runtime
from motionapi.settings import ApiSettings
from motionapi.uploads import Upload
from motionstore.base import TaskQueue
from motionstore.blobs import BlobStore
from motionstore.errors import Unauthorized, UnsupportedMediaType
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


def get_models(runtime: RuntimeDep) -> ModelCache:
    return runtime.models


SettingsDep = Annotated[ApiSettings, Depends(get_settings)]
BlobsDep = Annotated[BlobStore, Depends(get_blobs)]
QueueDep = Annotated[TaskQueue, Depends(get_queue)]
ModelsDep = Annotated[ModelCache, Depends(get_models)]


def get_tenant(
    session: SessionDep, credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)]
) -> Tenant:
    if credentials is None:
        raise Unauthorized("missing API key: send 'Authorization: Bearer <key>'")
    tenant = TenantRepository(session).authenticate(credentials.credentials)
    if tenant is None:
        raise Unauthorized("the API key is not valid")
    # End the read transaction: the connection goes back to the pool while the request parses
    # or computes, and each later database step takes one only for as long as it needs.
    session.commit()
    return tenant


TenantDep = Annotated[Tenant, Depends(get_tenant)]


def upload_of(file: UploadFile) -> Upload:
    """The service-side view of an uploaded part (streamed, not read into memory)."""
    return Upload(filename=file.filename or "upload", content_type=file.content_type, file=file.file)


def optional_upload(file: UploadFile | None) -> Upload | None:
    return None if file is None else upload_of(file)


def require_multipart(request: Request, *, what: str, example: str) -> None:
    """415 unless the body is multipart/form-data; ``example`` is the curl form to suggest."""
    if not request.headers.get("content-type", "").startswith("multipart/form-data"):
        raise UnsupportedMediaType(f"send {what} as multipart/form-data (curl -F {example})")
