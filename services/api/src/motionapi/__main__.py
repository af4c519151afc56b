"""``python -m motionapi``: serve the API with uvicorn on MOTIONMODEL_HOST:MOTIONMODEL_PORT."""

from __future__ import annotations

import logging

import uvicorn

from motionapi.app import create_app
from motionapi.settings import load_settings


def main() -> None:
    settings = load_settings()
    logging.basicConfig(
        level=settings.log_level.upper(), format="%(asctime)s %(levelname)s %(name)s %(message)s"
    )
    uvicorn.run(create_app(settings), host=settings.host, port=settings.port, log_level=settings.log_level)


if __name__ == "__main__":
    main()
