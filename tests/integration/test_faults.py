"""Faults under load, on a Postgres cluster and a Redis of the test's own (initdb/pg_ctl and
redis-server on free ports in a temporary folder, so restarting them touches nothing else):
batches running while Postgres restarts, Redis is killed and restarted, and a worker is killed.
Every job must end succeeded or failed with a code, none lost, no clip stored twice, none stuck
longer than ``BOUND_S`` after the last fault."""

from __future__ import annotations

import contextlib
import glob
import os
import secrets
import shutil
import subprocess
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
import sqlalchemy as sa

from tests.integration.conftest import Stack, free_port, launch, service_env, wait_for
from tests.integration.infra import unavailable
from tests.integration.test_flow import zip_of

BOUND_S = 180.0  # a job must be final this long after the last fault
PG_BIN = sorted(glob.glob("/usr/lib/postgresql/*/bin"))


def _as_owner(cmd: list[str]) -> list[str]:
    # initdb and postgres refuse to run as root; run them as nobody then.
    return ["runuser", "-u", "nobody", "--", *cmd] if os.geteuid() == 0 else cmd


class Postgres:
    def __init__(self, root: Path) -> None:
        self.bin = Path(PG_BIN[-1])
        self.data = root / "pgdata"
        self.port = free_port()
        self.log = root / "postgres.log"
        if os.geteuid() == 0:
            shutil.chown(root, "nobody")
        subprocess.run(
            _as_owner(
                [str(self.bin / "initdb"), "-D", str(self.data), "-A", "trust", "-U", "mm", "--no-sync"]
            ),
            check=True,
            capture_output=True,
        )

    def ctl(self, *args: str) -> None:
        options = f"-p {self.port} -k {self.data} -c listen_addresses=127.0.0.1 -c fsync=off"
        subprocess.run(
            _as_owner(
                [
                    str(self.bin / "pg_ctl"),
                    "-D",
                    str(self.data),
                    "-l",
                    str(self.log),
                    "-o",
                    options,
                    "-w",
                    *args,
                ]
            ),
            check=True,
            capture_output=True,
            timeout=120,
        )

    def url_of(self, database: str) -> str:
        return f"postgresql+psycopg://mm@127.0.0.1:{self.port}/{database}"

    @property
    def url(self) -> str:
        return self.url_of("mm")


class Redis:
    def __init__(self, root: Path) -> None:
        self.root = root
        self.port = free_port()
        self.proc: subprocess.Popen[bytes] | None = None

    def start(self) -> None:
        # Append-only file in our folder: a restarted Redis keeps the queued messages, as compose's.
        self.proc = subprocess.Popen(
            [
                "redis-server",
                "--port",
                str(self.port),
                "--bind",
                "127.0.0.1",
                "--dir",
                str(self.root),
                "--appendonly",
                "yes",
                "--save",
                "",
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        wait_for(self._up, timeout=30, what="redis-server")

    def _up(self) -> bool:
        import redis

        try:
            return bool(redis.Redis(port=self.port, socket_connect_timeout=1).ping())
        except redis.RedisError:
            return False

    def kill(self) -> None:
        assert self.proc is not None
        self.proc.kill()
        self.proc.wait(timeout=10)

    @property
    def url(self) -> str:
        return f"redis://127.0.0.1:{self.port}/0"


@pytest.fixture
def own_stack(tmp_path: Path) -> Iterator[tuple[Stack, Postgres, Redis]]:
    if not PG_BIN or shutil.which("redis-server") is None:
        unavailable("initdb/pg_ctl or redis-server", FileNotFoundError("not installed"))
    # Not under pytest's tmp_path: its parents are root's alone, and postgres runs as nobody.
    root = Path(tempfile.mkdtemp(prefix="motionmodel-faults-"))
    pg, rd = Postgres(root), Redis(root)
    pg.ctl("start")
    rd.start()
    try:
        admin = sa.create_engine(pg.url_of("postgres"), isolation_level="AUTOCOMMIT")
        with admin.connect() as conn:
            conn.execute(sa.text("CREATE DATABASE mm"))
        admin.dispose()
        from motionapi.migrate import upgrade_head

        upgrade_head(pg.url)
        port, key = free_port(), f"faults-{secrets.token_hex(12)}"
        env = service_env(
            key,
            port,
            database_url=pg.url,
            broker_url=rd.url,
            blob_store="database",
            job_stale_after_s="20",
            reap_interval_s="2",
            db_pool_timeout_s="5",
        )
        logs = tmp_path / "logs"
        logs.mkdir()
        with launch(env, logs, key, port) as stack:
            yield stack, pg, rd
    finally:
        with contextlib.suppress(Exception):
            rd.kill()
        with contextlib.suppress(Exception):
            pg.ctl("stop", "-m", "immediate")
        shutil.rmtree(root, ignore_errors=True)


def _get(client: httpx.Client, url: str) -> dict | None:
    try:
        r = client.get(url, timeout=10)
    except httpx.HTTPError:
        return None
    return r.json() if r.status_code == 200 else None


def test_postgres_restart_redis_restart_and_worker_kill_mid_batch(
    own_stack: tuple[Stack, Postgres, Redis], mocap_dir: Path
) -> None:
    stack, pg, rd = own_stack
    clips = sorted((mocap_dir / "walk").glob("bandai*/*.bvh")) + sorted(
        (mocap_dir / "run").glob("bandai*/*.bvh")
    )
    batches = [clips[k : k + 30] for k in range(0, 90, 30)]
    with stack.client() as client:
        urls = []
        for n, batch in enumerate(batches):
            r = client.post(
                "/v1/motions:batch", files={"archive": (f"b{n}.zip", zip_of(batch), "application/zip")}
            )
            assert r.status_code == 202, r.text
            urls.append(r.headers["location"])
        wait_for(
            lambda: (_get(client, urls[0]) or {}).get("progress", 0) > 0.1,
            timeout=120,
            what="a running batch",
        )

        pg.ctl("restart", "-m", "fast")  # mid-batch: the worker's and the API's connections die
        time.sleep(2)
        rd.kill()  # with jobs still queued behind the running one
        time.sleep(1)
        rd.start()
        stack.kill_worker(stack.workers[-1])
        stack.start_worker()
        last_fault = time.monotonic()

        finals: dict[str, dict] = {}
        while len(finals) < len(urls) and time.monotonic() - last_fault < BOUND_S:
            for url in urls:
                job = _get(client, url)
                if job and job["state"] in {"succeeded", "failed", "cancelled"}:
                    finals[url] = job
            time.sleep(0.5)
        assert len(finals) == len(urls), {u: _get(client, u) for u in urls if u not in finals}
        for job in finals.values():
            assert job["state"] == "succeeded" or (job["state"] == "failed" and job["error"]["code"]), job
        stored = client.get("/v1/motions", params={"limit": 500}).json()
        names = [m["name"] for m in stored["items"]]
        assert len(names) == len(set(names)) == stored["total"]  # no clip stored twice
        expected = {p.stem for batch in batches for p in batch}
        succeeded = [j for j in finals.values() if j["state"] == "succeeded"]
        assert sum(j["result"]["imported"] for j in succeeded) == len(names)
        assert set(names) <= expected
