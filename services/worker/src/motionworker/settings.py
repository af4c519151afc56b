"""The worker's settings (environment variables ``MOTIONMODEL_*``), validated at start."""

from __future__ import annotations

from pydantic import Field, ValidationError

from motionstore.config import StoreSettings, describe_validation_error


class WorkerSettings(StoreSettings):
    """What the worker reads from its environment. See ``StoreSettings`` for the shared part."""

    webhook_timeout_s: float = Field(
        default=5.0, gt=0, le=60, description="longest one callback attempt may take"
    )
    webhook_max_attempts: int = Field(
        default=6, ge=1, le=50, description="attempts per callback before it is given up (logged)"
    )
    webhook_backoff_s: float = Field(
        default=5.0, gt=0, le=3600, description="wait before the first retry; doubles each time"
    )
    webhook_backoff_cap_s: float = Field(default=600.0, gt=0, le=86400, description="longest wait")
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
