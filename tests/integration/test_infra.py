"""With CI=true an unreachable Postgres or Redis fails the run; elsewhere it skips."""

from __future__ import annotations

import pytest

from tests.integration import infra


def test_unreachable_fails_under_ci(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CI", "true")
    monkeypatch.setattr(infra, "POSTGRES_ADMIN_URLS", ("postgresql+psycopg://nobody@127.0.0.1:1/none",))
    with pytest.raises(pytest.fail.Exception, match="CI=true"):
        infra.postgres_admin_url()


def test_unreachable_redis_fails_under_ci(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CI", "true")
    monkeypatch.setattr(infra, "REDIS_URL", "redis://127.0.0.1:1/13")
    with pytest.raises(pytest.fail.Exception, match="Redis unreachable"), infra.isolated_redis():
        pass


def test_unreachable_skips_elsewhere(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("CI", raising=False)
    monkeypatch.setattr(infra, "POSTGRES_ADMIN_URLS", ("postgresql+psycopg://nobody@127.0.0.1:1/none",))
    with pytest.raises(pytest.skip.Exception, match="Postgres unreachable"):
        infra.postgres_admin_url()
