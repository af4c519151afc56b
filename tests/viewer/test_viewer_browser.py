"""/viewer in headless Chromium against the real API over HTTP: it plays, the skinned bodies move, it draws.

The page writes a JSON summary into ``#viewer-state`` (read from ``--dump-dom``); screenshots
are checked for the characters' colours. Chromium renders WebGL in software (SwiftShader).
"""

from __future__ import annotations

import json
import socket
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any
from urllib.parse import quote

import cv2
import httpx
import numpy as np
import pytest
import uvicorn
from fastapi import Body, Response

from motionapi.app import create_app
from motionapi.settings import ApiSettings
from motionapi.tenants import service as tenants
from motionapi.viewer import HEADERS
from motionmodel.core.motion import Scene
from motionmodel.core.ops import slice_frames
from motionmodel.io.bvh import read_bvh
from motionmodel.io.gltf import glb_bytes
from motionstore.base import Base, JobMessage, TaskSpec
from tests.viewer.browser import chromium_page

pytestmark = pytest.mark.integration  # a real server over HTTP and a real browser

WALKS = ("walk/bandai2/dataset-2_walk_normal_001.bvh", "walk/bandai2/dataset-2_walk_active_001.bvh")
BACKGROUND_BGR = np.array([0x27, 0x21, 0x1D])  # scene.background 0x1d2127


class NoQueue:
    """The viewer starts no jobs."""

    def send(self, spec: TaskSpec, message: JobMessage) -> None:
        raise AssertionError(f"unexpected job {spec.name}")

    def ping(self) -> None:
        pass


@dataclass
class Server:
    base_url: str
    key: str
    motion_ids: list[str]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def server(mocap_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    tmp = tmp_path_factory.mktemp("viewer-api")
    settings = ApiSettings(
        database_url=f"sqlite:///{tmp / 'api.sqlite3'}",
        blob_store=f"file://{tmp / 'blobs'}",
        broker_url="memory://",
        data_dir=mocap_dir.parent,  # the built-in rigs' skeletons
    )
    app = create_app(settings, queue=NoQueue())
    Base.metadata.create_all(app.state.runtime.engine)
    with app.state.runtime.sessions() as session:
        key = tenants.create_key(session=session, tenant_name="acme")

    # A two-character scene as io/gltf.py writes it (the second walker 1.5 m to the side),
    # served by this test's app only: no endpoint of the API returns a scene yet.
    first, second = (slice_frames(read_bvh(mocap_dir / w), 0, 150) for w in WALKS)
    second = second.with_arrays(root_pos=second.root_pos + np.array([1.5, 0.0, 0.0]))
    scene_glb = glb_bytes(Scene.of([first, second], ["anna", "ben"]))
    app.add_api_route("/test/scene.glb", lambda: Response(scene_glb, media_type="model/gltf-binary"))

    # As a synthesis is asked for: POSTed JSON (here: how many characters) in, GLB out.
    def synthesize(body: Annotated[dict[str, int], Body()]) -> Response:
        motions = [first, second][: body["characters"]]
        return Response(
            glb_bytes(Scene.of(motions, ["anna", "ben"][: len(motions)])), media_type="model/gltf-binary"
        )

    app.add_api_route("/test/synthesize", synthesize, methods=["POST"])

    port = free_port()
    uv = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning", lifespan="on"))
    thread = threading.Thread(target=uv.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 60
    while not uv.started:
        if time.monotonic() > deadline or not thread.is_alive():
            pytest.fail("the API did not start")
        time.sleep(0.05)
    base = f"http://127.0.0.1:{port}"
    ids = []
    with httpx.Client(base_url=base, headers={"Authorization": f"Bearer {key}"}, timeout=60) as client:
        for walk in WALKS:
            with open(mocap_dir / walk, "rb") as f:
                response = client.post("/v1/motions", files={"file": (Path(walk).name, f)})
            assert response.status_code == 201, response.text
            ids.append(response.json()["id"])
    try:
        yield Server(base, key, ids)
    finally:
        uv.should_exit = True
        thread.join(timeout=30)


STATE = "document.getElementById('viewer-state')?.textContent ?? null"
SETTLED = ("error", "needs-key")


PLAYED_SAMPLES = 10
"""Bounds samples (one each 0.1 s of the page's clock) a playing page has written before it is read."""


def viewer_state(url: str, *, frames: int = 8, screenshot: Path | None = None) -> dict[str, Any]:
    """The page's ``#viewer-state`` once it rendered ``frames`` frames (or failed); optionally a PNG."""

    def done(text: str | None) -> bool:
        if not text:
            return False
        state = json.loads(text)
        # Rendered enough, and played a second (the page samples bounds every 0.1 s): a take
        # that opens standing moves its bounds less than 5 cm in the first eight frames, so on a
        # fast machine "eight frames" alone read a playing walker as still.
        played = len(state.get("samples", ())) > PLAYED_SAMPLES
        return state["status"] in SETTLED or (state.get("frames_rendered", 0) >= frames and played)

    with chromium_page() as page:
        page.goto(url)
        text = page.wait_for(STATE, done)
        assert text, "the viewer page never wrote its state"
        if screenshot is not None:
            screenshot.write_bytes(page.screenshot())
    state: dict[str, Any] = json.loads(text)
    return state


def read_png(path: Path) -> np.ndarray:
    image = cv2.imread(str(path))
    assert image is not None, f"no screenshot at {path}"
    return image


def viewer_url(server: Server, *sources: str, key: bool = True, bodies: tuple[str, ...] = ()) -> str:
    query = "&".join([*(f"src={s}" for s in sources), *(f"body={quote(b)}" for b in bodies)])
    return f"{server.base_url}/viewer?{query}" + (f"#key={server.key}" if key else "")


def assert_plays_and_moves(state: dict[str, Any], characters: int) -> None:
    assert state["status"] == "playing", state.get("error")
    assert state["characters"] == characters
    assert state["frames_rendered"] >= 2
    samples = state["samples"]
    assert len(samples) >= 2
    assert samples[-1]["time"] > samples[0]["time"] + 0.1  # the animation time advanced
    first, last = np.array(samples[0]["boxes"]), np.array(samples[-1]["boxes"])
    assert first.shape == last.shape == (characters, 6)
    for k in range(characters):
        # Each body's skinned bounds (with the bones' pose applied) moved: a walker covers > 5 cm.
        assert np.abs(last[k] - first[k]).max() > 0.05, (k, first[k], last[k])
        assert 1.2 < first[k][4] - first[k][1] < 2.2  # an upright figure's height, metres
    assert len(state["paths"]) == characters and all(len(p) > 10 for p in state["paths"])
    assert "key=" not in state["location"]  # the key left the address bar


def coloured(image: np.ndarray, channel: int) -> int:
    """Pixels where ``channel`` (BGR index) dominates the other two by 50 levels: a lit body."""
    c = image.astype(int)
    others = [i for i in range(3) if i != channel]
    return int(
        np.count_nonzero(
            (c[..., channel] > c[..., others[0]] + 50) & (c[..., channel] > c[..., others[1]] + 50)
        )
    )


def assert_not_empty(image: np.ndarray) -> None:
    stage = image[: int(image.shape[0] * 0.9)]  # above the controls bar
    differs = np.abs(stage.astype(int) - BACKGROUND_BGR).max(axis=2) > 24
    assert differs.mean() > 0.01, f"only {differs.mean():.4f} of the pixels differ from the background"


def test_a_stored_motion_plays(server: Server, tmp_path: Path) -> None:
    url = viewer_url(server, f"/v1/motions/{server.motion_ids[0]}/glb")
    state = viewer_state(url, screenshot=tmp_path / "motion.png")
    assert_plays_and_moves(state, characters=1)
    assert state["fps"] == pytest.approx(30.0, rel=1e-5) and 9.0 < state["duration"] < 9.1
    # The path follows the walk: Bandai's walker goes about 8 m along +z.
    path = np.array(state["paths"][0])
    assert path[-1, 1] - path[0, 1] > 5.0
    image = read_png(tmp_path / "motion.png")
    assert_not_empty(image)
    assert coloured(image, channel=2) > 200  # the orange body (red dominates)


def test_several_motions_and_a_multi_character_glb(server: Server, tmp_path: Path) -> None:
    two_files = viewer_url(server, *(f"/v1/motions/{i}/glb" for i in server.motion_ids))
    assert_plays_and_moves(viewer_state(two_files), characters=2)

    url = viewer_url(server, "/test/scene.glb")
    state = viewer_state(url, screenshot=tmp_path / "scene.png")
    assert_plays_and_moves(state, characters=2)
    assert state["names"] == ["anna", "ben"]
    starts = np.array([p[0] for p in state["paths"]])
    assert starts[1, 0] - starts[0, 0] == pytest.approx(1.5, abs=0.3)  # ben walks 1.5 m to the side
    image = read_png(tmp_path / "scene.png")
    assert_not_empty(image)
    assert coloured(image, channel=2) > 200 and coloured(image, channel=0) > 200  # orange anna, blue ben


def test_the_link_in_a_motions_json_plays_it_also_on_a_rig(server: Server) -> None:
    motion_id = server.motion_ids[0]
    with httpx.Client(base_url=server.base_url, headers={"Authorization": f"Bearer {server.key}"}) as client:
        link = client.get(f"/v1/motions/{motion_id}").json()["links"]["viewer"]
    state = viewer_state(f"{server.base_url}{link}#key={server.key}")
    assert_plays_and_moves(state, characters=1)
    on_cmu = viewer_url(server, quote(f"/v1/motions/{motion_id}/glb?rig=builtin:cmu", safe="/:"))
    state = viewer_state(on_cmu, frames=24)
    assert_plays_and_moves(state, characters=1)
    assert state["sources"] == [f"/v1/motions/{motion_id}/glb?rig=builtin:cmu"]


def test_a_synthesis_is_posted_its_body(server: Server) -> None:
    state = viewer_state(viewer_url(server, "/test/synthesize", bodies=('{"characters": 1}',)))
    assert_plays_and_moves(state, characters=1)
    state = viewer_state(viewer_url(server, "/test/synthesize", bodies=("{not json",)))
    assert state["status"] == "error" and "not JSON" in state["error"]


def test_without_a_key_the_page_asks_for_one(server: Server) -> None:
    state = viewer_state(viewer_url(server, f"/v1/motions/{server.motion_ids[0]}/glb", key=False))
    assert state["status"] == "needs-key"


def test_the_key_is_never_sent_to_another_origin(server: Server) -> None:
    state = viewer_state(viewer_url(server, "http://example.invalid/steal.glb"))
    assert state["status"] == "error" and "not on this server" in state["error"]


def test_a_missing_motion_is_reported_with_its_status(server: Server) -> None:
    state = viewer_state(viewer_url(server, "/v1/motions/00000000-0000-0000-0000-000000000000/glb"))
    assert state["status"] == "error" and "404" in state["error"]


def test_the_page_is_locked_to_this_origin(server: Server) -> None:
    response = httpx.get(f"{server.base_url}/viewer")
    assert response.status_code == 200
    assert response.headers["content-security-policy"] == HEADERS["Content-Security-Policy"]
    assert "default-src 'none'" in HEADERS["Content-Security-Policy"]
    assert httpx.get(f"{server.base_url}/viewer/assets/vendor/three.module.js").status_code == 200


def test_without_the_three_js_copy_the_page_says_to_run_make_setup(
    server: Server, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("motionapi.viewer.VENDOR", tmp_path / "nothing-here")
    response = httpx.get(f"{server.base_url}/viewer")
    assert response.status_code == 503
    assert response.headers["content-type"] == "application/problem+json"
    assert "make setup" in response.json()["detail"]
