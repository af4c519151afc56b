"""``/viewer``: a three.js page that plays this service's GLB files, with its assets served here.

The page (``viewer_static/``) and three.js (copied from npm into ``viewer_static/vendor`` by
``npm ci``, i.e. ``make setup``) come from this process: no CDN, nothing fetched at run time. The
page itself holds no data and needs no key; it fetches each ``src`` GLB with the key the user
gives it (see ``viewer.js``). A strict Content-Security-Policy keeps it to this origin.
"""

from __future__ import annotations

import base64
import hashlib
import re
from pathlib import Path
from urllib.parse import quote

from fastapi import APIRouter, FastAPI
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles

from motionstore.errors import Unavailable

STATIC = Path(__file__).with_name("viewer_static")
VENDOR = STATIC / "vendor"
PREFIX = "/viewer/assets"

router = APIRouter(include_in_schema=False)


def _csp(page: str) -> str:
    """This origin only; the one inline script, the import map, allowed by its hash."""
    (importmap,) = re.findall(r'<script type="importmap">(.*?)</script>', page, flags=re.S)
    digest = base64.b64encode(hashlib.sha256(importmap.encode()).digest()).decode()
    return (
        "default-src 'none'; "
        f"script-src 'self' 'sha256-{digest}'; "
        "connect-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
        "base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
    )


PAGE = (STATIC / "index.html").read_text(encoding="utf-8")
HEADERS = {
    "Content-Security-Policy": _csp(PAGE),
    "Referrer-Policy": "no-referrer",
    "X-Content-Type-Options": "nosniff",
    "Cache-Control": "no-cache",
}


@router.get("/viewer")
def viewer_page() -> HTMLResponse:
    """The viewer page; 503 when the three.js copy is missing (``make setup`` was not run)."""
    if not (VENDOR / "three.module.js").is_file():
        raise Unavailable(
            f"the viewer's three.js files are missing from {VENDOR}: run `make setup` "
            "(npm ci copies them from node_modules)"
        )
    return HTMLResponse(PAGE, headers=HEADERS)


def viewer_url(src: str, body: str | None = None) -> str:
    """The /viewer page showing ``src`` (a GLB output of this API: fetched with GET, or POSTed
    ``body``, a JSON text, as a synthesis is); what the JSON resources link to."""
    query = f"src={quote(src, safe='/:')}"
    if body is not None:
        query += f"&body={quote(body, safe='')}"
    return f"/viewer?{query}"


def install(app: FastAPI) -> None:
    """Serve ``/viewer`` and its assets under ``/viewer/assets``."""
    app.mount(PREFIX, StaticFiles(directory=STATIC, check_dir=False), name="viewer-assets")
    app.include_router(router)
