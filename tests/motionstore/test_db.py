"""The engine's pool on Postgres: idle connections pinged at checkout, busy ones not; autocommit reads."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
import sqlalchemy as sa

from motionstore.db import make_engine, make_reader
from tests.integration.infra import temporary_database

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def postgres_url() -> Iterator[str]:
    with temporary_database() as url:
        yield url


def _kill_pooled_connection(engine: sa.Engine) -> None:
    """Terminate the server side of the one connection in ``engine``'s pool (a restart, for it)."""
    with engine.connect() as conn:
        pid = conn.scalar(sa.text("SELECT pg_backend_pid()"))
    admin = sa.create_engine(engine.url, poolclass=sa.NullPool)
    with admin.connect() as conn:
        assert conn.scalar(sa.text("SELECT pg_terminate_backend(:pid)"), {"pid": pid}) is True
    admin.dispose()


def test_a_dead_connection_idle_past_the_threshold_is_replaced_at_checkout(postgres_url: str) -> None:
    engine = make_engine(postgres_url, ping_after_idle_s=0.0, pool_size=1, max_overflow=0)
    _kill_pooled_connection(engine)
    with engine.connect() as conn:  # the ping fails, the pool connects anew: no error
        assert conn.scalar(sa.text("SELECT 1")) == 1
    engine.dispose()


def test_a_connection_reused_within_the_threshold_is_not_pinged(postgres_url: str) -> None:
    engine = make_engine(postgres_url, ping_after_idle_s=3600.0, pool_size=1, max_overflow=0)
    _kill_pooled_connection(engine)
    with pytest.raises(sa.exc.OperationalError) as failed, engine.connect() as conn:
        conn.execute(sa.text("SELECT 1"))  # no ping: the statement meets the dead connection
    assert failed.value.connection_invalidated  # ... as a disconnect, which the API answers 503
    with engine.connect() as conn:  # and the pool replaced it
        assert conn.scalar(sa.text("SELECT 1")) == 1
    engine.dispose()


def test_the_reader_runs_each_statement_outside_a_transaction(postgres_url: str) -> None:
    engine = make_engine(postgres_url, pool_size=1, max_overflow=0)
    with make_reader(engine).connect() as conn:
        conn.execute(sa.text("SELECT 1"))
        assert conn.connection.dbapi_connection.info.transaction_status.name == "IDLE"  # type: ignore[union-attr]
    with engine.connect() as conn:  # the same pooled connection, transactional again for writers
        conn.execute(sa.text("SELECT 1"))
        assert conn.connection.dbapi_connection.info.transaction_status.name == "INTRANS"  # type: ignore[union-attr]
    engine.dispose()
