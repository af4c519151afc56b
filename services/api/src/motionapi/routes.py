"""One router per resource; ``ROUTERS`` is what the app mounts (add yours here)."""

from __future__ import annotations

from fastapi import APIRouter

from motionapi.commands.router import router as commands
from motionapi.health.router import router as health
from motionapi.jobs.router import router as jobs
from motionapi.model_sets.router import router as model_sets
from motionapi.motion_models.router import router as motion_models
from motionapi.motions.router import router as motions
from motionapi.rigs.router import router as rigs
from motionapi.trajectories.router import router as trajectories
from motionapi.videos.router import router as videos

ROUTERS: tuple[APIRouter, ...] = (
    health,
    motions,
    jobs,
    motion_models,
    rigs,
    model_sets,
    commands,
    videos,
    trajectories,
)

TAGS = [
    {
        "name": "motions",
        "description": "Motion clips: upload BVH or ASF/AMC, list, download, label, batch-import.",
    },
    {"name": "jobs", "description": "Background work: state, progress, result or error; cancel."},
    {
        "name": "models",
        "description": "Deformable motion models: train (a job), list, report, synthesise BVH; units; "
        "model sets (one model per action, trained in one job).",
    },
    {
        "name": "commands",
        "description": 'Command scripts ("walk four steps to A", "走四步到达点A") or plans played on a '
        "model set: the motion, its plan and quality reports, or a job for a long one.",
    },
    {
        "name": "rigs",
        "description": "Skeletons to receive motion on (`rig=` on every output): built-in and uploaded.",
    },
    {
        "name": "videos",
        "description": "Crowd videos: upload (a tracking job), tracks as JSON or MOT, preview; upload paths.",
    },
    {"name": "operations", "description": "Liveness, readiness and Prometheus metrics."},
]
