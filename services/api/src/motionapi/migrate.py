"""Run the Alembic migrations from code (embedded mode, the compose ``migrate`` service, tests)."""

from __future__ import annotations

from pathlib import Path

from alembic import command
from alembic.config import Config


def find_alembic_ini() -> Path:
    """``alembic.ini`` at the repository root (or ``MOTIONMODEL_ALEMBIC_INI``)."""
    import os

    if explicit := os.environ.get("MOTIONMODEL_ALEMBIC_INI"):
        return Path(explicit)
    for parent in Path(__file__).resolve().parents:
        if (parent / "alembic.ini").is_file():
            return parent / "alembic.ini"
    raise FileNotFoundError("alembic.ini not found above the motionapi package; set MOTIONMODEL_ALEMBIC_INI")


def upgrade_head(database_url: str) -> None:
    config = Config(str(find_alembic_ini()))
    config.set_main_option("sqlalchemy.url", database_url)
    config.attributes["configure_logging"] = False
    command.upgrade(config, "head")
