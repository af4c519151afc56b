"""Health, readiness, metrics, the OpenAPI document and the self-hosted docs pages."""

from __future__ import annotations

from pathlib import Path

import pytest

from motionapi.settings import ApiSettings, SettingsError, load_settings
from tests.api.conftest import Api

METHODS = {"get", "post", "put", "patch", "delete"}


def test_health_and_readiness(api: Api) -> None:
    assert api.client.get("/healthz").json() == {"status": "ok"}
    assert api.client.get("/readyz").json() == {"status": "ready", "database": "ok", "broker": "ok"}


def test_metrics_count_requests_and_jobs(api: Api, bandai2_clips: list[Path]) -> None:
    api.client.get("/v1/motions", headers=api.auth())
    api.client.get("/v1/motions/00000000-0000-0000-0000-000000000000", headers=api.auth())
    text = api.client.get("/metrics").text
    assert 'motionmodel_http_requests_total{method="GET",route="/v1/motions",status="200"} 1.0' in text
    assert 'route="/v1/motions/{motion_id}",status="404"' in text
    assert 'motionmodel_jobs{state="queued"} 0.0' in text
    assert "motionmodel_http_request_duration_seconds_bucket" in text


def test_every_operation_is_documented(api: Api) -> None:
    spec = api.client.get("/openapi.json").json()
    assert spec["info"]["description"]
    operations = [
        (path, m, op) for path, item in spec["paths"].items() for m, op in item.items() if m in METHODS
    ]
    assert len(operations) >= 11
    for path, method, op in operations:
        where = f"{method.upper()} {path}"
        assert op.get("tags"), where
        assert op.get("description") and op.get("summary"), where
        examples = [
            media
            for response in op["responses"].values()
            for media in response.get("content", {}).values()
            if "example" in media or "examples" in media
        ]
        assert examples, f"{where} has no example"
    assert {"/v1/motions", "/v1/motions:batch", "/v1/jobs/{job_id}", "/readyz", "/metrics"} <= set(
        spec["paths"]
    )


def test_docs_pages_use_local_assets(api: Api) -> None:
    for page, asset in (("/docs", "swagger-ui-bundle.js"), ("/redoc", "redoc.standalone.js")):
        html = api.client.get(page).text
        assert f"/docs-assets/{asset}" in html
        assert "cdn.jsdelivr" not in html and "fonts.googleapis" not in html
        script = api.client.get(f"/docs-assets/{asset}")
        assert script.status_code == 200 and len(script.content) > 100_000
    assert api.client.get("/docs-assets/swagger-ui.css").status_code == 200


def test_settings_come_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MOTIONMODEL_PORT", "9123")
    monkeypatch.setenv("MOTIONMODEL_DATABASE_URL", "postgresql+psycopg://u@h/db")
    settings = ApiSettings()
    assert (settings.port, settings.database_url) == (9123, "postgresql+psycopg://u@h/db")


def test_bad_setting_exits_naming_the_variable(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MOTIONMODEL_PORT", "eighty")
    monkeypatch.setenv("MOTIONMODEL_BLOB_STORE", "s3://bucket")
    with pytest.raises(SettingsError) as info:
        load_settings()
    message = str(info.value)
    assert "MOTIONMODEL_PORT" in message and "MOTIONMODEL_BLOB_STORE" in message
    assert "file://<directory> or database" in message


def test_unknown_route_and_method_are_problems(api: Api) -> None:
    missing = api.client.get("/v1/nothing-here", headers=api.auth())
    assert missing.status_code == 404 and missing.headers["content-type"] == "application/problem+json"
    assert missing.json()["type"] == "/problems/not-found"
    wrong = api.client.put("/v1/motions", headers=api.auth())
    assert wrong.status_code == 405 and wrong.json()["type"] == "/problems/method-not-allowed"
