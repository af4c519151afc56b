"""Signed job callbacks: POST the job as JSON to its ``callback_url`` when it ends.

The body is signed with HMAC-SHA256 over ``<timestamp>.<body>``; receivers recompute it with the
shared ``MOTIONMODEL_WEBHOOK_SECRET`` and compare ``X-MotionModel-Signature: sha256=<hex>``.
"""

from __future__ import annotations

import hashlib
import hmac
import json
import logging
import time
from typing import Any

import httpx

from motionstore.jobs.tables import Job

log = logging.getLogger(__name__)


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


def send_callback(job: Job, *, secret: bytes | None, timeout_s: float) -> bool:
    """POST the event; never raises (a receiver that is down must not fail the job)."""
    if not job.callback_url:
        return False
    body = json.dumps(job_event(job), separators=(",", ":")).encode()
    timestamp = str(int(time.time()))
    headers = {"Content-Type": "application/json", "X-MotionModel-Timestamp": timestamp}
    if secret is not None:
        headers["X-MotionModel-Signature"] = signature(secret, timestamp, body)
    try:
        response = httpx.post(job.callback_url, content=body, headers=headers, timeout=timeout_s)
        response.raise_for_status()
    except httpx.HTTPError as exc:
        log.warning("callback for job %s to %s failed: %s", job.id, job.callback_url, exc)
        return False
    return True
