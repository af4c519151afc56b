"""A fresh SQLite schema per test, and one tenant in it."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from sqlalchemy.engine import Engine
from sqlalchemy.orm import Session

from motionstore.db import make_engine, make_sessionmaker
from motionstore.tables import metadata
from motionstore.tenants.repository import TenantRepository
from motionstore.tenants.tables import Tenant


@pytest.fixture
def engine(tmp_path: Path) -> Iterator[Engine]:
    engine = make_engine(f"sqlite:///{tmp_path / 'store.sqlite3'}")
    metadata.create_all(engine)
    yield engine
    engine.dispose()


@pytest.fixture
def session(engine: Engine) -> Iterator[Session]:
    with make_sessionmaker(engine)() as session:
        yield session


@pytest.fixture
def tenant(session: Session) -> Tenant:
    tenant = TenantRepository(session).create("acme")
    session.commit()
    return tenant
