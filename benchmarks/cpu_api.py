"""CPU time per request of the API's hot operations, in process: what a loaded machine distorts least.

The app is driven over ASGI (no sockets, no HTTP parsing: that part is the trivial-route floor
``bench_api.py`` measures beside it), ``--concurrency`` requests in flight on the app's own
thread pool, and ``time.process_time`` is read around ``--requests`` of each operation after a
warm-up. The same requests as ``bench_api.py``: GETs cycle over the stored walk takes,
synthesis over nine speeds inside the model's knob range (4 cycles, BVH). ``--profile DIR``
writes a cProfile of each operation there (the sync work then runs on the loop's thread, where
cProfile sees it, and the CPU figures printed include the profiler). Projected throughput on
2 cores is ``2 / (CPU s per request)``, a projection, not a measurement: neither the HTTP
floor nor Postgres's own CPU is in it.

    python benchmarks/cpu_api.py [--backends embedded,postgres] [--requests 400] [--rounds 1]
        [--profile /tmp/prof]
"""

from __future__ import annotations

import argparse
import asyncio
import cProfile
import json
import os
import secrets
import statistics
import sys
import tempfile
import time
from collections.abc import AsyncIterator, Iterator
from contextlib import asynccontextmanager, contextmanager, nullcontext
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import httpx
from anyio import to_thread

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_api import WALKS, postgres_database

from motionapi.app import create_app
from motionapi.settings import ApiSettings
from motionapi.tenants import service as tenants
from motionstore.base import JobMessage, TaskSpec
from motionstore.tables import metadata
from motionworker.pipelines import train_model
from motionworker.runner import run_job

threaded_run_sync = to_thread.run_sync


async def inline_run_sync(func: Any, *args: Any, **_: Any) -> Any:
    """While profiling: a sync route runs on the event loop's thread, where cProfile sees it (it
    sees one thread only; the thread hand-off it hides is measured without --profile)."""
    return func(*args)


class CollectingQueue:
    """A task queue that keeps the jobs sent, run here in process (no broker, no worker)."""

    def __init__(self) -> None:
        self.sent: list[Any] = []

    def send(self, spec: TaskSpec, message: JobMessage) -> None:
        self.sent.append(message.job_id)

    def ping(self) -> None:
        return None


@contextmanager
def app_on(backend: str, tmp: Path) -> Iterator[tuple[Any, CollectingQueue]]:
    database = postgres_database() if backend == "postgres" else nullcontext(f"sqlite:///{tmp}/api.sqlite3")
    with database as url:
        settings = ApiSettings(
            database_url=url,
            blob_store="database" if backend == "postgres" else f"file://{tmp}/blobs",
            broker_url="memory://",
            log_level="warning",
        )
        queue = CollectingQueue()
        app = create_app(settings, queue=queue)
        metadata.create_all(app.state.runtime.engine)
        try:
            yield app, queue
        finally:
            app.state.runtime.close()


async def seed(
    client: httpx.AsyncClient, app: Any, queue: CollectingQueue
) -> tuple[list[str], str, list[float]]:
    """The walk takes uploaded and a walk model trained on them (in process); nine speeds."""
    ids = []
    for clip in WALKS:
        r = await client.post(
            "/v1/motions", files={"file": (clip.name, clip.read_bytes())}, data={"labels": "walk"}
        )
        r.raise_for_status()
        ids.append(r.json()["id"])
    r = await client.post("/v1/models", json={"motion_ids": ids, "action": "walk"})
    r.raise_for_status()
    runtime = app.state.runtime
    for job_id in queue.sent:
        outcome = await asyncio.to_thread(
            run_job, job_id, train_model.run, sessions=runtime.sessions, blobs=runtime.blobs
        )
        if outcome != "succeeded":
            raise RuntimeError(f"training {job_id}: {outcome}")
    state = (await client.get(r.headers["Location"])).json()
    model_id = state["result"]["model_id"]
    report = (await client.get(f"/v1/models/{model_id}")).json()["report"]
    low, high = next(k["training_range"] for k in report["knobs"] if k["name"] == "speed")
    return ids, model_id, [low + (high - low) * (0.2 + 0.6 * i / 8) for i in range(9)]


async def asgi_request(
    app: Any, method: str, path: str, headers: list[tuple[bytes, bytes]], body: bytes
) -> tuple[int, bytes]:
    """One request straight into the ASGI app (httpx's client cost about as much as the GET)."""
    raw_path, _, query = path.partition("?")
    scope = {
        "type": "http",
        "asgi": {"version": "3.0"},
        "http_version": "1.1",
        "method": method,
        "scheme": "http",
        "path": raw_path,
        "raw_path": raw_path.encode(),
        "query_string": query.encode(),
        "root_path": "",
        "headers": [*headers, (b"content-length", str(len(body)).encode())],
        "client": ("127.0.0.1", 1),
        "server": ("api", 80),
    }
    sent = False
    status, chunks = 0, []

    async def receive() -> dict[str, Any]:
        nonlocal sent
        if sent:
            await asyncio.Event().wait()  # a client that stays connected
        sent = True
        return {"type": "http.request", "body": body, "more_body": False}

    async def send(message: dict[str, Any]) -> None:
        nonlocal status
        if message["type"] == "http.response.start":
            status = message["status"]
        elif message["type"] == "http.response.body":
            chunks.append(message.get("body", b""))

    await app(scope, receive, send)
    return status, b"".join(chunks)


async def drive(app: Any, key: str, requests: list[tuple[str, str, Any]], concurrency: int) -> None:
    pending = iter(requests)
    headers = [(b"host", b"api"), (b"authorization", f"Bearer {key}".encode())]
    json_headers = [*headers, (b"content-type", b"application/json")]

    async def one_lane() -> None:
        for method, path, body in pending:
            data = b"" if body is None else json.dumps(body).encode()
            status, out = await asgi_request(
                app, method, path, headers if body is None else json_headers, data
            )
            if status != 200:
                raise RuntimeError(f"{method} {path}: {status} {out[:300]!r}")

    await asyncio.gather(*(one_lane() for _ in range(concurrency)))


@dataclass
class Seeded:
    """An app over ASGI with a key, a client holding it, the walk takes, their model and nine speeds."""

    app: Any
    key: str
    client: httpx.AsyncClient
    ids: list[str]
    model_id: str
    speeds: list[float]


@asynccontextmanager
async def seeded(backend: str) -> AsyncIterator[Seeded]:
    with tempfile.TemporaryDirectory(prefix="cpu-api-") as tmp, app_on(backend, Path(tmp)) as (app, queue):
        with app.state.runtime.sessions() as session:
            key = tenants.create_key(session=session, tenant_name=f"bench-{secrets.token_hex(3)}")
        transport = httpx.ASGITransport(app=app)
        async with (
            app.router.lifespan_context(app),
            httpx.AsyncClient(
                transport=transport, base_url="http://api", headers={"Authorization": f"Bearer {key}"}
            ) as client,
        ):
            ids, model_id, speeds = await seed(client, app, queue)
            yield Seeded(app, key, client, ids, model_id, speeds)


async def measure(backend: str, args: argparse.Namespace) -> list[str]:
    lines = []
    async with seeded(backend) as s:
        app, key = s.app, s.key
        plans: dict[str, list[tuple[str, str, Any]]] = {
            "get": [("GET", f"/v1/motions/{i}", None) for i in s.ids],
            "synthesize": [
                (
                    "POST",
                    f"/v1/models/{s.model_id}/synthesize?format=bvh",
                    {"cycles": 4, "knobs": {"speed": speed}},
                )
                for speed in s.speeds
            ],
        }
        for op in args.operations:
            plan = plans[op]
            n = args.requests if op == "get" else max(args.requests // 8, 20)
            batch = [plan[i % len(plan)] for i in range(n)]
            await drive(app, key, batch[: max(n // 4, 10)], args.concurrency)  # warm-up
            profile = cProfile.Profile() if args.profile else None
            if profile is not None:
                profile.enable()
                to_thread.run_sync = inline_run_sync  # type: ignore[assignment]
            rounds = []
            for k in range(args.rounds):
                if args.paced:
                    print(f"TURN {backend} {op} {k}", flush=True)
                    sys.stdin.readline()  # nothing else runs meanwhile: blocking the loop is fine
                cpu0 = time.process_time()
                await drive(app, key, batch, args.concurrency)
                rounds.append(1e3 * (time.process_time() - cpu0) / n)
                if args.paced:
                    print(f"ROUND {backend} {op} {rounds[-1]:.4f}", flush=True)
            if profile is not None:
                profile.disable()
                to_thread.run_sync = threaded_run_sync
                Path(args.profile).mkdir(parents=True, exist_ok=True)
                profile.dump_stats(Path(args.profile) / f"{backend}-{op}.prof")
            cpu_ms = statistics.median(rounds)
            spread = f" (rounds {min(rounds):.2f}-{max(rounds):.2f})" if len(rounds) > 1 else ""
            lines.append(
                f"{backend:<9} {op:<11} {n:5d} requests  CPU {cpu_ms:6.2f} ms/req{spread}  "
                f"projected {2e3 / cpu_ms:7.0f} req/s on 2 cores"
            )
            print(lines[-1], flush=True)
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--backends", default="embedded,postgres")
    parser.add_argument("--operations", default="get,synthesize")
    parser.add_argument("--requests", type=int, default=400, help="GETs measured (synthesis: an eighth)")
    parser.add_argument("--concurrency", type=int, default=8, help="requests in flight")
    parser.add_argument(
        "--rounds", type=int, default=1, help="measure the requests this many times; the median is printed"
    )
    parser.add_argument(
        "--paced",
        action="store_true",
        help="before each round print TURN and wait for a line on stdin (cpu_api_ab.py alternates two)",
    )
    parser.add_argument("--profile", default=None, help="a folder for one cProfile per operation")
    args = parser.parse_args()
    args.operations = args.operations.split(",")
    os.environ.setdefault("MOTIONMODEL_LOG_LEVEL", "warning")
    for backend in args.backends.split(","):
        asyncio.run(measure(backend, args))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
