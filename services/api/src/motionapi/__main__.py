"""``python -m motionapi``: serve the API with uvicorn on MOTIONMODEL_HOST:MOTIONMODEL_PORT."""

from __future__ import annotations

import logging
import os
import tempfile
from pathlib import Path

import uvicorn
from fastapi import FastAPI

from motionapi.app import create_app
from motionapi.balance import create_board
from motionapi.settings import load_settings


def main() -> None:
    settings = load_settings()
    logging.basicConfig(
        level=settings.log_level.upper(), format="%(asctime)s %(levelname)s %(name)s %(message)s"
    )
    if settings.api_workers == 1:
        uvicorn.run(
            create_app(settings), host=settings.host, port=settings.port, log_level=settings.log_level
        )
        return
    # Several processes: uvicorn imports the factory in each (an app object cannot be shared).
    # Migrate once here, not in every process at the same time.
    if settings.auto_migrate:
        from motionapi.migrate import upgrade_head

        upgrade_head(settings.database_url)
        os.environ["MOTIONMODEL_AUTO_MIGRATE"] = "false"
    with tempfile.TemporaryDirectory(prefix="motionapi-") as tmp:
        if settings.api_balance_margin > 0:
            board = Path(tmp) / "load"
            create_board(board, settings.api_workers)
            os.environ["MOTIONMODEL_LOAD_BOARD"] = str(board)
        uvicorn.run(
            "motionapi.__main__:app_from_environment",
            factory=True,
            workers=settings.api_workers,
            host=settings.host,
            port=settings.port,
            log_level=settings.log_level,
        )


def app_from_environment() -> FastAPI:
    """The app for the settings in the environment (uvicorn's factory in each worker process)."""
    return create_app(load_settings())


if __name__ == "__main__":
    main()
