"""Concurrent requests cannot deadlock the thread pool against the connection pool.

A route thread that waits for a connection holds a thread; a finished request whose session
still holds a connection needs a thread to give it back. With one of each, two concurrent
uploads of an already stored clip answered 503 after the pool timeout (bench_api: 128 concurrent
uploads with 8 threads, 1.7 req/s and 71 errors), because the duplicate's read was left open.
"""

from __future__ import annotations

import asyncio
from pathlib import Path

import httpx
from anyio import to_thread

from motionapi.app import create_app
from motionapi.tenants import service as tenants
from motionstore.tables import metadata

from .conftest import RecordingQueue, make_settings

CONCURRENT = 6


async def _uploads(app: object, key: str, clip: Path) -> list[int]:
    # One route thread and one connection: the smallest pools where the cycle can close.
    to_thread.current_default_thread_limiter().total_tokens = 1
    transport = httpx.ASGITransport(app=app)  # type: ignore[arg-type]
    headers = {"Authorization": f"Bearer {key}"}
    files = {"file": (clip.name, clip.read_bytes(), "application/octet-stream")}
    async with httpx.AsyncClient(
        transport=transport, base_url="http://api", headers=headers, timeout=60
    ) as c:
        first = await c.post("/v1/motions", files=files)
        assert first.status_code == 201, first.text
        again = await asyncio.gather(*(c.post("/v1/motions", files=files) for _ in range(CONCURRENT)))
        fresh = await c.get("/v1/motions")
        assert fresh.status_code == 200 and fresh.json()["total"] == 1
        return [r.status_code for r in again]


def test_concurrent_re_uploads_on_one_thread_and_one_connection_all_answer(
    tmp_path: Path, bandai2_clips: list[Path]
) -> None:
    settings = make_settings(
        tmp_path, api_threads=1, db_pool_size=1, db_max_overflow=0, db_pool_timeout_s=2.0
    )
    app = create_app(settings, queue=RecordingQueue())
    runtime = app.state.runtime
    metadata.create_all(runtime.engine)
    with runtime.sessions() as session:
        key = tenants.create_key(session=session, tenant_name="acme")
    try:
        statuses = asyncio.run(_uploads(app, key, bandai2_clips[0]))
    finally:
        runtime.close()
    # Each re-upload is reported as the stored motion (200), none times out waiting (503).
    assert statuses == [200] * CONCURRENT
