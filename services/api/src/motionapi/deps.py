"""FastAPI dependencies: the runtime, a session per request, the authenticated tenant."""

from __future__ import annotations

from collections.abc import AsyncIterator
from typing import Annotated, Any

from anyio import CapacityLimiter, to_thread
from anyio.lowlevel import RunVar
from fastapi import Depends, Request, UploadFile
from fastapi.concurrency import run_in_threadpool
from fastapi.dependencies.utils import field_annotation_is_sequence
from fastapi.exceptions import RequestValidationError
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from sqlalchemy import Engine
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


# The dependencies below that do no I/O are ``async``: FastAPI runs a plain ``def`` dependency
# in its thread pool, and a warm GET paid five thread hand-offs for them before this.


async def get_runtime(request: Request) -> Runtime:
    runtime: Runtime = request.app.state.runtime
    return runtime


RuntimeDep = Annotated[Runtime, Depends(get_runtime)]


# Threads that close sessions still holding a connection, apart from the routes' threads: with
# the routes' limiter, a session waiting for a thread to give its connection back could wait
# forever behind routes that hold every thread while waiting for a connection (128 concurrent
# uploads of stored clips left the pool empty until its timeout, then answered 503).
_closing_limiter: RunVar[CapacityLimiter] = RunVar("motionapi_session_closing")
CLOSING_THREADS = 4


def _closing_threads() -> CapacityLimiter:
    try:
        return _closing_limiter.get()
    except LookupError:
        limiter = CapacityLimiter(CLOSING_THREADS)
        _closing_limiter.set(limiter)
        return limiter


async def get_session(runtime: RuntimeDep) -> AsyncIterator[Session]:
    """A session for the request. Making one does no I/O (it connects at its first query); closing
    one that still holds a connection rolls back, which is I/O, so that runs in a thread (of its
    own limiter, not the routes')."""
    session = runtime.sessions()
    try:
        yield session
    finally:
        if session.in_transaction():
            await to_thread.run_sync(session.close, limiter=_closing_threads())
        else:
            session.close()


SessionDep = Annotated[Session, Depends(get_session)]


async def get_reads(runtime: RuntimeDep) -> Engine:
    """The autocommit engine: a route connects in its own thread, for its one-statement read."""
    return runtime.reads


ReadsDep = Annotated[Engine, Depends(get_reads)]


async def get_settings(runtime: RuntimeDep) -> ApiSettings:
    return runtime.settings


async def get_blobs(runtime: RuntimeDep) -> BlobStore:
    return runtime.blobs


async def get_queue(runtime: RuntimeDep) -> TaskQueue:
    return runtime.queue


async def get_models(runtime: RuntimeDep) -> ModelCache:
    return runtime.models


async def get_fbx(runtime: RuntimeDep) -> FBXPool:
    return runtime.fbx


SettingsDep = Annotated[ApiSettings, Depends(get_settings)]
FBXDep = Annotated[FBXPool, Depends(get_fbx)]
BlobsDep = Annotated[BlobStore, Depends(get_blobs)]
QueueDep = Annotated[TaskQueue, Depends(get_queue)]
ModelsDep = Annotated[ModelCache, Depends(get_models)]


def _authenticate(runtime: Runtime, plaintext: str) -> Tenant | None:
    """The key's tenant from the database, in a session of its own (returned detached)."""
    with runtime.sessions() as session:
        return TenantRepository(session).authenticate(plaintext)


async def get_tenant(
    runtime: RuntimeDep, credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)]
) -> Tenant:
    """The key's tenant: from the key cache (no query), else from the database."""
    if credentials is None:
        raise Unauthorized("missing API key: send 'Authorization: Bearer <key>'")
    plaintext = credentials.credentials
    tenant = await runtime.keys.authenticate(
        plaintext, lambda: run_in_threadpool(_authenticate, runtime, plaintext)
    )
    if tenant is None:
        raise Unauthorized("the API key is not valid")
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


async def reject_unknown_query(request: Request) -> None:
    """422 for a query parameter the operation does not take (a typo such as ``?lable=walk``
    would otherwise be ignored silently and list everything), and for a single-valued one given
    twice (FastAPI would keep the last: ``?kind=a&kind=b`` listed kind b). Only the API's own
    operations under ``/v1``: the browser viewer's page reads its query in the browser."""
    if not request.url.path.startswith("/v1/"):
        return
    route = request.scope.get("route")
    dependant = getattr(route, "dependant", None)
    if dependant is None:
        return
    given = request.query_params
    if not given:
        return
    params = _params_by_alias(dependant)
    errors = [
        {"loc": ("query", name), "msg": "not a parameter of this operation", "type": "extra_forbidden"}
        for name in sorted(set(given) - set(params))
    ]
    errors += [
        {"loc": ("query", name), "msg": "given more than once; it takes one value", "type": "too_long"}
        for name in sorted(set(given) & set(params))
        if len(given.getlist(name)) > 1
        and not field_annotation_is_sequence(params[name].field_info.annotation)
    ]
    if errors:
        raise RequestValidationError(errors)


async def reject_empty_form_values(request: Request) -> None:
    """422 for an empty form value the field cannot take (``homography_order=`` or ``fps=``):
    FastAPI reads an empty form value as absent and gives the default, so a client that meant
    something and sent nothing got a job run with settings it did not ask for. An empty value a
    field can take (a text such as ``name=``) keeps FastAPI's reading: the default."""
    route = request.scope.get("route")
    dependant = getattr(route, "dependant", None)
    if dependant is None or not dependant.body_params:
        return
    content_type = request.headers.get("content-type", "")
    if not content_type.startswith(("multipart/form-data", "application/x-www-form-urlencoded")):
        return
    form = await request.form()  # parsed once: Starlette keeps it for the operation's own read
    errors: list[Any] = []
    for field in dependant.body_params:
        if field_annotation_is_sequence(field.field_info.annotation):
            continue  # an empty item of a list reaches the field's own validation
        if "" in form.getlist(field.alias):
            errors += field.validate("", loc=("body", field.alias))[1]
    if errors:
        raise RequestValidationError(errors)


# An operation's query parameters by alias, found once per operation rather than by walking its
# dependency tree on every request (keyed by id, the dependant kept to tell a reused id apart).
_PARAMS_BY_ALIAS: dict[int, tuple[Any, dict[str, Any]]] = {}


def _params_by_alias(dependant: Any) -> dict[str, Any]:
    known = _PARAMS_BY_ALIAS.get(id(dependant))
    if known is None or known[0] is not dependant:
        known = (dependant, {param.alias: param for param in _query_params(dependant)})
        _PARAMS_BY_ALIAS[id(dependant)] = known
    return known[1]


def _query_params(dependant: Any) -> list[Any]:
    params = list(dependant.query_params)
    for sub in dependant.dependencies:
        params.extend(_query_params(sub))
    return params
