"""/healthz, /readyz, /metrics."""

from __future__ import annotations

from fastapi import APIRouter, Request, Response
from prometheus_client import CONTENT_TYPE_LATEST, generate_latest

from motionapi.deps import RuntimeDep
from motionapi.health import service
from motionapi.openapi import example, problems

router = APIRouter(tags=["operations"])


@router.get(
    "/healthz",
    operation_id="getLiveness",
    summary="Liveness",
    responses=example(200, "the process is up", {"status": "ok"}),
)
def healthz() -> dict[str, str]:
    """Always 200 while the process serves requests (no dependency is checked)."""
    return {"status": "ok"}


@router.get(
    "/readyz",
    operation_id="getReadiness",
    summary="Readiness",
    responses={
        **example(
            200, "database and broker reachable", {"status": "ready", "database": "ok", "broker": "ok"}
        ),
        **problems(503),
    },
)
def readyz(runtime: RuntimeDep) -> dict[str, str]:
    """200 when the database and the broker answer, else 503 naming which one does not."""
    return service.check_ready(engine=runtime.engine, queue=runtime.queue)


@router.get(
    "/metrics",
    operation_id="getMetrics",
    response_class=Response,
    summary="Prometheus metrics",
    responses=example(
        200, "metrics in the Prometheus text format", 'motionmodel_jobs{state="running"} 1.0\n', "text/plain"
    ),
)
def metrics(request: Request) -> Response:
    """Requests and latencies per route, and jobs by state."""
    return Response(generate_latest(request.app.state.metrics.registry), media_type=CONTENT_TYPE_LATEST)
