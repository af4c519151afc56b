"""Alembic environment: motionstore's metadata, the URL from the command line or the settings."""

from __future__ import annotations

import logging.config

from alembic import context

from motionstore.config import StoreSettings
from motionstore.db import make_engine
from motionstore.tables import metadata

config = context.config
if config.config_file_name is not None and config.attributes.get("configure_logging", True):
    logging.config.fileConfig(config.config_file_name, disable_existing_loggers=False)

target_metadata = metadata


def database_url() -> str:
    """``-x url=...``, else a URL set by the caller (tests), else ``MOTIONMODEL_DATABASE_URL``."""
    url = context.get_x_argument(as_dictionary=True).get("url") or config.get_main_option("sqlalchemy.url")
    return url or StoreSettings().database_url


def run_offline() -> None:
    context.configure(url=database_url(), target_metadata=target_metadata, render_as_batch=True)
    with context.begin_transaction():
        context.run_migrations()


def run_online() -> None:
    engine = make_engine(database_url())
    with engine.connect() as connection:
        # Batch mode rebuilds tables on SQLite, which cannot ALTER most constraints in place.
        context.configure(connection=connection, target_metadata=target_metadata, render_as_batch=True)
        with context.begin_transaction():
            context.run_migrations()
    engine.dispose()


if context.is_offline_mode():
    run_offline()
else:
    run_online()
