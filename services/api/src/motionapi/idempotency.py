"""``Idempotency-Key`` on creating POSTs: the first request under a key runs, a retry with the
same key gets the stored response (``Idempotent-Replayed: true``) instead of a second resource,
and the same key sent with a different request is a 409 (its fingerprint differs), not the first
request's response: a client that reuses a key by mistake must not be told its new request
succeeded (schemathesis found this: an invalid upload under a reused key answered 202)."""

from __future__ import annotations

import contextlib
import hashlib
import json
from collections.abc import Callable
from typing import IO, Annotated, Any

from anyio import to_thread
from fastapi import Depends, Header, Request, Response
from fastapi.responses import JSONResponse
from pydantic import BaseModel
from sqlalchemy.orm import Session
from starlette.datastructures import UploadFile

from motionapi.jobs.schemas import JobOut
from motionstore.idempotency.repository import IdempotencyRepository
from motionstore.jobs.tables import Job
from motionstore.tenants.tables import Tenant

KeyHeader = Annotated[
    str | None,
    Header(
        alias="Idempotency-Key",
        min_length=1,
        max_length=200,
        pattern=r"^[\x21-\x7e]+$",
        description="any printable ASCII token; a retry with the same key does not create twice",
    ),
]
REPLAYED = "Idempotent-Replayed"
_CHUNK = 1 << 20


def _file_sha256(file: IO[bytes]) -> bytes:
    digest = hashlib.sha256()
    file.seek(0)
    while chunk := file.read(_CHUNK):
        digest.update(chunk)
    file.seek(0)
    return digest.digest()


async def request_fingerprint(request: Request) -> str | None:
    """SHA-256 of what a request under an ``Idempotency-Key`` asks for (None without a key):
    method, path, query, and the form's fields in order (a file by its name and content) or the
    JSON body with its keys sorted. Not the multipart boundary, which a client's retry may change.
    The form and body are the ones FastAPI already read (Starlette keeps them on the request)."""
    if "idempotency-key" not in request.headers:
        return None
    digest = hashlib.sha256()

    def add(*parts: str | bytes) -> None:
        for part in parts:
            data = part.encode() if isinstance(part, str) else part
            digest.update(len(data).to_bytes(8, "big") + data)

    add(request.method, request.url.path)
    for name, value in sorted(request.query_params.multi_items()):
        add("query", name, value)
    content_type = request.headers.get("content-type", "")
    if content_type.startswith(("multipart/form-data", "application/x-www-form-urlencoded")):
        for name, item in (await request.form()).multi_items():
            if isinstance(item, UploadFile):
                add("file", name, item.filename or "", await to_thread.run_sync(_file_sha256, item.file))
            else:
                add("field", name, item)
    else:
        body = await request.body()
        # Not JSON (FastAPI has answered such a body already): the bytes themselves.
        with contextlib.suppress(ValueError):
            body = json.dumps(json.loads(body), sort_keys=True, separators=(",", ":")).encode()
        add("body", body)
    return digest.hexdigest()


FingerprintDep = Annotated[str | None, Depends(request_fingerprint)]


def once(
    *,
    session: Session,
    tenant: Tenant,
    key: str | None,
    operation: str,
    response: Response,
    status: int,
    run: Callable[[], BaseModel],
    fingerprint: str | None = None,
) -> Any:
    """``run()`` (its body sent with ``status`` and the ``Location`` it set on ``response``), or
    the response stored for ``key`` by an earlier run of ``operation`` with this ``fingerprint``
    (`request_fingerprint`); a stored one of another fingerprint is a `Conflict`."""
    if key is None:
        return run()
    repo = IdempotencyRepository(session, tenant.id)
    stored = repo.claim(key, operation, fingerprint)
    if stored is not None:
        headers = {REPLAYED: "true"}
        if stored.location:
            headers["Location"] = stored.location
        return JSONResponse(stored.body, status_code=stored.status or status, headers=headers)
    try:
        body = run()
    except BaseException:
        repo.release(key)
        raise
    repo.complete(
        key,
        status=response.status_code or status,
        body=body.model_dump(mode="json"),
        location=response.headers.get("Location"),
    )
    return body


def job_once(
    *,
    session: Session,
    tenant: Tenant,
    key: str | None,
    operation: str,
    response: Response,
    start: Callable[[], Job],
    fingerprint: str | None = None,
) -> Any:
    """:func:`once` for an operation that starts a job: 202 with the job and its ``Location``."""

    def run() -> BaseModel:
        job = start()
        response.headers["Location"] = f"/v1/jobs/{job.id}"
        return JobOut.of(job)

    return once(
        session=session,
        tenant=tenant,
        key=key,
        operation=operation,
        response=response,
        status=202,
        run=run,
        fingerprint=fingerprint,
    )
