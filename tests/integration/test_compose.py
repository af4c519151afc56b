"""docker-compose.yml parses, each service has its command and healthcheck, and every MOTIONMODEL_*
variable it sets is a setting the service's Settings class reads (no Docker engine needed)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

from motionapi.settings import ApiSettings
from motionstore.config import ENV_PREFIX, StoreSettings
from motionworker.settings import WorkerSettings
from tests.conftest import REPO_ROOT

SETTINGS: dict[str, type[StoreSettings]] = {
    "api": ApiSettings,
    "migrate": ApiSettings,
    "worker": WorkerSettings,
}


@pytest.fixture(scope="module")
def compose() -> dict[str, Any]:
    return dict(yaml.safe_load((REPO_ROOT / "docker-compose.yml").read_text()))


def env_names(settings: type[StoreSettings]) -> set[str]:
    return {ENV_PREFIX + name.upper() for name in settings.model_fields}


def test_services_and_volumes(compose: dict[str, Any]) -> None:
    services = compose["services"]
    assert {"postgres", "redis", "migrate", "api", "worker"} <= set(services)
    for name in ("postgres", "redis", "api", "worker"):
        assert services[name]["healthcheck"]["test"], name
    for name in ("migrate", "api", "worker", "integration"):
        assert services[name]["command"], name
        dockerfile = REPO_ROOT / services[name]["build"]["dockerfile"]
        assert dockerfile.is_file() and "FROM " in dockerfile.read_text(), name
    assert services["migrate"]["command"][-1] == "migrate"
    assert services["api"]["depends_on"]["migrate"]["condition"] == "service_completed_successfully"
    assert "container_name" not in services["worker"] and "ports" not in services["worker"]  # scalable
    assert services["integration"]["profiles"] == ["integration"]
    assert set(compose["volumes"]) == {"pgdata", "redisdata"}


@pytest.mark.parametrize("service", sorted(SETTINGS))
def test_environment_matches_the_settings_class(compose: dict[str, Any], service: str) -> None:
    environment = compose["services"][service]["environment"]
    names = {k for k in environment if k.startswith(ENV_PREFIX)}
    assert {"MOTIONMODEL_DATABASE_URL", "MOTIONMODEL_BROKER_URL", "MOTIONMODEL_BLOB_STORE"} <= names
    unknown = names - env_names(SETTINGS[service])
    assert not unknown, f"{service} sets variables no setting reads: {sorted(unknown)}"


@pytest.mark.parametrize("service", sorted(SETTINGS))
def test_compose_values_validate(
    compose: dict[str, Any], service: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    for key, value in compose["services"][service]["environment"].items():
        if key.startswith(ENV_PREFIX):
            monkeypatch.setenv(key, "" if str(value).startswith("${") else str(value))
    settings = SETTINGS[service]()
    assert settings.blob_store == "database" and settings.database_url.startswith("postgresql+psycopg://")


def test_integration_profile_targets_the_stack(compose: dict[str, Any]) -> None:
    environment = compose["services"]["integration"]["environment"]
    assert environment["CI"] == "true"
    assert "@postgres:" in environment["MOTIONMODEL_TEST_POSTGRES_URL"]
    assert environment["MOTIONMODEL_TEST_REDIS_URL"].startswith("redis://redis:")
    assert Path(REPO_ROOT / "tests" / "integration" / "infra.py").read_text().count("MOTIONMODEL_TEST_") >= 2
