"""The real stack for integration tests: Postgres (a database of our own), Redis (a db we alone
flush), a Celery worker subprocess and the API in a uvicorn subprocess, over real HTTP.

Blobs go through the Postgres-backed store, as API and workers on different hosts would share
them. Everything is removed afterwards.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import httpx
import pytest

from tests.conftest import REPO_ROOT
from tests.integration.infra import isolated_redis, temporary_database

BIN = Path(sys.executable).parent


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_for(predicate: object, *, timeout: float, what: str, interval: float = 0.1) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():  # type: ignore[operator]
            return
        time.sleep(interval)
    raise AssertionError(f"timed out after {timeout}s waiting for {what}")


def stop_group(proc: subprocess.Popen[bytes]) -> None:
    """SIGKILL whatever is left of ``proc``'s process group (it was started in a session of its own)."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()


@dataclass
class Stack:
    env: dict[str, str]
    base_url: str
    key: str
    logs: Path
    api: subprocess.Popen[bytes] | None = None
    workers: list[subprocess.Popen[bytes]] = field(default_factory=list)

    def client(self, key: str | None = None) -> httpx.Client:
        return httpx.Client(
            base_url=self.base_url, headers={"Authorization": f"Bearer {key or self.key}"}, timeout=60
        )

    def start_api(self) -> None:
        log = (self.logs / "api.log").open("ab")
        self.api = subprocess.Popen(
            [sys.executable, "-m", "motionapi"],
            env=self.env,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
            cwd=REPO_ROOT,
        )

        def ready() -> bool:
            assert self.api is not None
            if self.api.poll() is not None:
                raise AssertionError(f"API exited: {(self.logs / 'api.log').read_text()[-3000:]}")
            try:
                return httpx.get(f"{self.base_url}/readyz", timeout=2).status_code == 200
            except httpx.HTTPError:
                return False

        wait_for(ready, timeout=60, what="the API's /readyz")

    def start_worker(self) -> subprocess.Popen[bytes]:
        """A worker in its own session (so SIGKILL to its group takes its pool processes too)."""
        n = len(self.workers)
        log_path = self.logs / f"worker{n}.log"
        proc = subprocess.Popen(
            [
                str(BIN / "celery"),
                "-A",
                "motionworker.app",
                "worker",
                "--concurrency",
                "1",
                "--loglevel",
                "info",
                "-n",
                f"it{n}-{secrets.token_hex(3)}@%h",
                "--without-gossip",
                "--without-mingle",
            ],
            env=self.env,
            stdout=log_path.open("ab"),
            stderr=subprocess.STDOUT,
            start_new_session=True,
            cwd=REPO_ROOT,
        )
        self.workers.append(proc)

        def ready() -> bool:
            if proc.poll() is not None:
                raise AssertionError(f"worker exited: {log_path.read_text()[-3000:]}")
            return " ready." in log_path.read_text()

        wait_for(ready, timeout=60, what="the Celery worker")
        return proc

    def kill_worker(self, proc: subprocess.Popen[bytes]) -> None:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)

    def stop(self) -> None:
        for proc in [*self.workers, *([self.api] if self.api else [])]:
            if proc.poll() is None:
                # SIGTERM to the main process only, as `docker stop` does: Celery then stops its
                # own pool (a pool process signalled directly can wedge the warm shutdown).
                proc.terminate()
                with contextlib.suppress(subprocess.TimeoutExpired):
                    proc.wait(timeout=20)
            stop_group(proc)


@contextlib.contextmanager
def launch(env: dict[str, str], logs: Path, key: str, port: int) -> Iterator[Stack]:
    """Start the API and one worker with ``env``; stop both afterwards."""
    stack = Stack(env=env, base_url=f"http://127.0.0.1:{port}", key=key, logs=logs)
    try:
        stack.start_api()
        stack.start_worker()
        yield stack
    finally:
        stack.stop()


def service_env(key: str, port: int, **settings: str) -> dict[str, str]:
    env = {
        k: v for k, v in os.environ.items() if not k.startswith("MOTIONMODEL_") or k == "MOTIONMODEL_DATA_DIR"
    }
    env.update(
        MOTIONMODEL_BOOTSTRAP_API_KEY=key,
        MOTIONMODEL_HOST="127.0.0.1",
        MOTIONMODEL_PORT=str(port),
        MOTIONMODEL_LOG_LEVEL="warning",
        **{f"MOTIONMODEL_{name.upper()}": value for name, value in settings.items()},
    )
    return env


@pytest.fixture(scope="session")
def stack(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Stack]:
    """Production shape: Postgres (blobs in it too), Redis, Celery over Redis."""
    from motionapi.migrate import upgrade_head

    with temporary_database() as database_url, isolated_redis() as redis_url:
        upgrade_head(database_url)
        port, key = free_port(), f"it-{secrets.token_hex(16)}"
        env = service_env(key, port, database_url=database_url, broker_url=redis_url, blob_store="database")
        with launch(env, tmp_path_factory.mktemp("logs"), key, port) as running:
            yield running
