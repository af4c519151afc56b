"""``make run`` then curl, as the README says: the embedded mode (SQLite, blobs on disk, Celery
over the SQLAlchemy transport) with the default key, driven by the real curl binary.

The database, broker and blob paths point into a temporary folder (the same variables the
defaults come from), so the test leaves nothing in the checkout.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import motionmodel
from tests.conftest import REPO_ROOT
from tests.integration.conftest import free_port, stop_group, wait_for
from tests.integration.test_flow import zip_of

KEY = "local-dev-key"  # the Makefile's default when MOTIONMODEL_BOOTSTRAP_API_KEY is unset


def curl(*args: str) -> tuple[int, str]:
    """Run curl; return the HTTP status and the body."""
    result = subprocess.run(
        ["curl", "-sS", "-H", f"Authorization: Bearer {KEY}", "-w", "\n%{http_code}", *args],
        capture_output=True,
        text=True,
        check=True,
        timeout=120,
    )
    body, _, status = result.stdout.rpartition("\n")
    return int(status), body


def curl_json(*args: str) -> tuple[int, Any]:
    status, body = curl(*args)
    return status, json.loads(body)


@pytest.fixture
def make_run(tmp_path: Path) -> Any:
    if shutil.which("curl") is None or shutil.which("make") is None:
        pytest.skip("curl and make are needed")
    port = free_port()
    env = {
        k: v for k, v in os.environ.items() if not k.startswith("MOTIONMODEL_") or k == "MOTIONMODEL_DATA_DIR"
    }
    env.update(
        MOTIONMODEL_PORT=str(port),
        MOTIONMODEL_DATABASE_URL=f"sqlite:///{tmp_path}/motionmodel.sqlite3",
        MOTIONMODEL_BROKER_URL=f"sqla+sqlite:///{tmp_path}/broker.sqlite3",
        MOTIONMODEL_BLOB_STORE=f"file://{tmp_path}/blobs",
    )
    log = tmp_path / "make-run.log"
    # -o setup: the suite already runs inside the synced environment; do not re-sync it.
    proc = subprocess.Popen(
        ["make", "-o", "setup", "run"],
        cwd=REPO_ROOT,
        env=env,
        stdout=log.open("wb"),
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    base = f"http://127.0.0.1:{port}"

    def up() -> bool:
        if proc.poll() is not None:
            raise AssertionError(f"make run exited: {log.read_text()[-3000:]}")
        try:
            return curl("-o", "/dev/null", f"{base}/readyz")[0] == 200
        except subprocess.CalledProcessError:
            return False

    try:
        wait_for(up, timeout=90, what="make run (API and worker)", interval=0.5)
        yield base
    finally:
        # Ctrl-C, as a person stops it; then sweep the group so nothing outlives the test.
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=30)
        finally:
            stop_group(proc)


def test_make_run_then_curl(make_run: str, mocap_dir: Path, tmp_path: Path) -> None:
    base = make_run
    clips = sorted((mocap_dir / "walk" / "bandai2").glob("*.bvh"))
    ids = []
    for path in clips[:5]:
        status, body = curl_json("-F", f"file=@{path}", f"{base}/v1/motions")
        assert status == 201, body
        assert body["frames"] == motionmodel.read_bvh(path).n_frames
        ids.append(body["id"])
    status, listing = curl_json(f"{base}/v1/motions")
    assert status == 200 and [m["id"] for m in listing["items"]] == ids

    downloaded = tmp_path / "down.bvh"
    assert curl("-o", str(downloaded), f"{base}/v1/motions/{ids[0]}/bvh")[0] == 200
    assert (
        motionmodel.read_bvh(downloaded).skeleton.channels == motionmodel.read_bvh(clips[0]).skeleton.channels
    )

    archive = tmp_path / "twenty.zip"
    archive.write_bytes(zip_of(clips[:20]))
    status, job = curl_json("-F", f"archive=@{archive};type=application/zip", f"{base}/v1/motions:batch")
    assert status == 202 and job["state"] == "queued", job
    states = []
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        job = curl_json(f"{base}/v1/jobs/{job['id']}")[1]
        states.append((job["state"], job["progress"]))
        if job["state"] in {"succeeded", "failed"}:
            break
        time.sleep(0.02)
    # The five uploaded one by one are reported as already stored, not imported twice.
    assert job["state"] == "succeeded" and job["result"]["imported"] == 15, job
    assert job["result"]["duplicates"] == 5
    assert any(s == "running" and 0 < p < 1 for s, p in states), states
    assert curl_json(f"{base}/v1/motions?job_id={job['id']}&limit=100")[1]["total"] == 15


def readme_flow() -> str:
    """The shell block of the README's "Using the service" section, exactly as written there."""
    text = (REPO_ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## Using the service") :]
    match = re.search(r"```sh\n(.*?)```", section, flags=re.S)
    assert match, "README.md: no ```sh block under 'Using the service'"
    return match.group(1)


def test_the_readme_curl_flow_runs_as_written(make_run: str, data_root: Path, tmp_path: Path) -> None:
    # Minutes of work (a 32-clip import, training, tracking 795 frames): CI runs it, people may.
    if os.environ.get("CI", "").lower() != "true":
        pytest.skip("the README flow trains a model and tracks a video (minutes); CI=true runs it")
    for tool in ("jq", "zip", "bash"):
        if shutil.which(tool) is None:
            pytest.fail(f"the README flow needs {tool} (.ci/prepare-machine installs it)")
    env = {
        **os.environ,
        "MOTIONMODEL_PORT": make_run.rsplit(":", 1)[1],
        "MOTIONMODEL_DATA_DIR": str(data_root),
    }
    result = subprocess.run(
        ["bash", "-c", "set -euo pipefail\n" + readme_flow()],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=1500,
        check=False,
    )
    assert result.returncode == 0, f"stdout:\n{result.stdout[-4000:]}\nstderr:\n{result.stderr[-4000:]}"

    walk = motionmodel.read_bvh(tmp_path / "walk.bvh")
    assert walk.fps == pytest.approx(60.0, rel=1e-5)
    assert all(walk.skeleton.rotation_order(j) in (None, "ZXY") for j in range(walk.n_joints))
    assert motionmodel.read_bvh(tmp_path / "fast.bvh").n_frames > 30
    assert motionmodel.read_bvh(tmp_path / "walk_on_rig.bvh").n_joints == 31  # the CMU rig's
    assert (tmp_path / "walk_mixamo.fbx").read_bytes()[:18] == b"Kaydara FBX Binary"
    for name, magic in [
        ("walk.glb", b"glTF"),
        ("to_point.glb", b"glTF"),
        ("walk.png", b"\x89PNG"),
        ("tracks.png", b"\x89PNG"),
        ("walk.gif", b"GIF8"),
    ]:
        assert (tmp_path / name).read_bytes()[:4] == magic, name
    assert "/viewer?src=/v1/motions/" in result.stdout

    # The tracks came back on the ground in metres: PETS's walkers stay within about 30 m.
    status, videos = curl_json(f"{make_run}/v1/videos")
    assert status == 200 and videos["total"] == 1
    status, tracks = curl_json(f"{make_run}/v1/videos/{videos['items'][0]['id']}/tracks")
    assert status == 200 and tracks["meta"]["ground"] == "metres"
    assert len(tracks["tracks"]) >= 10
    ground = np.concatenate([np.array(t["ground"]) for t in tracks["tracks"]])
    assert np.isfinite(ground).all() and np.abs(ground).max() < 30.0
