"""The API's settings (environment variables ``MOTIONMODEL_*``), read once and validated at start."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field, SecretStr, ValidationError

from motionstore.config import StoreSettings, describe_validation_error

MIB = 1 << 20


class ApiSettings(StoreSettings):
    """Everything the API reads from its environment. See ``StoreSettings`` for the shared part."""

    host: str = Field(default="127.0.0.1", description="interface to listen on")
    port: int = Field(default=8000, ge=1, le=65535, description="TCP port (MOTIONMODEL_PORT)")
    api_workers: int = Field(
        default=1, ge=1, le=64, description="uvicorn worker processes (each with its own pool and cache)"
    )
    api_threads: int = Field(
        default=8,
        ge=1,
        le=1000,
        description="threads each API process runs sync routes on (their database work and synthesis)",
    )
    api_balance_margin: int = Field(
        default=2,
        ge=0,
        le=1000,
        description="with several processes, one with more than this many requests in flight above the "
        "least loaded answers with Connection: close, so that its client reconnects (0: off)",
    )
    load_board: Path | None = Field(
        default=None,
        description="set by `python -m motionapi` for its processes: the file where each writes its "
        "requests in flight (api_balance_margin)",
    )
    max_upload_bytes: int = Field(default=32 * MIB, gt=0, description="largest single-clip upload")
    max_batch_bytes: int = Field(default=512 * MIB, gt=0, description="largest zip upload")
    max_batch_files: int = Field(default=5000, gt=0, description="most entries in one zip")
    max_batch_uncompressed_bytes: int = Field(
        default=4096 * MIB, gt=0, description="most bytes a zip may expand to (zip bombs)"
    )
    max_video_bytes: int = Field(default=512 * MIB, gt=0, description="largest video upload")
    max_video_seconds: float = Field(default=1800.0, gt=0, description="longest video accepted for tracking")
    max_video_pixels: int = Field(default=3840 * 2160, gt=0, description="most pixels per video frame")
    max_trajectory_bytes: int = Field(default=64 * MIB, gt=0, description="largest trajectory file upload")
    bootstrap_api_key: SecretStr | None = Field(
        default=None, description="when set, tenant 'default' is created with this key at start"
    )
    auto_migrate: bool = Field(default=False, description="run Alembic upgrade head at start (embedded mode)")
    model_cache_size: int = Field(
        default=16, ge=1, le=4096, description="trained models each API process keeps loaded for synthesis"
    )
    auth_cache_ttl_s: float = Field(
        default=5.0,
        ge=0,
        le=3600,
        description="seconds an authenticated key is remembered per process (a revoked key works that "
        "long at most; 0: look every key up)",
    )
    rig_cache_size: int = Field(
        default=64, ge=1, le=4096, description="rigs each API process keeps read for retargeting"
    )
    data_dir: Path | None = Field(
        default=None,
        description="the shared data folder (MOTIONMODEL_DATA_DIR): the built-in rigs' skeletons "
        "are read from its mocap/ clips; without it no built-in rig is offered",
    )
    fbx_workers: int = Field(default=2, ge=1, le=64, description="FBX conversions (Blender) run at once")
    fbx_waiting: int = Field(
        default=4, ge=0, le=1024, description="FBX requests that may wait for a converter; more are a 503"
    )
    fbx_timeout_s: float = Field(
        default=120.0,
        gt=0,
        le=3600,
        description="seconds an FBX request may take, waiting included; then 504",
    )
    max_sync_command_steps: int = Field(
        default=24,
        ge=0,
        le=10_000,
        description="longest command (estimated steps over all characters) answered in the request; "
        "longer ones run as a job",
    )
    log_level: str = Field(default="info", pattern="^(critical|error|warning|info|debug)$")


class SettingsError(SystemExit):
    """Raised at start-up with one line per bad environment variable."""


def load_settings() -> ApiSettings:
    """Read and validate the settings; a bad value exits with a message naming the variable."""
    try:
        return ApiSettings()
    except ValidationError as exc:
        raise SettingsError(describe_validation_error(exc)) from None
