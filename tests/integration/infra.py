"""Real Postgres and Redis for tests: a database of our own per run, a Redis db we alone flush.

Unreachable servers skip the tests on a developer's machine and fail them under ``CI=true``.
Override the servers with ``MOTIONMODEL_TEST_POSTGRES_URL`` (an admin URL, any existing database)
and ``MOTIONMODEL_TEST_REDIS_URL`` (the db number in its path is the one we flush).
"""

from __future__ import annotations

import contextlib
import os
import secrets
from collections.abc import Iterator

import pytest
import sqlalchemy as sa

POSTGRES_ADMIN_URLS = (
    os.environ.get("MOTIONMODEL_TEST_POSTGRES_URL", "postgresql+psycopg://postgres@127.0.0.1:5432/test"),
    "postgresql+psycopg://root@127.0.0.1:5432/test",
)
REDIS_URL = os.environ.get("MOTIONMODEL_TEST_REDIS_URL", "redis://127.0.0.1:6379/13")


def unavailable(what: str, error: BaseException) -> None:
    """Skip the test, or fail it when CI=true (CI must run the integration suite)."""
    message = f"{what} unreachable: {error}"
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(message + " (CI=true: integration tests must run)", pytrace=False)
    pytest.skip(message)


def postgres_admin_url() -> str:
    """The first admin URL that connects; skips/fails the test when none does."""
    last: BaseException | None = None
    for url in POSTGRES_ADMIN_URLS:
        engine = sa.create_engine(url, connect_args={"connect_timeout": 3})
        try:
            with engine.connect():
                return url
        except sa.exc.OperationalError as exc:
            last = exc
        finally:
            engine.dispose()
    assert last is not None
    unavailable("Postgres", last)
    raise AssertionError("unreachable")


@contextlib.contextmanager
def temporary_database() -> Iterator[str]:
    """Create ``motionmodel_it_<random>``, yield its URL, drop it (even if connections remain)."""
    admin_url = postgres_admin_url()
    name = f"motionmodel_it_{secrets.token_hex(6)}"
    admin = sa.create_engine(admin_url, isolation_level="AUTOCOMMIT")
    with admin.connect() as conn:
        conn.execute(sa.text(f'CREATE DATABASE "{name}"'))
    try:
        yield sa.engine.make_url(admin_url).set(database=name).render_as_string(hide_password=False)
    finally:
        with admin.connect() as conn:
            conn.execute(sa.text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
        admin.dispose()


@contextlib.contextmanager
def isolated_redis() -> Iterator[str]:
    """Yield ``REDIS_URL`` after flushing its db (ours alone), and flush it again afterwards."""
    import redis

    client = redis.Redis.from_url(REDIS_URL, socket_connect_timeout=3)
    try:
        client.ping()
    except redis.RedisError as exc:
        unavailable("Redis", exc)
    client.flushdb()
    try:
        yield REDIS_URL
    finally:
        client.flushdb()
        client.close()
