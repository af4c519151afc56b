"""Signed job callbacks: POST the job as JSON to its ``callback_url`` when it ends.

The body is signed with HMAC-SHA256 over ``<timestamp>.<body>`` with the tenant's own secret
(``python -m motionapi.admin webhook-secret TENANT``); receivers recompute it and compare
``X-MotionModel-Signature: sha256=<hex>``. The URL is checked again before every attempt and
every redirect (:func:`motionstore.callbacks.check_callback_url`: public addresses only unless
allow-listed), because what a name resolves to can change after the job was submitted.

Delivery runs in its own Celery task (``motionworker.tasks``) with retries and backoff, so a
slow or dead receiver never holds a pipeline worker.
"""

from __future__ import annotations

import hashlib
import hmac
import json
import logging
import time
from dataclasses import dataclass
from typing import Any
from urllib.parse import urljoin

import httpx

from motionstore.callbacks import AllowList, Resolver, check_callback_url, system_resolver
from motionstore.errors import InvalidInput
from motionstore.jobs.tables import Job

log = logging.getLogger(__name__)

MAX_REDIRECTS = 3


def job_event(job: Job) -> dict[str, Any]:
    return {
        "event": f"job.{job.state}",
        "job": {
            "id": str(job.id),
            "kind": job.kind,
            "state": job.state,
            "progress": job.progress,
            "result": job.result,
            "error": {"code": job.error_code, "message": job.error_message} if job.error_code else None,
            "attempts": job.attempts,
        },
    }


def signature(secret: bytes, timestamp: str, body: bytes) -> str:
    return "sha256=" + hmac.new(secret, timestamp.encode() + b"." + body, hashlib.sha256).hexdigest()


@dataclass(frozen=True)
class Delivery:
    """What one delivery attempt came to: ``delivered``, or whether trying again may help."""

    delivered: bool
    retry: bool
    detail: str


def deliver(
    url: str,
    event: dict[str, Any],
    *,
    secret: bytes,
    timeout_s: float,
    allow: AllowList | None = None,
    resolve: Resolver = system_resolver,
) -> Delivery:
    """POST ``event`` to ``url`` signed with ``secret``, following at most :data:`MAX_REDIRECTS`
    redirects, each target checked first. Never raises: the outcome says whether to retry
    (network errors, 408, 429 and 5xx) or not (a refused URL, any other 4xx)."""
    body = json.dumps(event, separators=(",", ":")).encode()
    timestamp = str(int(time.time()))
    headers = {
        "Content-Type": "application/json",
        "User-Agent": "motionmodel-webhooks/1",
        "X-MotionModel-Timestamp": timestamp,
        "X-MotionModel-Signature": signature(secret, timestamp, body),
    }
    for _ in range(MAX_REDIRECTS + 1):
        try:
            check_callback_url(url, allow=allow, resolve=resolve)
        except InvalidInput as exc:
            return Delivery(False, False, f"refused {url[:200]}: {exc.problems[0].reason}")
        try:
            response = httpx.post(
                url, content=body, headers=headers, timeout=timeout_s, follow_redirects=False
            )
        except httpx.HTTPError as exc:
            return Delivery(False, True, f"{type(exc).__name__}: {exc}")
        if response.is_redirect and "location" in response.headers:
            url = urljoin(url, response.headers["location"])
            continue
        if response.is_success:
            return Delivery(True, False, f"HTTP {response.status_code}")
        retry = response.status_code in (408, 429) or response.status_code >= 500
        return Delivery(False, retry, f"HTTP {response.status_code}")
    return Delivery(False, False, f"more than {MAX_REDIRECTS} redirects")


def backoff_s(attempt: int, *, base_s: float, cap_s: float) -> float:
    """Seconds to wait before retry ``attempt`` (1, 2, ...): ``base_s`` doubling, at most ``cap_s``."""
    return float(min(cap_s, base_s * 2 ** (attempt - 1)))
