"""SHA-256 of the API's synthesis answers over a fixed set of requests: a speed-up must not change a byte.

Seeds the app in process as ``cpu_api.py`` does (the walk takes, a walk model trained on them),
then asks ``POST /v1/models/{id}/synthesize`` for every request below in BVH, GLB and JSON and
prints one digest per request and one over all of them. Run it on two checkouts' code (the
other's sources first on PYTHONPATH, as ``cpu_api_ab.py`` does) and compare the last line:

    PYTHONPATH=/work/main/services/api/src:/work/main/libs/motionstore/src:... \\
        python benchmarks/synthesis_digest.py
"""

from __future__ import annotations

import argparse
import asyncio
import hashlib
import os
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cpu_api import seeded


def requests_for(speeds: list[float]) -> list[dict[str, Any]]:
    """The bodies: the benchmark's nine speeds at 1 and 4 cycles, steps, targets, headings,
    durations, prior draws, raw parameters and a start pose."""
    bodies: list[dict[str, Any]] = [{"cycles": c, "knobs": {"speed": s}} for s in speeds for c in (1, 4)]
    bodies += [
        {},
        {"steps": 3},
        {"steps": 5, "lead": "left"},
        {"to": [1.0, 4.0]},
        {"to": [-2.0, 3.0], "heading": 30.0},
        {"cycles": 3, "duration": 4.0},
        {"seed": 7},
        {"seed": 11, "cycles": 2},
        {"alpha": [0.5, -0.3], "cycles": 2},
        {"cycles": 2, "start": [1.0, -1.0], "start_heading": 90.0},
    ]
    return bodies


async def digests(backend: str) -> list[tuple[str, str]]:
    out = []
    async with seeded(backend) as s:
        for body in requests_for(s.speeds):
            for fmt in ("bvh", "glb", "json"):
                r = await s.client.post(f"/v1/models/{s.model_id}/synthesize?format={fmt}", json=body)
                # The header and the JSON name the model's id in a link; that is not the motion.
                text = r.content.replace(s.model_id.encode(), b"MODEL")
                header = r.headers.get("x-motionmodel-synthesis", "")
                digest = hashlib.sha256(str(r.status_code).encode() + text + header.encode()).hexdigest()
                out.append((f"{r.status_code} {fmt:<4} {body}", digest))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--backend", default="embedded", choices=("embedded", "postgres"))
    args = parser.parse_args()
    os.environ.setdefault("MOTIONMODEL_LOG_LEVEL", "warning")
    results = asyncio.run(digests(args.backend))
    total = hashlib.sha256()
    for name, digest in results:
        print(f"{digest[:16]}  {name}")
        total.update(digest.encode())
    print(f"all {len(results)} answers: {total.hexdigest()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
