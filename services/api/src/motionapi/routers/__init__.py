"""One router per resource; ``ROUTERS`` is what the app mounts (add yours here)."""

from __future__ import annotations

from fastapi import APIRouter

from motionapi.routers import exports, health, jobs, models, motions, trajectories, videos

ROUTERS: tuple[APIRouter, ...] = (
    health.router,
    motions.router,
    exports.router,
    jobs.router,
    models.router,
    models.units_router,
    models.keyframes_router,
    videos.router,
    trajectories.router,
)

TAGS = [
    {
        "name": "motions",
        "description": "Motion clips: upload BVH or ASF/AMC, list, download, label, batch-import.",
    },
    {"name": "jobs", "description": "Background work: state, progress, result or error; cancel."},
    {
        "name": "models",
        "description": "Deformable motion models: train (a job), list, report, synthesise BVH; units.",
    },
    {
        "name": "videos",
        "description": "Crowd videos: upload (a tracking job), tracks as JSON or MOT, preview; upload paths.",
    },
    {"name": "operations", "description": "Liveness, readiness and Prometheus metrics."},
]
