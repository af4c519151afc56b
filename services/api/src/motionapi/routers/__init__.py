"""One router per resource; ``ROUTERS`` is what the app mounts (add yours here)."""

from __future__ import annotations

from fastapi import APIRouter

from motionapi.routers import exports, health, jobs, motions

ROUTERS: tuple[APIRouter, ...] = (health.router, motions.router, exports.router, jobs.router)

TAGS = [
    {
        "name": "motions",
        "description": "Motion clips: upload BVH or ASF/AMC, list, download, label, batch-import.",
    },
    {"name": "jobs", "description": "Background work: state, progress, result or error; cancel."},
    {"name": "operations", "description": "Liveness, readiness and Prometheus metrics."},
]
