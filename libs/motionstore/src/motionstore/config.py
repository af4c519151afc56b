"""Settings every service shares (database, broker, blob store); each service subclasses them.

Environment variables carry the ``MOTIONMODEL_`` prefix, e.g. ``MOTIONMODEL_DATABASE_URL``.
"""

from __future__ import annotations

from pydantic import Field, ValidationError, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

from motionstore.callbacks import AllowList

ENV_PREFIX = "MOTIONMODEL_"


class StoreSettings(BaseSettings):
    """Where state lives. Defaults are the embedded mode: SQLite, files under ./var, local broker.

    An empty variable counts as unset (compose passes ``${X:-}`` through as "").
    """

    model_config = SettingsConfigDict(env_prefix=ENV_PREFIX, extra="ignore", env_ignore_empty=True)

    database_url: str = Field(
        default="sqlite:///var/motionmodel.sqlite3",
        description="SQLAlchemy URL: sqlite:///path or postgresql+psycopg://user@host/db",
    )
    broker_url: str = Field(
        default="sqla+sqlite:///var/broker.sqlite3",
        description="Celery broker: redis://host:6379/0, or sqla+sqlite:///path for the embedded mode",
    )
    blob_store: str = Field(
        default="file://var/blobs", description="file://<directory> or 'database' (blobs in Postgres)"
    )
    job_stale_after_s: float = Field(
        default=300.0,
        gt=0,
        description="a running job whose worker on another host is silent this long is re-queued",
    )

    db_pool_size: int = Field(
        default=10, ge=1, le=1000, description="database connections each process keeps open"
    )
    db_max_overflow: int = Field(
        default=20, ge=0, le=1000, description="connections opened beyond the pool under load"
    )
    db_pool_timeout_s: float = Field(
        default=10.0, gt=0, le=600, description="how long a request waits for a free connection (then 503)"
    )

    webhook_allow: str = Field(
        default="",
        max_length=10_000,
        description="comma-separated host names and CIDR networks callbacks may reach although not public",
    )

    def engine_options(self) -> dict[str, float | int]:
        """Keyword arguments of :func:`motionstore.db.make_engine` for the pool settings."""
        return {
            "pool_size": self.db_pool_size,
            "max_overflow": self.db_max_overflow,
            "pool_timeout": self.db_pool_timeout_s,
        }

    @field_validator("database_url")
    @classmethod
    def _known_database(cls, value: str) -> str:
        if not value.startswith(("sqlite", "postgresql")):
            raise ValueError("expected sqlite:///<path> or postgresql+psycopg://<user>@<host>/<db>")
        return value

    @field_validator("webhook_allow")
    @classmethod
    def _known_allow_list(cls, value: str) -> str:
        AllowList.parse(value.split(","))  # a ValueError names the bad entry
        return value

    def callback_allow_list(self) -> AllowList:
        """The ``webhook_allow`` entries, parsed."""
        return AllowList.parse(self.webhook_allow.split(","))

    @field_validator("blob_store")
    @classmethod
    def _known_blob_store(cls, value: str) -> str:
        if not (value.startswith("file://") or value == "database"):
            raise ValueError("expected file://<directory> or database")
        return value


def describe_validation_error(exc: ValidationError) -> str:
    """One line per bad setting, naming its environment variable and what was expected."""
    lines = ["invalid settings:"]
    for error in exc.errors():
        field = ".".join(str(part) for part in error["loc"])
        lines.append(f"  {ENV_PREFIX}{field.upper()}: {error['msg']}")
    return "\n".join(lines)
