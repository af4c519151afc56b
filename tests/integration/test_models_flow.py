"""A walk model through the real stack: clips uploaded over HTTP, the Celery worker trains with
progress by stage, the model's report and a BVH synthesised to a point come back."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from motionmodel.core import ops
from motionmodel.io.bvh import read_bvh
from tests.integration.conftest import Stack
from tests.integration.test_flow import poll

pytestmark = pytest.mark.integration


def test_model_training_and_synthesis_flow(stack: Stack, mocap_dir: Path) -> None:
    takes = sorted((mocap_dir / "walk" / "bandai2").glob("dataset-2_walk_normal_00[1-3].bvh"))
    with stack.client() as client:
        for path in takes:
            r = client.post(
                "/v1/motions",
                files={"file": (path.name, path.read_bytes(), "application/octet-stream")},
                data={"labels": ["flow-walk"]},
            )
            # 200: an earlier test stored these bytes; the upload then adds the label to that motion.
            assert r.status_code in (200, 201) and "flow-walk" in r.json()["labels"], r.text
        r = client.post("/v1/models", json={"label": "flow-walk", "action": "walk"})
        assert r.status_code == 202, r.text
        seen = poll(client, r.headers["Location"], until={"succeeded", "failed"})
        assert seen[-1]["state"] == "succeeded", seen[-1]
        stages = {j["stage"] for j in seen if j["stage"]}
        assert stages & {"loading clips", "units", "alignment", "pca", "knobs", "report"}
        model_id = seen[-1]["result"]["model_id"]

        detail = client.get(f"/v1/models/{model_id}").json()
        assert detail["units"] >= 15 and detail["report"]["takes"] == 3

        r = client.post(f"/v1/models/{model_id}/synthesize", json={"to": [1.0, 4.0], "knobs": {"speed": 1.1}})
        assert r.status_code == 200, r.text
        facts = json.loads(r.headers["X-MotionModel-Synthesis"])
        motion = read_bvh(r.content)
        assert motion.n_frames == facts["frames"]
        end = ops.pelvis_transforms(motion)[0][-1]
        assert math.hypot(end[0] - 1.0, end[2] - 4.0) < 0.05
