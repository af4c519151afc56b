"""The worker's settings (environment variables ``MOTIONMODEL_*``), validated at start."""

from __future__ import annotations

from pydantic import Field, SecretStr, ValidationError

from motionstore.config import StoreSettings, describe_validation_error


class WorkerSettings(StoreSettings):
    """What the worker reads from its environment. See ``StoreSettings`` for the shared part."""

    webhook_secret: SecretStr | None = Field(
        default=None, description="HMAC-SHA256 key signing job callbacks (X-MotionModel-Signature)"
    )
    webhook_timeout_s: float = Field(default=10.0, gt=0)
    reap_on_start: bool = Field(
        default=True, description="re-queue jobs of dead workers when a worker starts"
    )
    reap_interval_s: float = Field(
        default=60.0, gt=0, description="how often a running worker looks for them"
    )


def load_settings() -> WorkerSettings:
    try:
        return WorkerSettings()
    except ValidationError as exc:
        raise SystemExit(describe_validation_error(exc)) from None
