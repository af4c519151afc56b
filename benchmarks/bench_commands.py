"""POST /v1/commands over HTTP: "walk four steps to A" warm, beside the same motion asked as raw
synthesis (POST /v1/models/{walk}/synthesize with steps=4, to=A), and parse + plan alone.

Walk and run models are trained in this process from walk/ and run/bandai2 (``--takes`` per
action, default all), stored as a model set in a fresh embedded database, and the API is run in
a uvicorn subprocess as ``make run`` starts it (SQLite, blobs on disk, one process). The two
requests alternate on one keep-alive connection, ``--repeats`` pairs after a warm-up; both
answer BVH, and the bytes are checked identical. Medians, p90 and the median of per-pair ratios
are printed; parse alone and parse + plan_motion (no HTTP, database or encoding) are timed
alternately in this process.

``--standing`` adds the start-to-walk and the standing idle to the set (as a game's full set
has them): the command then starts and ends standing, checks the four steps' reach and closes
onto the idle, so it is no longer the raw synthesis's motion (that row stays as the peer: the
same four steps mid-stride to mid-stride), and A is put inside the reach, (0.6, 1.8).

    python benchmarks/bench_commands.py [--repeats 60] [--takes N] [--standing]
"""

from __future__ import annotations

import argparse
import secrets
import statistics
import sys
import tempfile
import time
import uuid
from pathlib import Path

import httpx
from bench_api import DATA, embedded_env, free_port, serve

from motionapi.migrate import upgrade_head
from motionapi.tenants import service as tenants
from motionmodel.io.bvh import read_bvh
from motionmodel.model.actions import train_action
from motionmodel.model.deformable import FORMAT_VERSION, DeformableModel
from motionmodel.model.storage import model_to_bytes
from motionmodel.model.training import collect_units, train_units
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, plan_motion
from motionstore.db import make_engine, make_sessionmaker
from motionstore.model_sets.repository import ModelSetRepository
from motionstore.motion_models.repository import MotionModelRepository
from motionstore.motion_models.tables import MotionModelRow

SCRIPT = "walk four steps to A"
POINTS = {"A": (0.8, 2.2)}
STANDING_POINTS = {"A": (0.6, 1.8)}
STANDING_TAKES = {
    "walk_start": "walk/bandai2/dataset-2_walk_normal_*.bvh",
    "stand": "misc/[bgcs]*/dataset-1_*.bvh",
}
"""The takes of the start and the idle (the CLI's ``train --action``, as command_naturalness trains them)."""


def _train(action: str, folder: Path, takes: int | None) -> DeformableModel:
    clips = [read_bvh(f) for f in sorted(folder.glob("*.bvh"))[:takes]]
    return train_units(collect_units(clips, action), action=action, takes=clips)


def _store(url: str, key: str, models: dict[str, DeformableModel]) -> dict[str, str]:
    """The models and a set "gaits" of them in the database at ``url``, for the key's tenant."""
    upgrade_head(url)
    sessions = make_sessionmaker(make_engine(url))
    with sessions() as session:
        tenant = tenants.ensure_bootstrap_key(session=session, plaintext=key)
        repo = MotionModelRepository(session, tenant.id)
        rows = {
            action: repo.add(
                MotionModelRow(
                    name=action,
                    action=action,
                    variance=0.95,
                    n_units=0,
                    m=model.m,
                    n=model.n,
                    format_version=FORMAT_VERSION,
                    report={},
                    data=model_to_bytes(model),
                )
            )
            for action, model in models.items()
        }
        ids = {action: row.id for action, row in rows.items()}
        ModelSetRepository(session, tenant.id).add(set_id=uuid.uuid4(), job_id=None, name="gaits", models=ids)
        session.commit()
        return {action: str(i) for action, i in ids.items()}


def _timed(fn: object) -> float:
    t = time.perf_counter()
    fn()  # type: ignore[operator]
    return time.perf_counter() - t


def _summary(name: str, seconds: list[float]) -> str:
    ms = sorted(1e3 * s for s in seconds)
    p90 = ms[min(len(ms) - 1, round(0.9 * (len(ms) - 1)))]
    return f"  {name:44s} median {statistics.median(ms):8.2f} ms   p90 {p90:8.2f} ms"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=60)
    parser.add_argument("--takes", type=int, default=None, help="clips per action (default all)")
    parser.add_argument("--standing", action="store_true", help="start and end standing (see above)")
    args = parser.parse_args()
    mocap = DATA / "mocap"
    models = {
        "walk": _train("walk", mocap / "walk" / "bandai2", args.takes),
        "run": _train("run", mocap / "run" / "bandai2", args.takes),
    }
    points = POINTS
    if args.standing:
        for action, pattern in STANDING_TAKES.items():
            models[action] = train_action([read_bvh(f) for f in sorted(mocap.glob(pattern))], action)
        points = STANDING_POINTS
    gaits = ModelSet(models)
    key = "mmk_bench_" + secrets.token_hex(8)
    with tempfile.TemporaryDirectory(prefix="bench-commands-") as tmp:
        env = embedded_env(tmp, free_port(), key)
        ids = _store(env["MOTIONMODEL_DATABASE_URL"], key, models)
        port = int(env["MOTIONMODEL_PORT"])
        command = {"scene": points, "characters": [{"script": SCRIPT}], "model_set": "gaits"}
        raw = {"steps": 4, "to": list(points["A"])}
        with (
            serve([sys.executable, "-m", "motionapi"], env, port) as base,
            httpx.Client(base_url=base, headers={"Authorization": f"Bearer {key}"}, timeout=60) as client,
        ):

            def via_command() -> bytes:
                r = client.post("/v1/commands", json=command)
                r.raise_for_status()
                return r.content

            def via_synthesis() -> bytes:
                r = client.post(f"/v1/models/{ids['walk']}/synthesize", json=raw)
                r.raise_for_status()
                return r.content

            for _ in range(5):  # warm: model cache, numba, the foot search's caches
                same = via_command() == via_synthesis()
            rows: dict[str, list[float]] = {"command": [], "synthesis": []}
            for _ in range(args.repeats):
                rows["command"].append(_timed(via_command))
                rows["synthesis"].append(_timed(via_synthesis))

    def parsed() -> None:
        parse(SCRIPT, actions=gaits.playable, points=points)

    def planned() -> None:
        plan_motion(parse(SCRIPT, actions=gaits.playable, points=points), gaits, points=points)

    planned()
    local: dict[str, list[float]] = {"parse": [], "plan": []}
    for _ in range(args.repeats):
        local["parse"].append(_timed(parsed))
        local["plan"].append(_timed(planned))
    ratios = [c / s for c, s in zip(rows["command"], rows["synthesis"], strict=True)]
    print(f"{args.repeats} alternating pairs over HTTP, warm (same BVH bytes: {same}):")
    print(_summary(f"POST /v1/commands {SCRIPT!r}", rows["command"]))
    print(_summary("POST /v1/models/{walk}/synthesize steps=4 to=A", rows["synthesis"]))
    print(f"  ratio command / synthesis (median of pairs)  {statistics.median(ratios):8.3f}")
    print("in process, no HTTP, alternating:")
    print(_summary("parse", local["parse"]))
    print(_summary("parse + plan_motion", local["plan"]))
    share = statistics.median(local["parse"]) / statistics.median(local["plan"])
    print(f"  parse share of parse + plan (median)        {share:8.3f}")


if __name__ == "__main__":
    main()
