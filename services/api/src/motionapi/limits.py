"""Request body limits per path, enforced while the body streams in (before it is parsed)."""

from __future__ import annotations

from collections.abc import Callable

from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from motionapi.problems import problem


class BodyLimitMiddleware:
    """Reject bodies over ``limit_for(path)`` bytes with 413: at once when Content-Length says so,
    else as soon as the streamed bytes pass the limit (so a chunked upload cannot fill the disk)."""

    def __init__(self, app: ASGIApp, limit_for: Callable[[str], int]) -> None:
        self.app = app
        self.limit_for = limit_for

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        limit = self.limit_for(scope["path"])
        detail = f"request body exceeds the limit of {limit} bytes for {scope['path']}"
        length = dict(scope["headers"]).get(b"content-length")
        if length is not None and length.isdigit() and int(length) > limit:
            response = problem(413, "limit-exceeded", "Content too large", detail, limit_bytes=limit)
            await response(scope, receive, send)
            return
        seen = 0

        async def limited_receive() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > limit:
                    # FastAPI re-raises HTTPException from body parsing; problems.py renders it.
                    raise HTTPException(413, detail=detail)
            return message

        await self.app(scope, limited_receive, send)
