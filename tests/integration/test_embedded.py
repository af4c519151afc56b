"""The embedded mode (what ``make run`` starts): SQLite, blobs on disk, Celery over SQLAlchemy."""

from __future__ import annotations

from pathlib import Path

import motionmodel
from tests.integration.conftest import Stack
from tests.integration.test_flow import poll, zip_of


def test_upload_and_batch_import_in_embedded_mode(embedded_stack: Stack, mocap_dir: Path) -> None:
    clips = sorted((mocap_dir / "walk" / "bandai2").glob("*.bvh"))[:5]
    with embedded_stack.client() as client:
        created = client.post("/v1/motions", files={"file": (clips[0].name, clips[0].read_bytes())})
        assert created.status_code == 201, created.text
        assert created.json()["frames"] == motionmodel.read_bvh(clips[0]).n_frames
        response = client.post(
            "/v1/motions:batch", files={"archive": ("w.zip", zip_of(clips), "application/zip")}
        )
        assert response.status_code == 202, response.text
        final = poll(client, response.headers["location"], until={"succeeded", "failed"}, timeout=120)[-1]
        assert final["state"] == "succeeded" and final["result"]["imported"] == 5, final
        assert client.get("/v1/motions").json()["total"] == 6
        assert client.get("/readyz").json()["broker"] == "ok"
