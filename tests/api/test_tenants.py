"""API keys: 401 without or with a wrong key, another tenant's resources are 404, keys hashed."""

from __future__ import annotations

from pathlib import Path

import pytest
import sqlalchemy
from sqlalchemy import text

from motionstore.tenants.repository import TenantRepository
from motionstore.tenants.tables import Tenant
from tests.api.conftest import Api


def test_missing_and_wrong_keys_are_401(api: Api) -> None:
    for headers in ({}, {"Authorization": "Bearer wrong"}, {"Authorization": f"Bearer {api.key}x"}):
        response = api.client.get("/v1/motions", headers=headers)
        assert response.status_code == 401, headers
        assert response.headers["content-type"] == "application/problem+json"
        assert response.headers["www-authenticate"].startswith("Bearer")


def test_other_tenants_motion_and_job_are_404(api: Api, bandai2_clips: list[Path]) -> None:
    motion = api.client.post(
        "/v1/motions", headers=api.auth(), files={"file": ("a.bvh", bandai2_clips[0].read_bytes())}
    ).json()
    job = api.client.post(
        "/v1/motions:batch",
        headers=api.auth(),
        files={"archive": ("a.zip", _zip(bandai2_clips[0]), "application/zip")},
    ).json()
    other = api.auth(api.other_key)
    for method, url in [
        ("GET", f"/v1/motions/{motion['id']}"),
        ("GET", f"/v1/motions/{motion['id']}/bvh"),
        ("PATCH", f"/v1/motions/{motion['id']}"),
        ("DELETE", f"/v1/motions/{motion['id']}"),
        ("GET", f"/v1/jobs/{job['id']}"),
        ("DELETE", f"/v1/jobs/{job['id']}"),
    ]:
        response = api.client.request(method, url, headers=other, json={} if method == "PATCH" else None)
        assert response.status_code == 404, (method, url)
        assert response.json()["type"] == "/problems/not-found"
    assert api.client.get("/v1/motions", headers=other).json()["total"] == 0
    assert api.client.get("/v1/jobs", headers=other).json()["total"] == 0
    assert api.client.get(f"/v1/motions/{motion['id']}", headers=api.auth()).status_code == 200


def test_keys_are_not_stored_in_clear(api: Api) -> None:
    with api.runtime.engine.connect() as conn:
        dump = "\n".join(str(row) for row in conn.execute(text("SELECT * FROM api_keys")))
    # The secret is everything after the second "_": token_urlsafe may itself contain "_".
    assert api.key not in dump and api.key.split("_", 2)[2] not in dump
    assert api.other_key not in dump


def test_bootstrap_key_makes_tenant_default(tmp_path: Path) -> None:
    from fastapi.testclient import TestClient

    from motionapi.app import create_app
    from motionstore.tables import metadata
    from tests.api.conftest import RecordingQueue, make_settings

    settings = make_settings(tmp_path, bootstrap_api_key="script-key", auto_migrate=True)
    for _ in range(2):  # idempotent across restarts
        app = create_app(settings, queue=RecordingQueue())
        with TestClient(app) as client:
            assert (
                client.get("/v1/motions", headers={"Authorization": "Bearer script-key"}).status_code == 200
            )
    assert set(metadata.tables) <= set(sqlalchemy.inspect(app.state.runtime.engine).get_table_names())


def _zip(path: Path) -> bytes:
    import io
    import zipfile

    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        archive.write(path, path.name)
    return buffer.getvalue()


def test_bootstrap_race_between_replicas(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Two replicas starting together: the second one's insert loses, it re-reads and succeeds."""
    from motionapi.tenants import service as tenants
    from motionstore.db import make_engine, make_sessionmaker
    from motionstore.tables import metadata

    engine = make_engine(f"sqlite:///{tmp_path / 'race.sqlite3'}")
    metadata.create_all(engine)
    sessions = make_sessionmaker(engine)
    original = TenantRepository.by_name
    stale_reads: list[str] = []

    def stale_by_name(self: TenantRepository, name: str) -> Tenant | None:
        # The second replica looked before the first committed: its first read finds nothing.
        if not stale_reads:
            stale_reads.append(name)
            return None
        return original(self, name)

    with sessions() as first, sessions() as second:
        tenants.ensure_bootstrap_key(session=first, plaintext="shared-key")
        monkeypatch.setattr(TenantRepository, "by_name", stale_by_name)
        tenant = tenants.ensure_bootstrap_key(session=second, plaintext="shared-key")
        assert stale_reads == ["default"] and tenant.name == "default"
        assert TenantRepository(second).authenticate("shared-key") == tenant
    engine.dispose()
