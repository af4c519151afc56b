"""Every JSON motion and model resource links to the /viewer page showing it, and the link's
``src`` (with its ``body`` for a synthesis) answers the GLB the page plays."""

from __future__ import annotations

from pathlib import Path
from urllib.parse import parse_qs, urlsplit

import motionmodel as mm
from motionmodel.io.glb_read import read_glb_motion
from tests.api.conftest import Api
from tests.api.test_models_api import trained  # noqa: F401  (the fixture)
from tests.api.test_motions_flow import upload


def viewer_query(link: str) -> dict[str, list[str]]:
    parts = urlsplit(link)
    assert parts.path == "/viewer" and not parts.netloc
    return parse_qs(parts.query)


def test_a_motion_links_to_the_viewer_and_its_downloads(api: Api, bandai2_clips: list[Path]) -> None:
    body = upload(api, bandai2_clips[0])
    links = api.client.get(f"/v1/motions/{body['id']}", headers=api.auth()).json()["links"]
    assert links == body["links"]
    assert links["self"] == f"/v1/motions/{body['id']}"
    (src,) = viewer_query(links["viewer"])["src"]
    glb = api.client.get(src, headers=api.auth())
    assert glb.status_code == 200 and glb.headers["content-type"] == "model/gltf-binary"
    assert read_glb_motion(glb.content).n_frames == mm.read_bvh(bandai2_clips[0]).n_frames
    assert api.client.get(links["bvh"], headers=api.auth()).content == bandai2_clips[0].read_bytes()
    page = api.client.get(links["viewer"])
    assert page.status_code == 200 and "viewer.js" in page.text
    listed = api.client.get("/v1/motions", headers=api.auth()).json()["items"][0]["links"]
    assert listed == links


def test_a_model_and_a_synthesis_link_to_the_viewer(trained: tuple[Api, str, list[str]]) -> None:  # noqa: F811
    api, model_id, _ = trained
    model = api.client.get(f"/v1/models/{model_id}", headers=api.auth()).json()
    assert model["links"]["self"] == f"/v1/models/{model_id}"
    assert api.client.get("/v1/models", headers=api.auth()).json()["items"][0]["links"] == model["links"]
    query = viewer_query(model["links"]["viewer"])
    (src,), (body,) = query["src"], query["body"]
    assert src == model["links"]["synthesize"] and body == "{}"
    r = api.client.post(
        src,
        headers={**api.auth(), "Accept": "model/gltf-binary", "Content-Type": "application/json"},
        content=body,
    )
    assert r.status_code == 200 and r.content[:4] == b"glTF"
    # The JSON of one synthesis links to the page replaying exactly it, on its rig.
    request = {"knobs": {"speed": 1.2}, "cycles": 2}
    facts = api.client.post(
        f"/v1/models/{model_id}/synthesize",
        headers=api.auth(),
        params={"format": "json", "rig": "builtin:cmu"},
        json=request,
    ).json()
    query = viewer_query(facts["links"]["viewer"])
    (src,), (body,) = query["src"], query["body"]
    assert src == f"/v1/models/{model_id}/synthesize?rig=builtin:cmu"
    r = api.client.post(
        src,
        headers={**api.auth(), "Accept": "model/gltf-binary", "Content-Type": "application/json"},
        content=body,
    )
    assert r.status_code == 200
    replayed = read_glb_motion(r.content)
    assert replayed.n_joints == 31 and replayed.n_frames == facts["frames"]
