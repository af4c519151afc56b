"""GLB and preview downloads of stored motions, and Accept / ?format= negotiation."""

from __future__ import annotations

import io
import zipfile
from pathlib import Path

import cv2
import numpy as np
import pytest

import motionmodel
from motionapi.formats import negotiate
from motionapi.problems import domain_error_response
from motionmodel.io.glb_read import animation_times, read_glb, skin_world_positions
from motionstore.errors import NotAcceptable
from tests.api import test_models_api
from tests.api.conftest import Api
from tests.api.test_motions_flow import upload
from tests.motionmodel.io.gltf_validator import validate


def test_glb_download_is_valid_and_moves_like_the_clip(
    api: Api, bandai2_clips: list[Path], tmp_path: Path
) -> None:
    body = upload(api, bandai2_clips[0])
    response = api.client.get(f"/v1/motions/{body['id']}/glb", headers=api.auth())
    assert response.status_code == 200
    assert response.headers["content-type"] == "model/gltf-binary"
    assert response.headers["content-disposition"] == f'attachment; filename="{bandai2_clips[0].stem}.glb"'
    asset = read_glb(response.content)
    motion = motionmodel.read_bvh(bandai2_clips[0])
    positions = skin_world_positions(asset, animation_times(asset))
    assert np.abs(positions - motionmodel.forward_kinematics(motion)).max() < 1e-3
    (tmp_path / "m.glb").write_bytes(response.content)
    report = validate([tmp_path / "m.glb"])[str(tmp_path / "m.glb")]
    assert (report["numErrors"], report["numWarnings"]) == (0, 0), report["messages"]


def test_previews_are_images(api: Api, bandai2_clips: list[Path]) -> None:
    body = upload(api, bandai2_clips[0])
    png = api.client.get(f"/v1/motions/{body['id']}/preview.png", headers=api.auth(), params={"poses": 4})
    assert png.status_code == 200 and png.headers["content-type"] == "image/png"
    image = cv2.imdecode(np.frombuffer(png.content, np.uint8), cv2.IMREAD_COLOR)
    assert image is not None and image.shape[1] == 4 * 150
    gif = api.client.get(
        f"/v1/motions/{body['id']}/preview.gif", headers=api.auth(), params={"fps": 10, "size": 96}
    )
    assert gif.status_code == 200 and gif.headers["content-type"] == "image/gif"
    assert gif.content[:6] == b"GIF89a"
    frames = motionmodel.read_bvh(bandai2_clips[0]).n_frames
    ok, anim = cv2.imdecodeanimation(np.frombuffer(gif.content, np.uint8))
    assert ok and len(anim.frames) == -(-frames // 3) and anim.frames[0].shape[:2] == (96, 192)


def test_exports_are_per_tenant_and_checked(api: Api, bandai2_clips: list[Path]) -> None:
    body = upload(api, bandai2_clips[0])
    for path in ("glb", "preview.png", "preview.gif"):
        other = api.client.get(f"/v1/motions/{body['id']}/{path}", headers=api.auth(api.other_key))
        assert other.status_code == 404
        assert other.headers["content-type"] == "application/problem+json"
        assert api.client.get(f"/v1/motions/{body['id']}/{path}").status_code == 401
    too_big = api.client.get(
        f"/v1/motions/{body['id']}/preview.gif", headers=api.auth(), params={"size": 5000}
    )
    assert too_big.status_code == 422


@pytest.mark.parametrize(
    ("requested", "accept", "expected"),
    [
        ("gif", "model/gltf-binary", "gif"),
        (None, None, "glb"),
        (None, "*/*", "glb"),
        (None, "application/x-bvh", "bvh"),
        (None, "image/*;q=0.5, application/x-bvh;q=0.9", "bvh"),
        (None, "text/html, image/*", "gif"),
        (None, "model/gltf-binary;q=0, application/x-bvh", "bvh"),
    ],
)
def test_negotiate_picks_the_best_offered_format(
    requested: str | None, accept: str | None, expected: str
) -> None:
    assert negotiate(requested, accept, ("glb", "bvh", "gif"), "glb").name == expected


@pytest.mark.parametrize(("requested", "accept"), [("obj", None), (None, "text/html"), (None, "image/png")])
def test_negotiate_refuses_what_is_not_offered(requested: str | None, accept: str | None) -> None:
    with pytest.raises(NotAcceptable) as info:
        negotiate(requested, accept, ("glb", "bvh", "gif"), "glb")
    assert domain_error_response(info.value).status_code == 406


def test_bvh_download_in_another_rotation_order_and_rate(api: Api, bandai2_clips: list[Path]) -> None:
    body = upload(api, bandai2_clips[0])
    original = motionmodel.read_bvh(bandai2_clips[0])
    response = api.client.get(
        f"/v1/motions/{body['id']}/bvh", headers=api.auth(), params={"rotation_order": "XYZ", "fps": 15}
    )
    assert response.status_code == 200 and response.headers["content-type"].startswith("application/x-bvh")
    text = response.text
    assert "Xrotation Yrotation Zrotation" in text and "Zrotation Xrotation Yrotation" not in text
    back = motionmodel.read_bvh(response.content)
    assert back.fps == pytest.approx(15, rel=1e-6) and back.n_frames == (original.n_frames - 1) // 2 + 1
    np.testing.assert_allclose(
        motionmodel.forward_kinematics(back), motionmodel.forward_kinematics(original)[::2], atol=1e-4
    )
    bad = api.client.get(
        f"/v1/motions/{body['id']}/bvh", headers=api.auth(), params={"rotation_order": "XXY"}
    )
    assert bad.status_code == 422


# -- synthesis in the negotiated format ------------------------------------------------------

trained = test_models_api.trained  # the same trained-model fixture as the models API tests


def test_synthesize_answers_in_the_negotiated_format(trained: tuple[Api, str, list[str]]) -> None:
    api, model_id, _ = trained
    url = f"/v1/models/{model_id}/synthesize"
    body = {"knobs": {"speed": 1.1}, "cycles": 2}

    default = api.client.post(url, headers=api.auth(), json=body)
    assert default.status_code == 200 and default.headers["content-type"].startswith("application/x-bvh")
    expected = motionmodel.read_bvh(default.content)

    glb = api.client.post(url, headers={**api.auth(), "Accept": "model/gltf-binary"}, json=body)
    assert glb.status_code == 200 and glb.headers["content-type"] == "model/gltf-binary"
    asset = read_glb(glb.content)
    positions = skin_world_positions(asset, animation_times(asset))
    assert np.abs(positions - motionmodel.forward_kinematics(expected)).max() < 1e-3  # same motion

    gif = api.client.post(url, headers=api.auth(), params={"format": "gif"}, json=body)
    assert gif.status_code == 200 and gif.headers["content-type"] == "image/gif"
    assert gif.content[:6] == b"GIF89a"

    zipped = api.client.post(url, headers={**api.auth(), "Accept": "application/zip"}, json=body)
    assert zipped.status_code == 200 and zipped.headers["content-type"] == "application/zip"
    with zipfile.ZipFile(io.BytesIO(zipped.content)) as archive:
        assert len(archive.namelist()) == 1
        assert archive.read(archive.namelist()[0]) == default.content


def test_synthesize_refuses_formats_it_cannot_give(trained: tuple[Api, str, list[str]]) -> None:
    api, model_id, _ = trained
    url = f"/v1/models/{model_id}/synthesize"
    for kwargs in ({"params": {"format": "obj"}}, {"headers": {"Accept": "text/html"}}):
        headers = {**api.auth(), **kwargs.get("headers", {})}
        r = api.client.post(url, headers=headers, params=kwargs.get("params"), json={})
        assert r.status_code == 406
        assert r.headers["content-type"] == "application/problem+json"
        assert r.json()["type"] == "/problems/not-acceptable"
