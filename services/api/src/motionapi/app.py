"""The FastAPI application: ``create_app(settings)`` wires routers, errors, limits, metrics, docs."""

from __future__ import annotations

import logging
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager

from anyio import to_thread
from fastapi import Depends, FastAPI

from motionapi import docs, openapi, problems, viewer
from motionapi.balance import BalanceMiddleware, LoadBoard
from motionapi.deps import reject_empty_form_values, reject_unknown_query
from motionapi.limits import BodyLimitMiddleware
from motionapi.metrics import Metrics, MetricsMiddleware
from motionapi.routes import ROUTERS, TAGS
from motionapi.runtime import Runtime
from motionapi.settings import ApiSettings
from motionapi.tenants import service as tenants
from motionmodel.core import kernels
from motionstore.base import TaskQueue
from motionstore.jobs.repository import count_jobs_by_state

log = logging.getLogger(__name__)

DESCRIPTION = """\
Motion-capture clips in, statistical motion models and new motion out.

Authenticate every `/v1` call with `Authorization: Bearer <API key>`. Errors are
`application/problem+json` (RFC 9457); for bad files `errors` names the file, line and reason.
Long work runs as a job: the response is `202` with `Location: /v1/jobs/{id}`; poll it.
"""

# Multipart framing around a file is a few hundred bytes; this margin keeps a file of exactly
# the limit acceptable.
MULTIPART_MARGIN = 64 * 1024
SMALL_BODY = 1 << 20

# Body limits of the paths that take uploads (exact paths; any other body gets SMALL_BODY).
# A new upload route adds its entry here, with its own setting.
BODY_LIMITS: dict[str, Callable[[ApiSettings], int]] = {
    "/v1/motions": lambda settings: settings.max_upload_bytes,
    "/v1/motions:batch": lambda settings: settings.max_batch_bytes,
    "/v1/rigs": lambda settings: settings.max_upload_bytes,
    "/v1/videos": lambda settings: settings.max_video_bytes,
    "/v1/trajectories": lambda settings: settings.max_trajectory_bytes,
}


def _limits(settings: ApiSettings) -> Callable[[str], int]:
    limits = {path: limit(settings) + MULTIPART_MARGIN for path, limit in BODY_LIMITS.items()}

    def limit_for(path: str) -> int:
        return limits.get(path, SMALL_BODY)

    return limit_for


def create_app(settings: ApiSettings, *, queue: TaskQueue | None = None) -> FastAPI:
    """The app for ``settings``; ``queue`` replaces the Celery producer (tests)."""
    runtime = Runtime.from_settings(settings, queue=queue)
    # Several processes of `python -m motionapi`: each says its load on the board they share.
    balancing = settings.load_board is not None and settings.api_balance_margin > 0
    board = LoadBoard(settings.load_board) if settings.load_board is not None and balancing else None

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        kernels.warm_up()  # compile before the first request, not during it
        from motionmodel.analysis import contact_kernels  # numba: imported here, not with the app
        from motionmodel.io import decimal_text

        contact_kernels.warm_up()  # the quality report's, which every synthesis runs
        decimal_text.warm_up()  # the BVH writer's
        # Sync routes and their database work run on this many threads. Most of a request's
        # work holds the GIL, so threads beyond a few only queue for it, and each switch costs.
        to_thread.current_default_thread_limiter().total_tokens = settings.api_threads
        yield
        if board is not None:
            board.close()  # this process's slot freed (a killed process's is freed by the next to look)
        runtime.close()

    if settings.auto_migrate:
        from motionapi.migrate import upgrade_head

        upgrade_head(settings.database_url)
    if settings.bootstrap_api_key is not None:
        with runtime.sessions() as session:
            tenants.ensure_bootstrap_key(
                session=session, plaintext=settings.bootstrap_api_key.get_secret_value()
            )

    app = FastAPI(
        title="motionmodel",
        version="0.1.0",
        description=DESCRIPTION,
        openapi_tags=TAGS,
        docs_url=None,
        redoc_url=None,
        lifespan=lifespan,
        dependencies=[Depends(reject_unknown_query), Depends(reject_empty_form_values)],
    )
    app.state.runtime = runtime

    def count_jobs() -> dict[str, int]:
        with runtime.sessions() as session:
            return count_jobs_by_state(session)

    app.state.metrics = Metrics(count_jobs)
    problems.install(app)
    for router in ROUTERS:
        app.include_router(router)
    openapi.install(app)
    docs.install(app)
    viewer.install(app)
    app.add_middleware(BodyLimitMiddleware, limit_for=_limits(settings))
    app.add_middleware(MetricsMiddleware, metrics=app.state.metrics)
    if board is not None:
        app.add_middleware(BalanceMiddleware, board=board, margin=settings.api_balance_margin)
    return app
