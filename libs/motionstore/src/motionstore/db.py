"""Engine and session factory for sqlite:///path or postgresql+psycopg://... URLs."""

from __future__ import annotations

import time
from typing import Any

from sqlalchemy import create_engine, event
from sqlalchemy.engine import Engine
from sqlalchemy.exc import DisconnectionError
from sqlalchemy.orm import Session, sessionmaker


def _sqlite_pragmas(dbapi_connection: Any, _record: Any) -> None:
    # WAL lets the API read while a worker writes; busy_timeout makes writers queue instead of
    # failing with "database is locked"; SQLite leaves foreign keys off unless asked.
    cursor = dbapi_connection.cursor()
    cursor.execute("PRAGMA journal_mode=WAL")
    cursor.execute("PRAGMA busy_timeout=30000")
    cursor.execute("PRAGMA foreign_keys=ON")
    cursor.close()


# A Postgres connection back in the pool for less than this is not pinged when checked out.
PING_AFTER_IDLE_S = 1.0


def _ping_idle_connections(engine: Engine, after_idle_s: float) -> None:
    """Ping a pooled connection at checkout only if it sat idle ``after_idle_s`` or longer.

    SQLAlchemy's ``pool_pre_ping`` pings at every checkout: one of a warm GET's four round trips
    to Postgres. Under load a connection comes back within milliseconds, and one that died since
    (a database restart) fails its statement as a disconnect, which invalidates every older
    connection of the pool: a restart under load costs each process one more failed request (a
    503 with Retry-After, like those in flight when it happened), and after a quiet spell the
    ping finds the dead connection first, as before."""

    @event.listens_for(engine, "checkin")
    def _returned(_dbapi_connection: Any, record: Any) -> None:
        record.info["returned_at"] = time.monotonic()

    @event.listens_for(engine, "checkout")
    def _ping_if_idle(dbapi_connection: Any, record: Any, _proxy: Any) -> None:
        now = time.monotonic()
        idle = now - record.info.get("returned_at", now)  # a new connection has no entry
        if idle < after_idle_s:
            return
        try:
            alive = engine.dialect.do_ping(dbapi_connection)
        except engine.dialect.loaded_dbapi.Error as exc:
            raise DisconnectionError(f"a pooled connection idle {idle:.0f} s is dead") from exc
        if not alive:
            raise DisconnectionError("pooled connection failed its ping")


def make_engine(url: str, *, ping_after_idle_s: float = PING_AFTER_IDLE_S, **kwargs: Any) -> Engine:
    """An engine for ``url`` (``sqlite:///path`` or ``postgresql+psycopg://...``).

    SQLite connections get WAL, a busy timeout and foreign keys; a Postgres connection that sat
    in the pool ``ping_after_idle_s`` or longer is pinged before use, so a database restarted
    during a quiet spell does not fail the first request. ``pool_size``, ``max_overflow`` and
    ``pool_timeout`` (from the settings) bound the connections per process.
    """
    if url.startswith("sqlite"):
        if url in ("sqlite://", "sqlite:///:memory:"):
            # One shared in-memory connection: there is no pool to size.
            kwargs = {k: v for k, v in kwargs.items() if not k.startswith(("pool_", "max_overflow"))}
        engine = create_engine(url, connect_args={"check_same_thread": False}, **kwargs)
        event.listen(engine, "connect", _sqlite_pragmas)
        return engine
    engine = create_engine(url, **kwargs)
    _ping_idle_connections(engine, ping_after_idle_s)
    return engine


def make_sessionmaker(engine: Engine) -> sessionmaker[Session]:
    """Sessions that keep loaded attributes after commit (services return them to routes)."""
    return sessionmaker(bind=engine, expire_on_commit=False)


def make_reader(engine: Engine) -> Engine:
    """``engine``'s pool with each statement its own transaction (autocommit), for requests that
    only read, in one statement: no BEGIN and COMMIT around it (two of a GET's four round trips
    to Postgres, with the pre-ping). Never for writes or for reads that must agree with each other."""
    return engine.execution_options(isolation_level="AUTOCOMMIT")
