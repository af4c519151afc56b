"""Readiness: can we reach the database and the broker?"""

from __future__ import annotations

from sqlalchemy import text
from sqlalchemy.engine import Engine

from motionstore.base import TaskQueue
from motionstore.errors import Unavailable


def check_ready(*, engine: Engine, queue: TaskQueue) -> dict[str, str]:
    """``{"status": "ready", ...}``, or :class:`Unavailable` naming the failing dependency."""
    failures = {}
    try:
        with engine.connect() as conn:
            conn.execute(text("SELECT 1"))
    except Exception as exc:
        failures["database"] = str(exc).splitlines()[0]
    try:
        queue.ping()
    except Exception as exc:
        failures["broker"] = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    if failures:
        raise Unavailable("not ready: " + "; ".join(f"{k}: {v}" for k, v in failures.items()), **failures)
    return {"status": "ready", "database": "ok", "broker": "ok"}
