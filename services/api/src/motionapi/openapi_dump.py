"""The OpenAPI document without a server: ``python -m motionapi.openapi_dump [FILE]`` writes what
``/openapi.json`` serves (to stdout without FILE), for the client generator (``make client``)."""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path
from typing import Any


def document() -> dict[str, Any]:
    """The app's conformed document, from an app on a throwaway SQLite file that is never opened
    (the routes, not the settings, make the document)."""
    from motionapi.app import create_app
    from motionapi.settings import ApiSettings

    with tempfile.TemporaryDirectory() as tmp:
        settings = ApiSettings(
            database_url=f"sqlite:///{tmp}/unused.sqlite3",
            blob_store=f"file://{tmp}/blobs",
            broker_url="memory://",
            auto_migrate=False,
            bootstrap_api_key=None,
        )
        app = create_app(settings)
        try:
            return app.openapi()
        finally:
            app.state.runtime.close()


def dumps(spec: dict[str, Any]) -> str:
    """The document as committed: indented, in the routes' order, with a final newline."""
    return json.dumps(spec, indent=2, ensure_ascii=False) + "\n"


def main(argv: list[str]) -> int:
    text = dumps(document())
    if argv:
        Path(argv[0]).write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
