"""The one place where errors become HTTP: RFC 9457 ``application/problem+json`` responses.

Each domain error has a stable ``type`` (``/problems/<code>``), a ``title`` and a ``status``;
bad input adds ``errors``: one entry per file with ``file``, ``line``, ``column`` and ``reason``.
Nothing here leaks a stack trace; unexpected errors are logged and answered with a bare 500.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from sqlalchemy.exc import DBAPIError, OperationalError
from sqlalchemy.exc import TimeoutError as PoolTimeout
from starlette.exceptions import HTTPException as StarletteHTTPException

from motionapi.uploads import bad_file
from motionmodel.errors import MotionModelError
from motionstore.errors import (
    Conflict,
    DomainError,
    InvalidInput,
    LimitExceeded,
    NotAcceptable,
    NotFound,
    TimedOut,
    Unauthorized,
    Unavailable,
    UnsupportedMediaType,
)

log = logging.getLogger(__name__)

PROBLEM_JSON = "application/problem+json"

STATUS: dict[type[DomainError], tuple[int, str]] = {
    NotFound: (404, "Not found"),
    Conflict: (409, "Conflict"),
    LimitExceeded: (413, "Content too large"),
    Unauthorized: (401, "Unauthorized"),
    UnsupportedMediaType: (415, "Unsupported media type"),
    NotAcceptable: (406, "Not acceptable"),
    InvalidInput: (422, "Invalid input"),
    Unavailable: (503, "Service unavailable"),
    TimedOut: (504, "Timed out"),
}

# Errors raised as HTTP status codes by Starlette and FastAPI (routing, body parsing, the streamed
# body limit): the same type and title as the domain error of that status, where there is one.
HTTP_PROBLEMS: dict[int, tuple[str, str]] = {
    400: ("bad-request", "Bad request"),
    405: ("method-not-allowed", "Method not allowed"),
    **{status: (cls.code, title) for cls, (status, title) in STATUS.items()},
}


def problem(
    status: int,
    code: str,
    title: str,
    detail: str,
    *,
    instance: str | None = None,
    headers: Mapping[str, str] | None = None,
    **extra: Any,
) -> JSONResponse:
    """A problem+json response."""
    body: dict[str, Any] = {"type": f"/problems/{code}", "title": title, "status": status, "detail": detail}
    if instance:
        body["instance"] = instance
    body.update({k: v for k, v in extra.items() if v is not None})
    return JSONResponse(body, status_code=status, media_type=PROBLEM_JSON, headers=headers)


def domain_error_response(exc: DomainError, instance: str | None = None) -> JSONResponse:
    status, title = next(
        (value for cls, value in STATUS.items() if isinstance(exc, cls)), (400, "Bad request")
    )
    headers: dict[str, str] | None = None
    if isinstance(exc, Unauthorized):
        headers = {"WWW-Authenticate": 'Bearer realm="motionmodel"'}
    elif isinstance(exc, Unavailable):
        headers = {"Retry-After": str(RETRY_AFTER_S)}
    extra = dict(exc.extra)
    if isinstance(exc, InvalidInput):
        extra["errors"] = [p.to_dict() for p in exc.problems]
    return problem(status, exc.code, title, exc.detail, instance=instance, headers=headers, **extra)


async def _domain(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, DomainError)
    return domain_error_response(exc, request.url.path)


async def _library(request: Request, exc: Exception) -> JSONResponse:
    # The library's errors are bad input (ValueError subclasses); one that no service turned into
    # an InvalidInput naming its file still answers 422, never 500.
    assert isinstance(exc, MotionModelError)
    log.info("library error on %s %s: %s", request.method, request.url.path, exc)
    return domain_error_response(bad_file("request", exc), request.url.path)


async def _http(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, StarletteHTTPException)
    code, title = HTTP_PROBLEMS.get(exc.status_code, ("http-error", "HTTP error"))
    return problem(
        exc.status_code, code, title, str(exc.detail), instance=request.url.path, headers=exc.headers
    )


def invalid_request_response(errors: list[dict[str, str]], instance: str | None = None) -> JSONResponse:
    """422 for a request FastAPI could not bind: ``errors`` names each ``field`` and its ``reason``."""
    fields = ", ".join(e["field"] for e in errors)
    return problem(
        422,
        "invalid-request",
        "Invalid request",
        f"invalid or missing: {fields}",
        instance=instance,
        errors=errors,
    )


async def _validation(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, RequestValidationError)
    errors = [{"field": ".".join(str(p) for p in err["loc"]), "reason": err["msg"]} for err in exc.errors()]
    return invalid_request_response(errors, request.url.path)


# Seconds a client should wait before retrying a 503 (a restarting database or broker is
# usually back within this long; the pool timeout is a setting of its own).
RETRY_AFTER_S = 5


def unavailable_response(detail: str, instance: str | None = None) -> JSONResponse:
    """503 problem+json with ``Retry-After``."""
    return problem(
        503,
        Unavailable.code,
        "Service unavailable",
        detail,
        instance=instance,
        headers={"Retry-After": str(RETRY_AFTER_S)},
    )


async def _database(request: Request, exc: Exception) -> JSONResponse:
    # A lost connection (OperationalError, or any DBAPI error flagged as a disconnect) or an
    # exhausted pool is the database being unavailable, not a bug: 503, so clients retry.
    if isinstance(exc, (PoolTimeout, OperationalError)) or (
        isinstance(exc, DBAPIError) and exc.connection_invalidated
    ):
        log.warning("database unavailable on %s %s: %s", request.method, request.url.path, exc)
        return unavailable_response("the database is unreachable or busy; retry shortly", request.url.path)
    return await _unexpected(request, exc)


async def _unexpected(request: Request, exc: Exception) -> JSONResponse:
    log.exception("unhandled error on %s %s", request.method, request.url.path)
    return problem(500, "internal", "Internal server error", "an unexpected error occurred; it was logged")


def install(app: FastAPI) -> None:
    """Register the handlers on ``app``."""
    app.add_exception_handler(DomainError, _domain)
    app.add_exception_handler(MotionModelError, _library)
    app.add_exception_handler(StarletteHTTPException, _http)
    app.add_exception_handler(RequestValidationError, _validation)
    app.add_exception_handler(PoolTimeout, _database)
    app.add_exception_handler(DBAPIError, _database)
    app.add_exception_handler(Exception, _unexpected)
