"""FastAPI dependencies: the runtime, a session per request, the authenticated tenant."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Annotated, Any

from fastapi import Depends, Request, UploadFile
from fastapi.exceptions import RequestValidationError
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from sqlalchemy.orm import Session

from motionapi.exports import FBXPool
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


def get_fbx(runtime: RuntimeDep) -> FBXPool:
    return runtime.fbx


SettingsDep = Annotated[ApiSettings, Depends(get_settings)]
FBXDep = Annotated[FBXPool, Depends(get_fbx)]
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


def reject_unknown_query(request: Request) -> None:
    """422 for a query parameter the operation does not take (a typo such as ``?lable=walk``
    would otherwise be ignored silently and list everything). Only the API's own operations
    under ``/v1``: the browser viewer's page reads its query in the browser."""
    if not request.url.path.startswith("/v1/"):
        return
    route = request.scope.get("route")
    dependant = getattr(route, "dependant", None)
    if dependant is None:
        return
    known = {param.alias for param in _query_params(dependant)}
    unknown = sorted(set(request.query_params) - known)
    if unknown:
        raise RequestValidationError(
            [
                {
                    "loc": ("query", name),
                    "msg": "not a parameter of this operation",
                    "type": "extra_forbidden",
                }
                for name in unknown
            ]
        )


def _query_params(dependant: Any) -> list[Any]:
    params = list(dependant.query_params)
    for sub in dependant.dependencies:
        params.extend(_query_params(sub))
    return params
